#include "tangle/collision/MotionCheck.h"

namespace tangle::collision {

std::size_t motionSegments(const geometry::Pose& from, const geometry::Pose& to, double radius,
                           const MotionCheckSettings& settings) {
  const double travel = geometry::maxPointDisplacement(from, to, radius);
  return static_cast<std::size_t>(std::ceil(travel / settings.resolution));
}

MotionCheckResult checkMotion(CollisionWorld& world, BodyId body, const geometry::Pose& from, const geometry::Pose& to,
                              const MotionCheckSettings& settings) {
  const std::size_t segments = motionSegments(from, to, world.boundingRadius(body), settings);
  std::optional<Contact> contact;
  MotionCheckResult result = checkDiscretized(segments, [&](double t) {
    world.setPose(body, geometry::interpolate(from, to, t));
    contact = world.firstContact(body);
    return contact.has_value();
  });
  result.contact = contact;
  return result;
}

}  // namespace tangle::collision
