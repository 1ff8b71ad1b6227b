#include "tangle/object_planning/PathCheck.h"

#include <cmath>

#include "tangle/collision/CollisionWorld.h"

namespace tangle::object_planning {

PathCheckResult checkObjectPath(const scene::Scene& scene, const std::vector<geometry::Pose>& waypoints,
                                double resolution, double max_rotation) {
  auto world = collision::makeFclCollisionWorld();
  for (const auto& o : scene.obstacles) world->addBody(o.name, collision::trueSurfaceShape(o.shape.shape), o.pose);
  const auto object = world->addBody(scene.object.name, collision::trueSurfaceShape(scene.object.shape.shape),
                                     geometry::Pose::Identity());
  const double radius = world->boundingRadius(object);

  PathCheckResult result;
  auto hit = [&](const geometry::Pose& pose) {
    world->setPose(object, pose);
    ++result.states_checked;
    const auto contact = world->firstContact(object);
    if (contact) result.obstacle = world->name(contact->b);
    return contact.has_value();
  };
  if (waypoints.empty()) {
    result.valid = false;
    result.reason = "the path is empty";
    return result;
  }
  if (hit(waypoints.front())) {
    result.valid = false;
    result.reason = "the first waypoint is in collision with '" + result.obstacle + "'";
    return result;
  }
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    const auto& a = waypoints[i - 1];
    const auto& b = waypoints[i];
    if (geometry::rotationAngle(a, b) > max_rotation) {
      result = {false, result.states_checked,
                i,     0.0,
                "",    "segment " + std::to_string(i) + " turns more than a straight motion may"};
      return result;
    }
    const auto steps = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(geometry::maxPointDisplacement(a, b, radius) / resolution)));
    for (std::size_t k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(steps);
      if (hit(geometry::interpolate(a, b, t))) {
        result.valid = false;
        result.segment = i;
        result.at = t;
        result.reason = "segment " + std::to_string(i) + " hits '" + result.obstacle + "' at " + std::to_string(t);
        return result;
      }
    }
  }
  return result;
}

}  // namespace tangle::object_planning
