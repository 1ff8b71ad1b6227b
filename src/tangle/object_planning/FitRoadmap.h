#pragma once
/// \file
/// \brief A stored roadmap made fit for the scene it is loaded with: fixtures that changed
///        since it was validated are handled in memory, as obstacles that change are.

#include <filesystem>
#include <memory>
#include <string>

#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/scene/Scene.h"

namespace tangle::object_planning {

/// \brief Why `roadmap` was not validated against this scene's object and fixtures (another
///        geometry, or a fixture moved against the reference frame); empty when it was.
std::string roadmapStaleness(const Roadmap& roadmap, const scene::Scene& scene);

/// \brief True when `roadmap` records an object other than the scene's: no revalidation makes
///        it the scene's roadmap (older files, which do not record the object, never are).
bool roadmapOfAnotherObject(const Roadmap& roadmap, const scene::Scene& scene);

/// \brief A roadmap ready for queries in one scene.
struct FittedRoadmap {
  std::shared_ptr<const Roadmap> roadmap;
  bool revalidated = false;  ///< a copy re-checked against the scene's fixtures in memory
  std::string stale;         ///< why it was (roadmapStaleness), empty otherwise
  RevalidateReport dropped;  ///< what the revalidation dropped
  /// \brief One line for a person when it was revalidated (empty otherwise), naming `source`.
  std::string note(const std::string& source) const;
};

/// \brief `stored` as it is when it fits `scene`; otherwise a copy revalidated against the
///        scene's fixtures (what fails dropped; `stored` and its file untouched). Throws
///        std::invalid_argument for a roadmap of another object.
FittedRoadmap fitRoadmap(std::shared_ptr<const Roadmap> stored, const scene::Scene& scene);

/// \brief loadRoadmap(file) made fit for `scene` (fitRoadmap); errors name the file
///        (scene::SceneError).
FittedRoadmap loadRoadmapFor(const std::filesystem::path& file, const scene::Scene& scene);

}  // namespace tangle::object_planning
