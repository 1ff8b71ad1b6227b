#pragma once
// The automatic roadmap builder as the CLI runs it (`tangle roadmap build`, `tangle bench build`).

#include <memory>
#include <string>
#include <vector>

#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/scene/Scene.h"

namespace tangle::app {

/// A built roadmap and what the builder reported.
struct AutoBuild {
  std::shared_ptr<const scene::Scene> scene;
  object_planning::Roadmap roadmap;
  object_planning::AutoBuildReport report;
};

/// Builds a roadmap for `scene_file` from empty until the problems (default: those of the
/// scene's class manifest) are served; OMPL is seeded with the builder's seed. Progress on stderr unless quiet.
AutoBuild runAutoBuild(const std::string& scene_file, const std::vector<std::string>& problems,
                       const object_planning::AutoBuildSettings& settings, bool quiet);

}  // namespace tangle::app
