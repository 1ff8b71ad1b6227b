// The split ring's own samplers: the missing arc aimed at the fixtures' surfaces, threading
// coordinates against plate fixtures (RingThreading.h), rolls about the ring's axis (its
// symmetry: a rolled ring takes almost the same space, so a threaded ring stays threaded).
#include <numbers>
#include <stdexcept>

#include "tangle/object_planning/PassageSamplers.h"
#include "tangle/object_planning/RingThreading.h"

namespace tangle::object_planning {
namespace {

Eigen::Vector3d unitAround(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Vector3d any = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = axis.cross(any).normalized(), e2 = axis.cross(e1);
  return std::cos(angle) * e1 + std::sin(angle) * e2;
}

const geometry::RingParams& ringOf(const scene::Scene& scene) {
  const auto* ring = std::get_if<collision::SplitRing>(&scene.object.shape.shape);
  if (ring == nullptr) throw std::invalid_argument("ring samplers: the object is not a split ring");
  return ring->params;
}

// The missing arc across a fixture's surface: the ring's tangent at the gap along the
// surface normal, its gap point just under the surface (up to the width of the gap), turned
// at random about the normal.
class StraddleSampler final : public PoseSampler {
 public:
  explicit StraddleSampler(const scene::Scene& scene) : ring_(ringOf(scene)), surface_(fixtureSurfaces(scene)) {}
  const char* name() const override { return "straddle"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext&) const override {
    if (surface_.empty()) return std::nullopt;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    auto [p, n] = surface_.sample(rng);
    const double gap_width = 2 * ring_.major_radius * std::sin(ring_.gap_angle / 2) - 2 * ring_.minor_radius;
    const Eigen::Vector3d gap_point =
        p - n * (u(rng) * std::max(gap_width, 0.0)) + 0.001 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d yr = u(rng) < 0.5 ? n : Eigen::Vector3d(-n);
    const Eigen::Vector3d xr = unitAround(yr, 2 * std::numbers::pi * u(rng));
    geometry::Pose pose = geometry::Pose::Identity();
    pose.linear().col(0) = xr;
    pose.linear().col(1) = yr;
    pose.linear().col(2) = xr.cross(yr);
    pose.translation() = gap_point - ring_.major_radius * xr;
    return pose;
  }

 private:
  geometry::RingParams ring_;
  geometry::SurfacePoints surface_;
};

class CrossingSampler final : public PoseSampler {
 public:
  explicit CrossingSampler(std::shared_ptr<const RingThreading> crossings) : crossings_(std::move(crossings)) {}
  const char* name() const override { return "crossing"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext&) const override {
    if (crossings_->empty()) return std::nullopt;
    return crossings_->sample(rng);
  }

 private:
  std::shared_ptr<const RingThreading> crossings_;
};

// Near a vertex: a roll about the ring's own axis, or a Gaussian step with the gap kept on
// its crossing of a plate.
class RingPerturbSampler final : public PoseSampler {
 public:
  RingPerturbSampler(std::shared_ptr<const RingThreading> crossings, SamplerScales scales)
      : crossings_(std::move(crossings)), scales_(scales) {}
  const char* name() const override { return "ring perturb"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    if (context.roadmap.vertices().empty()) return std::nullopt;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const geometry::Pose base = context.roadmap.vertices()[context.pick_base()].pose;
    if (u(rng) < 0.5) {
      geometry::Pose rolled = base;
      rolled.linear() = Eigen::AngleAxisd((u(rng) - 0.5) * std::numbers::pi, base.linear().col(2)) * base.linear();
      return rolled;
    }
    // Small steps thread the passages; large ones cross open space in few vertices.
    const double scale = u(rng) < 0.5 ? 1.0 : 10.0;
    const Eigen::Vector3d w(gauss(rng), gauss(rng), gauss(rng));
    geometry::Pose moved = base;
    moved.translation() += scale * scales_.sigma_position * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    moved.linear() = Eigen::AngleAxisd(scale * scales_.sigma_angle * w.norm(), w.normalized()) * base.linear();
    return crossings_->empty() ? moved : crossings_->keepGapOnCrossing(base, moved);
  }

