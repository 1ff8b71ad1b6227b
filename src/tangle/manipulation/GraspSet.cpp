#include "tangle/manipulation/GraspSet.h"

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
  root.allowOnly({"format", "version", "object", "pre_grasp_distance", "finger_open", "finger_closed", "grasps"});
  const auto format = root.at("format");
  if (format.string() != "tangle-grasps") format.fail("expected 'tangle-grasps'");
  const auto version = root.at("version");
  if (version.integer() != 1) version.fail("this build reads version 1");
  set.object = root.at("object").string();
  if (auto d = root.find("pre_grasp_distance")) set.pre_grasp_distance = d->nonNegative();
  if (auto f = root.find("finger_open")) set.finger_open = f->nonNegative();
  if (auto f = root.find("finger_closed")) set.finger_closed = f->nonNegative();
  if (set.finger_closed > set.finger_open) root.at("finger_closed").fail("must not exceed finger_open");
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

}  // namespace tangle::manipulation
