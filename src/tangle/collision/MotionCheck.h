#pragma once
/// \file
/// \brief Discretised checks of straight motions, in SE(3) for a body and in joint space.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

#include "tangle/collision/CollisionWorld.h"

namespace tangle::collision {

/// \brief How finely a motion is checked.
struct MotionCheckSettings {
  /// Largest distance any point of the moving body travels between two checked states [m].
  /// 2 mm keeps a 4 mm plate and a 5 mm wire from tunnelling (see tests/collision).
  double resolution = 0.002;
};

/// \brief Outcome of a motion check.
struct MotionCheckResult {
  bool valid = true;
  double invalid_at = 1.0;  ///< fraction of the motion where a collision was found
  std::size_t states_checked = 0;
  std::optional<Contact> contact;  ///< the pair in contact, when invalid
};

/// \brief Checks the states t = k / segments, k = 1..segments (the start is assumed valid),
///        end first, then coarse to fine so that collisions are found early. Allocation-free.
///        `invalid(t)` returns true when the state at t is invalid.
template <class InvalidAt>
MotionCheckResult checkDiscretized(std::size_t segments, InvalidAt&& invalid) {
  MotionCheckResult result;
  segments = std::max<std::size_t>(segments, 1);
  auto test = [&](std::size_t k) {
    const double t = static_cast<double>(k) / static_cast<double>(segments);
    ++result.states_checked;
    if (invalid(t)) {
      result.valid = false;
      result.invalid_at = t;
      return true;
    }
    return false;
  };
  if (test(segments)) return result;
  std::size_t step = 1;
  while (step * 2 < segments) step *= 2;
  for (; step >= 1; step /= 2) {
    // The odd multiples of `step` are the states not visited at coarser levels.
    for (std::size_t k = step; k < segments; k += 2 * step)
      if (test(k)) return result;
    if (step == 1) break;
  }
  return result;
}

/// \brief Number of segments a straight SE(3) motion of a body of `radius` needs.
std::size_t motionSegments(const geometry::Pose& from, const geometry::Pose& to, double radius,
                           const MotionCheckSettings& settings);

/// \brief Checks the straight SE(3) motion (lerp + slerp) of `body` against the world.
///        The body is left at the last state checked; the caller owns the world as scratch.
MotionCheckResult checkMotion(CollisionWorld& world, BodyId body, const geometry::Pose& from, const geometry::Pose& to,
                              const MotionCheckSettings& settings = {});

/// \brief Checks a straight joint-space motion: no joint moves more than `resolution_rad`
///        between two checked states. `invalid(q)` returns true when q is invalid.
template <class InvalidConfiguration>
MotionCheckResult checkJointMotion(const Eigen::VectorXd& from, const Eigen::VectorXd& to, double resolution_rad,
                                   InvalidConfiguration&& invalid) {
  const double largest = (to - from).cwiseAbs().maxCoeff();
  const auto segments = static_cast<std::size_t>(std::ceil(largest / resolution_rad));
  Eigen::VectorXd q(from.size());
  return checkDiscretized(segments, [&](double t) {
    q = from + t * (to - from);
    return invalid(q);
  });
}

}  // namespace tangle::collision