 private:
  std::shared_ptr<const RingThreading> crossings_;
  SamplerScales scales_;
};

// A walk's step: a roll about the ring's axis (how the gap gets from one crossing to the
// other, CenterHook's way out), a step in threading coordinates when the ring threads a
// plate (each crossing slides over the plate, the plane tilts, the gap stays on its
// crossing or moves along the ring: the passages are wide there and thin sheets in SE(3)'s
// own coordinates), else a constant twist.
class RingWalk final : public WalkModel {
 public:
  RingWalk(std::shared_ptr<const RingThreading> crossings, double major_radius, SamplerScales scales, RingSamplerShares shares)
      : crossings_(std::move(crossings)), R_(major_radius), scales_(scales), shares_(shares) {}
  const char* name() const override { return "ring"; }
  WalkStep start(const geometry::Pose& from, std::mt19937& rng) const override {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const bool roll = u(rng) < shares_.walk_roll;
    const double roll_angle = (u(rng) < 0.5 ? 1 : -1) * shares_.walk_roll_step;
    const double sp = scales_.walk_step * scales_.sigma_position, sa = scales_.walk_step * scales_.sigma_angle;
    const Eigen::Vector3d dp = sp * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d w = sa * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    auto threaded = crossings_->empty() ? std::nullopt : crossings_->threading(from);
    const int gap_at = threaded ? crossings_->gapAt(*threaded) : -1;
    const double R = R_;
    const double gap_offset = !threaded     ? 0.0
                              : gap_at == 1 ? threaded->gap_from_a - ringAngleBetween(threaded->a, threaded->b, R)
                                            : threaded->gap_from_a;
    const Eigen::Vector2d da = sp * Eigen::Vector2d(gauss(rng), gauss(rng)), db = sp * Eigen::Vector2d(gauss(rng), gauss(rng));
    const double dtilt = sa * gauss(rng), dgap = sa * gauss(rng);
    auto crossings = crossings_;
    return [=](const geometry::Pose& at) mutable -> std::optional<geometry::Pose> {
      geometry::Pose to = at;
      if (roll) {
        to.linear() = Eigen::AngleAxisd(roll_angle, at.linear().col(2)) * at.linear();
        return to;
      }
      if (threaded) {
        auto& t = *threaded;
        t.a += da;
        t.b += db;
        t.tilt += dtilt;
        const double c = (t.b - t.a).norm();
        if (c < 1e-3 || c > 2 * R) return std::nullopt;
        t.gap_from_a = gap_at == 0 ? gap_offset : gap_at == 1 ? ringAngleBetween(t.a, t.b, R) + gap_offset : t.gap_from_a + dgap;
        return crossings->pose(t);
      }
      to.translation() += dp;
      if (w.norm() > 0) to.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()) * at.linear();
      return to;
    };
  }

 private:
  std::shared_ptr<const RingThreading> crossings_;
  double R_;
  SamplerScales scales_;
  RingSamplerShares shares_;
};

}  // namespace

PassageSampling ringPassageSampling(const scene::Scene& scene, SamplerScales scales, RingSamplerShares shares) {
  const auto& ring = ringOf(scene);
  auto crossings = std::make_shared<const RingThreading>(scene, ring);
  PassageSampling out;
  out.name = crossings->empty() ? "split ring" : "split ring threading plates";
  out.samplers.push_back({std::make_shared<StraddleSampler>(scene), shares.straddle});
  if (!crossings->empty()) out.samplers.push_back({std::make_shared<CrossingSampler>(crossings), shares.crossing});
  out.samplers.push_back({std::make_shared<RingPerturbSampler>(crossings, scales), shares.perturb});
  out.walk = std::make_shared<RingWalk>(crossings, ring.major_radius, scales, shares);
  return out;
}

}  // namespace tangle::object_planning
