#include "tangle/object_planning/KeyConfigurations.h"

#include <map>

#include "tangle/scene/YamlReader.h"

namespace tangle::object_planning {

KeyConfigurations loadKeyConfigurations(const std::filesystem::path& path, const scene::Scene& scene) {
  KeyConfigurations out;
  out.file = std::filesystem::absolute(path).lexically_normal();
  const auto root = scene::YamlField::loadFile(out.file);
  root.allowOnly({"format", "version", "poses", "pairs"});
  const auto format = root.at("format");
  if (format.string() != "tangle-key-configurations") format.fail("expected 'tangle-key-configurations'");
  const auto version = root.at("version");
  if (version.integer() != 1) version.fail("this build reads version 1");

  const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
  std::map<std::string, geometry::Pose> poses;  // reference frame
  for (const auto& [name, named] : scene.poses) poses[name] = to_frame * scene.worldPose(name);
  if (auto own = root.find("poses")) {
    for (const auto& [name, p] : own->members()) {
      p.allowOnly({"frame", "position", "orientation"});
      geometry::Pose frame = geometry::Pose::Identity();
      if (auto fr = p.find("frame")) {
        try {
          frame = to_frame * scene.framePose(fr->string());
        } catch (const std::out_of_range&) {
          fr->fail("no obstacle named '" + fr->string() + "'");
        }
      }
      std::array<double, 4> q{1, 0, 0, 0};
      if (auto o = p.find("orientation")) q = o->unitQuaternion();
      poses[name] = frame * geometry::poseFromXyzWxyz(p.at("position").vec3(), q);
    }
  }
  for (const auto& item : root.at("pairs").sequence()) {
    if (!item.isSequence() || item.node().size() < 2 || item.node().size() > 3)
      item.fail("expected a pair [start, goal] of pose names, optionally followed by keep");
    const auto ends = item.sequence();
    KeyPair pair;
    pair.line = item.line();
    pair.start_label = ends[0].string();
    pair.goal_label = ends[1].string();
    if (ends.size() == 3) {
      if (ends[2].string() != "keep") ends[2].fail("the third element of a pair can only be 'keep'");
      pair.keep = true;
    }
    for (const auto* end : {&ends[0], &ends[1]})
      if (poses.count(end->string()) == 0) end->fail("no pose named '" + end->string() + "' in this file or the scene");
    pair.start = poses.at(pair.start_label);
    pair.goal = poses.at(pair.goal_label);
    out.pairs.push_back(pair);
  }
  return out;
}

}  // namespace tangle::object_planning
