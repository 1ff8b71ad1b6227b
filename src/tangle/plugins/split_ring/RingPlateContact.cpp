#include "tangle/plugins/split_ring/RingPlateContact.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace tangle::collision {

namespace {

// A point of the ring's centreline: its angle about the axis and the direction there.
struct ArcPoint {
  double angle, c, s;
};
ArcPoint arcPoint(double angle) noexcept { return {angle, std::cos(angle), std::sin(angle)}; }
// The middle of an arc: below a half turn the bisector of its ends' directions, which costs a
// square root where the cosine and sine cost far more (the tests below bisect thousands of times).
ArcPoint middle(const ArcPoint& lo, const ArcPoint& hi) noexcept {
  const double angle = 0.5 * (lo.angle + hi.angle);
  if (hi.angle - lo.angle > 3.0) return arcPoint(angle);
  const double c = lo.c + hi.c, s = lo.s + hi.s, n = std::sqrt(c * c + s * s);
  return {angle, c / n, s / n};
}
struct Arc {
  ArcPoint lo, hi;
};

}  // namespace

ExactContact ringPlateContact(const geometry::RingParams& ring, const geometry::Pose& ring_pose,
                              const geometry::CardParams& plate, const geometry::Pose& plate_pose) noexcept {
  const double R = ring.major_radius, r = ring.minor_radius;
  const geometry::Pose in_plate = plate_pose.inverse(Eigen::Isometry) * ring_pose;
  const Eigen::Vector3d a = in_plate.linear().col(0), b = in_plate.linear().col(1), o = in_plate.translation();
  const double phi0 = ring.gap_angle / 2, phi1 = 2 * std::numbers::pi - ring.gap_angle / 2;
  // A ball of radius rho centred on the centreline spans asin(rho/R) of angle about the axis.
  const double end_zone = std::asin(r / R);
  constexpr double kTolerance = 1e-6;  // [m] below this the distance is taken as touching

  // Distance from the centreline point at angle phi to the plate, minus the wire radius.
  auto excess = [&](const ArcPoint& p) { return geometry::signedDistance(plate, o + R * (p.c * a + p.s * b)) - r; };

  std::array<Arc, 96> stack;
  std::size_t top = 0;
  stack[top++] = {arcPoint(phi0), arcPoint(phi1)};
  bool unknown = false;
  while (top > 0) {
    const Arc iv = stack[--top];
    const ArcPoint mid_point = middle(iv.lo, iv.hi);
    const double mid = mid_point.angle;
    const double f = excess(mid_point);
    const double half_length = 0.5 * R * (iv.hi.angle - iv.lo.angle);  // arc length bounds the chord
    if (f - half_length > 0.0) continue;  // no centreline point of the interval is within r
    if (f <= 0.0) {
      // The ball B(C(mid), r) meets the plate. Away from the caps that ball lies inside the
      // ring; near a cap, the largest ball about C(mid) that stays inside reaches the cap.
      const double to_cap = std::min(mid - phi0, phi1 - mid);
      if (to_cap >= end_zone) return ExactContact::Collision;
      const double inner = R * std::sin(to_cap);
      if (f + r <= inner) return ExactContact::Collision;
      unknown = true;
    } else if (half_length <= kTolerance || top + 2 > stack.size()) {
      unknown = true;  // touching within the tolerance: let the mesh test decide
      continue;
    }
    if (half_length > kTolerance && top + 2 <= stack.size()) {
      stack[top++] = {iv.lo, mid_point};
      stack[top++] = {mid_point, iv.hi};
    } else {
      unknown = true;
    }
  }
  return unknown ? ExactContact::Unknown : ExactContact::Free;
}

bool ringPlateSeparated(const geometry::RingParams& ring, const geometry::Pose& ring_pose,
                        const geometry::CardParams& plate, const geometry::Pose& plate_pose, double margin) noexcept {
  // Every point of the ring (the caps too) lies within r of its centreline arc: the ring is
  // more than `margin` from the plate when no centreline point comes within r + margin.
  const double R = ring.major_radius, reach = ring.minor_radius + margin;
  const geometry::Pose in_plate = plate_pose.inverse(Eigen::Isometry) * ring_pose;
  const Eigen::Vector3d a = in_plate.linear().col(0), b = in_plate.linear().col(1), o = in_plate.translation();
  auto excess = [&](const ArcPoint& p) { return geometry::signedDistance(plate, o + R * (p.c * a + p.s * b)) - reach; };
  std::array<Arc, 64> stack;
  std::size_t top = 0;
  stack[top++] = {arcPoint(ring.gap_angle / 2), arcPoint(2 * std::numbers::pi - ring.gap_angle / 2)};
  while (top > 0) {
    const Arc iv = stack[--top];
    const ArcPoint mid = middle(iv.lo, iv.hi);
    const double f = excess(mid);
    const double half_length = 0.5 * R * (iv.hi.angle - iv.lo.angle);
    if (f - half_length > 0.0) continue;
    if (f <= 0.0 || top + 2 > stack.size() || half_length < 1e-5) return false;  // near, or unsure
    stack[top++] = {iv.lo, mid};
    stack[top++] = {mid, iv.hi};
  }
  return true;
}

namespace {

bool ringPlateApart(const Shape& a, const geometry::Pose& a_pose, const Shape& b, const geometry::Pose& b_pose,
                    double margin) noexcept {
  return ringPlateSeparated(std::get<SplitRing>(a).params, a_pose, std::get<HoledPlate>(b).params, b_pose, margin);
}

ExactContact ringPlatePair(const Shape& a, const geometry::Pose& a_pose, const Shape& b,
                           const geometry::Pose& b_pose) noexcept {
  return ringPlateContact(std::get<SplitRing>(a).params, a_pose, std::get<HoledPlate>(b).params, b_pose);
}

}  // namespace

ContactTestPlugin splitRingPlatePlugin() {
  return {"split_ring_plate",
          "exact contact of a split ring (object or fixture) with a holed plate: branch and bound along the ring's arc "
          "instead of a mesh test where the ring wraps around the plate and the mesh trees overlap everywhere",
          [](ContactTests& tests) {
            tests.addPairTest(shapeKind<SplitRing>(), shapeKind<HoledPlate>(), ringPlatePair);
            tests.addPairSeparation(shapeKind<SplitRing>(), shapeKind<HoledPlate>(), ringPlateApart);
          }};
}

}  // namespace tangle::collision
