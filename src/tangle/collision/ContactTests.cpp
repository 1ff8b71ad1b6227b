#include "tangle/collision/ContactTests.h"

#include <stdexcept>

namespace tangle::collision {

void ContactTests::addPairTest(std::size_t kind_a, std::size_t kind_b, PairContactTest pair_test) {
  if (kind_a >= kShapeKinds || kind_b >= kShapeKinds || pair_test == nullptr)
    throw std::invalid_argument("addPairTest: no such shape kind or no test");
  pairs_[kind_a][kind_b].test = pair_test;
  pairs_[kind_a][kind_b].swapped = false;
  if (kind_a != kind_b) {
    pairs_[kind_b][kind_a].test = pair_test;
    pairs_[kind_b][kind_a].swapped = true;
  }
}

void ContactTests::addPairSeparation(std::size_t kind_a, std::size_t kind_b, PairSeparationTest separation) {
  if (kind_a >= kShapeKinds || kind_b >= kShapeKinds || separation == nullptr)
    throw std::invalid_argument("addPairSeparation: no such shape kind or no test");
  pairs_[kind_a][kind_b].separation = separation;
  pairs_[kind_a][kind_b].separation_swapped = false;
  if (kind_a != kind_b) {
    pairs_[kind_b][kind_a].separation = separation;
    pairs_[kind_b][kind_a].separation_swapped = true;
  }
}

void ContactTests::addDistanceBound(std::size_t kind, DistanceBound bound) {
  if (kind >= kShapeKinds || bound == nullptr)
    throw std::invalid_argument("addDistanceBound: no such shape kind or no bound");
  bounds_[kind] = bound;
}

ExactContact ContactTests::test(const Shape& a, const geometry::Pose& a_pose, double a_radius, const Shape& b,
                                const geometry::Pose& b_pose, double b_radius) const noexcept {
  const PairEntry& entry = pairs_[a.index()][b.index()];
  if (entry.test != nullptr) {
    const ExactContact exact = entry.swapped ? entry.test(b, b_pose, a, a_pose) : entry.test(a, a_pose, b, b_pose);
    if (exact != ExactContact::Unknown) return exact;
  }
  // The other body's bounding sphere clear of this shape: robot links near a fixture are the
  // common case, and FCL's mesh traversal is the cost this saves.
  auto clear = [](DistanceBound bound, const Shape& shape, const geometry::Pose& pose, const geometry::Pose& other_pose,
                  double other_radius) {
    return bound != nullptr && bound(shape, pose.inverse(Eigen::Isometry) * other_pose.translation()) > other_radius;
  };
  if (clear(bounds_[a.index()], a, a_pose, b_pose, b_radius) || clear(bounds_[b.index()], b, b_pose, a_pose, a_radius))
    return ExactContact::Free;
  return ExactContact::Unknown;
}

bool ContactTests::separated(const Shape& a, const geometry::Pose& a_pose, double a_radius, const Shape& b,
                             const geometry::Pose& b_pose, double b_radius, double margin) const noexcept {
  const PairEntry& entry = pairs_[a.index()][b.index()];
  if (entry.separation != nullptr && (entry.separation_swapped ? entry.separation(b, b_pose, a, a_pose, margin)
                                                               : entry.separation(a, a_pose, b, b_pose, margin)))
    return true;
  auto clear = [&](DistanceBound bound, const Shape& shape, const geometry::Pose& pose,
                   const geometry::Pose& other_pose, double other_radius) {
    return bound != nullptr &&
           bound(shape, pose.inverse(Eigen::Isometry) * other_pose.translation()) > other_radius + margin;
  };
  return clear(bounds_[a.index()], a, a_pose, b_pose, b_radius) ||
         clear(bounds_[b.index()], b, b_pose, a_pose, a_radius);
}

std::shared_ptr<const ContactTests> defaultContactTests() {
  static const std::shared_ptr<const ContactTests> tests = [] {
    auto t = std::make_shared<ContactTests>();
    // The procedural shapes' own cheap distances (geometry/SplitRing.h, HoledPlate.h).
    t->addDistanceBound(shapeKind<SplitRing>(), [](const Shape& s, const Eigen::Vector3d& p) noexcept {
      return geometry::torusDistance(std::get<SplitRing>(s).params, p);
    });
    t->addDistanceBound(shapeKind<HoledPlate>(), [](const Shape& s, const Eigen::Vector3d& p) noexcept {
      return geometry::signedDistance(std::get<HoledPlate>(s).params, p);
    });
    return t;
  }();
  return tests;
}

}  // namespace tangle::collision
