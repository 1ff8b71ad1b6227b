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
  struct Placed {
    geometry::Pose pose;  // reference frame
    std::string frame;    // empty: the reference frame
    geometry::Pose local;
  };
  std::map<std::string, Placed> poses;
  auto place = [&](const std::string& frame, const geometry::Pose& local) {  // an empty frame: the reference frame
    if (frame.empty() || frame == scene.reference_frame) return Placed{local, {}, local};
    return Placed{to_frame * scene.framePose(frame) * local, frame, local};
  };
  for (const auto& [name, named] : scene.poses) poses[name] = place(named.frame, named.pose);
  if (auto own = root.find("poses")) {
    for (const auto& [name, p] : own->members()) {
      p.allowOnly({"frame", "position", "orientation"});
      std::string frame;
      if (auto fr = p.find("frame")) {
        frame = fr->string();
        if (frame != "world" && scene.findObstacle(frame) == nullptr)
          fr->fail("no obstacle named '" + frame + "' (a frame is an obstacle's name or 'world')");
      }
      std::array<double, 4> q{1, 0, 0, 0};
      if (auto o = p.find("orientation")) q = o->unitQuaternion();
      poses[name] = place(frame, geometry::poseFromXyzWxyz(p.at("position").vec3(), q));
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
    const auto& start = poses.at(pair.start_label);
    const auto& goal = poses.at(pair.goal_label);
    pair.start = start.pose;
    pair.goal = goal.pose;
    pair.start_frame = start.frame;
    pair.start_local = start.local;
    pair.goal_frame = goal.frame;
    pair.goal_local = goal.local;
    out.pairs.push_back(pair);
  }
  return out;
}

}  // namespace tangle::object_planning
