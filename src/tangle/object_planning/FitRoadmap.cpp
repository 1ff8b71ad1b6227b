#include "tangle/object_planning/FitRoadmap.h"

#include <stdexcept>

#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/scene/SceneError.h"
#include "tangle/util/Format.h"

namespace tangle::object_planning {

std::string roadmapStaleness(const Roadmap& roadmap, const scene::Scene& scene) {
  const auto& p = roadmap.provenance();
  const std::string fp = geometryFingerprint(scene, p.resolution);
  if (fp != p.fingerprint)
    return "it was validated against other geometry (fingerprint " + p.fingerprint +
           ", this scene's object and fixtures give " + fp + ")";
  return fixtureDifference(p.fixtures, fixturePoses(scene));
}

bool roadmapOfAnotherObject(const Roadmap& roadmap, const scene::Scene& scene) {
  const auto& recorded = roadmap.provenance().object;
  return !recorded.empty() && recorded != objectFingerprint(scene);
}

std::string FittedRoadmap::note(const std::string& source) const {
  if (!revalidated) return "";
  return util::format(
      "%s: %s; revalidated in memory against the scene's fixtures: dropped %zu vertices and %zu edges "
      "(the file is unchanged; tangle roadmap revalidate writes it)",
      source.c_str(), stale.c_str(), dropped.vertices_dropped, dropped.edges_dropped);
}

FittedRoadmap fitRoadmap(std::shared_ptr<const Roadmap> stored, const scene::Scene& scene) {
  if (!stored) throw std::invalid_argument("fitRoadmap: no roadmap");
  FittedRoadmap out;
  out.stale = roadmapStaleness(*stored, scene);
  if (out.stale.empty()) {
    out.roadmap = std::move(stored);
    return out;
  }
  if (roadmapOfAnotherObject(*stored, scene))
    throw std::invalid_argument("the roadmap is of another object than scene " + scene.name +
                                "'s: grow one for this object (tangle roadmap build or grow)");
  auto copy = std::make_shared<Roadmap>(*stored);
  ObjectSpaceSettings settings;
  settings.resolution = stored->provenance().resolution;
  ObjectSpace space(scene, Obstacles::Fixtures, settings);
  out.dropped = revalidate(*copy, space, scene);
  out.revalidated = true;
  out.roadmap = std::move(copy);
  return out;
}

FittedRoadmap loadRoadmapFor(const std::filesystem::path& file, const scene::Scene& scene) {
  auto stored = std::make_shared<const Roadmap>(loadRoadmap(file));
  try {
    return fitRoadmap(std::move(stored), scene);
  } catch (const std::invalid_argument& e) {
    throw scene::SceneError(file, 0, "", std::string(e.what()) + " (scene " + scene.file.string() + ")");
  }
}

}  // namespace tangle::object_planning
