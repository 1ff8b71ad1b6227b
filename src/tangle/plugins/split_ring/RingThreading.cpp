#include "tangle/plugins/split_ring/RingThreading.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tangle::object_planning {
namespace {

double wrap(double angle) { return std::remainder(angle, 2 * std::numbers::pi); }

}  // namespace

double ringAngleBetween(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius) {
  return 2 * std::asin(std::min(1.0, 0.5 * (b - a).norm() / radius));
}

geometry::Pose ringThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius, double tilt,
                           double gap_from_a, bool turned_over) {
  const double c = (b - a).norm();
  if (!(c > 0) || c > 2 * radius)
    throw std::invalid_argument("ringThrough: the crossings must lie 0 < |b - a| <= 2 R apart");
  const Eigen::Vector3d pa(a.x(), a.y(), 0), pb(b.x(), b.y(), 0);
  const Eigen::Vector3d d = (pb - pa) / c, w = Eigen::Vector3d::UnitZ().cross(d);
  const Eigen::Vector3d toward = -std::cos(tilt) * w - std::sin(tilt) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d centre = 0.5 * (pa + pb) + std::sqrt(std::max(0.0, radius * radius - 0.25 * c * c)) * toward;
  // The normal that turns a to b the short way round, (a - centre) x (b - centre) up to
  // length, written so that it stays defined when a and b are opposite (the chord is 2 R).
  const Eigen::Vector3d normal = d.cross(toward);
  const Eigen::Vector3d xr = Eigen::AngleAxisd(gap_from_a, normal) * ((pa - centre).normalized());
  const Eigen::Vector3d zr = turned_over ? Eigen::Vector3d(-normal) : normal;
  geometry::Pose pose = geometry::Pose::Identity();
  pose.linear().col(0) = xr;
  pose.linear().col(1) = zr.cross(xr);
  pose.linear().col(2) = zr;
  pose.translation() = centre;
  return pose;
}

RingThreading::RingThreading(const scene::Scene& scene, const geometry::RingParams& ring) : ring_(ring) {
  const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
  for (const auto& o : scene.obstacles)
    if (const auto* plate = std::get_if<collision::HoledPlate>(&o.shape.shape); o.fixture && plate)
      plates_.push_back({to_frame * o.pose, plate->params});
}

RingThreading::RingThreading(const geometry::RingParams& ring, std::vector<Plate> plates)
    : ring_(ring), plates_(std::move(plates)) {}

std::optional<RingThreading::Threading> RingThreading::threading(const geometry::Pose& pose) const {
  for (std::size_t i = 0; i < plates_.size(); ++i) {
    const auto angles = crossingAngles(plates_[i], pose);
    if (!angles) continue;
    const geometry::Pose local = plates_[i].pose.inverse(Eigen::Isometry) * pose;
    const double R = ring_.major_radius;
    auto point = [&](double t) {
      return Eigen::Vector3d(local * Eigen::Vector3d(R * std::cos(t), R * std::sin(t), 0));
    };
    double ta = angles->first, tb = angles->second;
    if (wrap(tb - ta) < 0) std::swap(ta, tb);
    const Eigen::Vector3d pa = point(ta), pb = point(tb);
    Threading t;
    t.plate = i;
    t.a = pa.head<2>();
    t.b = pb.head<2>();
    const Eigen::Vector3d d = (pb - pa).normalized(), w = Eigen::Vector3d::UnitZ().cross(d);
    const Eigen::Vector3d toward = local.linear().col(2).cross(d);
    t.tilt = std::atan2(-toward.z(), -toward.dot(w));
    t.gap_from_a = wrap(-ta);
    return t;
  }
  return std::nullopt;
}

geometry::Pose RingThreading::pose(const Threading& t) const {
  return plates_[t.plate].pose * ringThrough(t.a, t.b, ring_.major_radius, t.tilt, t.gap_from_a);
}

int RingThreading::gapAt(const Threading& t) const {
  const double half = 0.5 * ring_.gap_angle;
  if (std::abs(wrap(t.gap_from_a)) < half) return 0;
  if (std::abs(wrap(t.gap_from_a - ringAngleBetween(t.a, t.b, ring_.major_radius))) < half) return 1;
  return -1;
}

