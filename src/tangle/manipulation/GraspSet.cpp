#include "tangle/manipulation/GraspSet.h"
#include "tangle/collision/Shape.h"

#include <cstdio>

#include <set>

#include "tangle/scene/YamlReader.h"

namespace tangle::manipulation {

geometry::Pose GraspSet::preGrasp(const Grasp& grasp) const {
  geometry::Pose back = geometry::Pose::Identity();
  back.translation() = Eigen::Vector3d(-pre_grasp_distance, 0, 0);
  return grasp.object_T_tool * back;
}

GraspSet loadGraspSet(const std::filesystem::path& path) {
  GraspSet set;
  set.file = std::filesystem::absolute(path).lexically_normal();
  const auto root = scene::YamlField::loadFile(set.file);
  root.allowOnly({"format", "version", "object", "pre_grasp_distance", "finger_open", "finger_closed", "finger_openings", "fit_tolerance", "grasps"});
  const auto format = root.at("format");
  if (format.string() != "tangle-grasps") format.fail("expected 'tangle-grasps'");
  const auto version = root.at("version");
  if (version.integer() != 1) version.fail("this build reads version 1");
  set.object = root.at("object").string();
  if (auto d = root.find("pre_grasp_distance")) set.pre_grasp_distance = d->nonNegative();
  if (auto f = root.find("finger_open")) set.finger_open = f->nonNegative();
  if (auto f = root.find("finger_closed")) set.finger_closed = f->nonNegative();
  if (set.finger_closed > set.finger_open) root.at("finger_closed").fail("must not exceed finger_open");
  if (auto list = root.find("finger_openings")) {
    for (const auto& v : list->sequence()) {
      const double o = v.number();
      if (o <= set.finger_closed || o > set.finger_open)
        v.fail("an opening must lie above finger_closed (" + std::to_string(set.finger_closed) + ") and at most finger_open (" +
               std::to_string(set.finger_open) + ")");
      if (!set.finger_openings.empty() && o >= set.finger_openings.back()) v.fail("openings are listed widest first, each narrower");
      set.finger_openings.push_back(o);
    }
    if (set.finger_openings.empty()) list->fail("list at least one opening");
  } else {
    set.finger_openings = {set.finger_open, set.finger_closed + (set.finger_open - set.finger_closed) / 3};
  }
  if (auto t = root.find("fit_tolerance")) set.fit_tolerance = t->nonNegative();
  std::set<std::string> names;
  for (const auto& g : root.at("grasps").sequence()) {
    g.allowOnly({"name", "position", "orientation"});
    Grasp grasp;
    grasp.name = g.at("name").string();
    if (!names.insert(grasp.name).second) g.at("name").fail("grasp name '" + grasp.name + "' is used twice");
    grasp.object_T_tool = geometry::poseFromXyzWxyz(g.at("position").vec3(), g.at("orientation").unitQuaternion());
    set.grasps.push_back(grasp);
  }
  if (set.grasps.empty()) root.at("grasps").fail("no grasps");
  return set;
}

void requireGraspsFit(const GraspSet& grasps, const scene::ManipulatedObject& object) {
  if (grasps.object != object.name)
    throw scene::SceneError(grasps.file, 0, "object", "the grasps are for '" + grasps.object + "', the scene's object is '" + object.name + "'");
  for (const auto& g : grasps.grasps) {
    const double d = collision::signedDistance(object.shape.shape, g.object_T_tool.translation());
    if (d > grasps.fit_tolerance) {
      char text[256];
      std::snprintf(text, sizeof text, "grasp '%s': its tool point lies %.1f mm outside the %s '%s' (at most %.1f mm: fit_tolerance)", g.name.c_str(),
                    1e3 * d, object.shape.type.c_str(), object.name.c_str(), 1e3 * grasps.fit_tolerance);
      throw scene::SceneError(grasps.file, 0, "grasps", text);
    }
  }
}

GraspSet loadGraspSetFor(const scene::Scene& scene) {
  if (scene.object.grasps_file.empty())
    throw scene::SceneError(scene.file, 0, "object.grasps", "the object names no grasp file (level 2 needs one)");
  auto set = loadGraspSet(scene.object.grasps_file);
  requireGraspsFit(set, scene.object);
  return set;
}

}  // namespace tangle::manipulation
