#include "tangle/scene/Scene.h"

#include <stdexcept>

namespace tangle::scene {

geometry::Pose Scene::referencePose() const { return framePose(reference_frame); }

geometry::Pose Scene::framePose(const std::string& frame) const {
  if (frame.empty() || frame == "world") return geometry::Pose::Identity();
  const Obstacle* obstacle = findObstacle(frame);
  if (obstacle == nullptr) throw std::out_of_range("scene " + name + " has no frame '" + frame + "'");
  return obstacle->pose;
}

geometry::Pose Scene::worldPose(const std::string& pose_name) const {
  const auto it = poses.find(pose_name);
  if (it == poses.end()) throw std::out_of_range("scene " + name + " has no pose '" + pose_name + "'");
  return framePose(it->second.frame) * it->second.pose;
}

const Obstacle* Scene::findObstacle(const std::string& obstacle) const {
  for (const auto& o : obstacles)
    if (o.name == obstacle) return &o;
  return nullptr;
}

ObjectWorld buildObjectWorld(const Scene& scene, ObstacleSet set) {
  ObjectWorld out;
  out.world = collision::makeFclCollisionWorld(scene.contact_tests);
  for (const auto& o : scene.obstacles) {
    if (set == ObstacleSet::FixturesOnly && !o.fixture) continue;
    out.obstacles.push_back(out.world->addBody(o.name, o.shape.shape, o.pose));
  }
  out.object = out.world->addBody(scene.object.name, scene.object.shape.shape, scene.referencePose());
  // Obstacles never move against each other: only object contacts matter.
  for (const auto id : out.obstacles) out.world->setStatic(id, true);
  return out;
}

}  // namespace tangle::scene