geometry::Pose RingThreading::keepGapOnCrossing(const geometry::Pose& base, const geometry::Pose& moved) const {
  for (const auto& plate : plates_) {
    const auto before = crossingAngles(plate, base);
    if (!before) continue;
    // The crossing the gap sits on (its angle in the ring's frame is within the gap), if any.
    const double half = 0.5 * ring_.gap_angle;
    std::optional<double> gap_crossing;
    if (std::abs(before->first) < half)
      gap_crossing = before->first;
    else if (std::abs(before->second) < half)
      gap_crossing = before->second;
    if (!gap_crossing) continue;
    const double at = *gap_crossing;
    const auto after = crossingAngles(plate, moved);
    if (!after) return moved;
    const double now =
        std::abs(wrap(after->first - at)) < std::abs(wrap(after->second - at)) ? after->first : after->second;
    geometry::Pose rolled = moved;
    rolled.linear() = moved.linear() * Eigen::AngleAxisd(wrap(now - at), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return rolled;
  }
  return moved;
}

geometry::Pose RingThreading::sample(std::mt19937& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Plate& plate = plates_[std::uniform_int_distribution<std::size_t>(0, plates_.size() - 1)(rng)];
  const double R = ring_.major_radius;
  // Kinds of crossing: 0 in a hole, 1 off the plate, 2 on the material (the gap there).
  auto kind = [&] {
    const double k = u(rng);
    return k < 0.45 ? 0 : k < 0.75 ? 1 : 2;
  };
  int ka = kind(), kb = kind();
  if (ka == 2 && kb == 2) kb = u(rng) < 0.5 ? 0 : 1;  // one gap only
  Eigen::Vector2d a = crossing(plate.params, ka, rng), b = crossing(plate.params, kb, rng);
  double c = (b - a).norm();
  for (int tries = 0; (c < 1e-3 || c > 2 * R - 1e-4) && tries < 20; ++tries) {
    b = crossing(plate.params, kb, rng);
    c = (b - a).norm();
  }
  if (c < 1e-3 || c > 2 * R - 1e-4) b = a + Eigen::Vector2d(R, 0).normalized() * R;  // a chord of R: always possible
  c = (b - a).norm();
  // The ring's plane about the chord: any, or near square to the plate (where the missing
  // arc can pass the plate and the hangs are).
  const double tilt =
      u(rng) < 0.4 ? 2 * std::numbers::pi * u(rng) : (u(rng) < 0.5 ? 1 : -1) * std::numbers::pi / 2 + 0.5 * gauss(rng);
  // The gap: at the material crossing (with a little play), else anywhere on the circle.
  const double gap_from_a = ka == 2   ? 0.25 * ring_.gap_angle * gauss(rng)
                            : kb == 2 ? ringAngleBetween(a, b, ring_.major_radius) + 0.25 * ring_.gap_angle * gauss(rng)
                                      : 2 * std::numbers::pi * u(rng);
  // Either way round: the same space taken, but turned over (what CenterHook asks for).
  return plate.pose * ringThrough(a, b, ring_.major_radius, tilt, gap_from_a, u(rng) < 0.5);
}

std::optional<std::pair<double, double>> RingThreading::crossingAngles(const Plate& plate,
                                                                       const geometry::Pose& pose) const {
  const geometry::Pose local = plate.pose.inverse(Eigen::Isometry) * pose;
  // z of the point at angle t: c + R (cos t * ex + sin t * ey) = c + A cos t + B sin t.
  const double R = ring_.major_radius, c = local.translation().z();
  const double A = R * local.linear()(2, 0), B = R * local.linear()(2, 1), m = std::hypot(A, B);
  if (m < 1e-9 || std::abs(c) >= m) return std::nullopt;
  const double phase = std::atan2(B, A), spread = std::acos(-c / m);
  return std::make_pair(wrap(phase + spread), wrap(phase - spread));
}

Eigen::Vector2d RingThreading::crossing(const geometry::CardParams& p, int kind, std::mt19937& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = ring_.minor_radius, R = ring_.major_radius;
  const double hw = 0.5 * p.width, hh = 0.5 * p.height;
  auto inHole = [&](const Eigen::Vector2d& q, double margin) {
    for (const auto& h : p.holes)
      if ((q - h.center).norm() < h.radius + margin) return true;
    return false;
  };
  if (kind == 0 && !p.holes.empty()) {
    const auto& h = p.holes[std::uniform_int_distribution<std::size_t>(0, p.holes.size() - 1)(rng)];
    const double rho = std::sqrt(u(rng)) * std::max(0.0, h.radius - r), phi = 2 * std::numbers::pi * u(rng);
    return h.center + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  for (int tries = 0; tries < 50; ++tries) {
    if (kind == 2) {
      const Eigen::Vector2d q((2 * u(rng) - 1) * hw, (2 * u(rng) - 1) * hh);
      if (!inHole(q, 0.0)) return q;
    } else {
      // Off the plate: a band one ring radius wide around its edges.
      const Eigen::Vector2d q((2 * u(rng) - 1) * (hw + R), (2 * u(rng) - 1) * (hh + R));
      if (std::abs(q.x()) > hw + r || std::abs(q.y()) > hh + r) return q;
    }
  }
  return {hw + R, 0.0};
}

}  // namespace tangle::object_planning
