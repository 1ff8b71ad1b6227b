// The split ring's own samplers: the missing arc aimed at the fixtures' surfaces, threading
// coordinates against plate fixtures (RingThreading.h), rolls about the ring's axis (its
// symmetry: a rolled ring takes almost the same space, so a threaded ring stays threaded).
// The same samplers serve a plate (the object) threaded on a fixed split ring (the fixture):
// they draw the ring's pose relative to the plate, and the object's pose follows from it.
#include <numbers>
#include <stdexcept>

#include "tangle/plugins/split_ring/RingThreading.h"
#include "tangle/plugins/split_ring/SplitRingSampling.h"

namespace tangle::object_planning {
namespace {

Eigen::Vector3d unitAround(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Vector3d any = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = axis.cross(any).normalized(), e2 = axis.cross(e1);
  return std::cos(angle) * e1 + std::sin(angle) * e2;
}

// Where the samplers' ring poses live. The ring is the object: they are object poses. The ring
// is a fixture at `fixed` (reference frame): they are the ring's pose in the object's frame, T,
// and the object's pose is fixed * T^-1 (the threading is the same relation seen from the
// other body).
struct RingFrame {
  std::optional<geometry::Pose> fixed;
  [[nodiscard]] geometry::Pose toObject(const geometry::Pose& ring) const {
    return fixed ? geometry::Pose(*fixed * ring.inverse(Eigen::Isometry)) : ring;
  }
  [[nodiscard]] geometry::Pose toRing(const geometry::Pose& object) const {
    return fixed ? geometry::Pose(object.inverse(Eigen::Isometry) * *fixed) : object;
  }
};

// The missing arc across a fixture's surface: the ring's tangent at the gap along the
// surface normal, its gap point just under the surface (up to the width of the gap), turned
// at random about the normal.
class StraddleSampler final : public PoseSampler {
 public:
  StraddleSampler(const geometry::RingParams& ring, geometry::SurfacePoints surface, RingFrame frame)
      : ring_(ring), surface_(std::move(surface)), frame_(std::move(frame)) {}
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
    return frame_.toObject(pose);
  }

 private:
  geometry::RingParams ring_;
  geometry::SurfacePoints surface_;
  RingFrame frame_;
};

class CrossingSampler final : public PoseSampler {
 public:
  CrossingSampler(std::shared_ptr<const RingThreading> crossings, RingFrame frame)
      : crossings_(std::move(crossings)), frame_(std::move(frame)) {}
  const char* name() const override { return "crossing"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext&) const override {
    if (crossings_->empty()) return std::nullopt;
    return frame_.toObject(crossings_->sample(rng));
  }

 private:
  std::shared_ptr<const RingThreading> crossings_;
  RingFrame frame_;
};

// Near a vertex: a roll about the ring's own axis, or a Gaussian step with the gap kept on
// its crossing of a plate.
class RingPerturbSampler final : public PoseSampler {
 public:
  RingPerturbSampler(std::shared_ptr<const RingThreading> crossings, SamplerScales scales, RingFrame frame)
      : crossings_(std::move(crossings)), scales_(scales), frame_(std::move(frame)) {}
  const char* name() const override { return "ring perturb"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    if (context.roadmap.vertices().empty()) return std::nullopt;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> gauss(0.0, 1.0);
    const geometry::Pose base = frame_.toRing(context.roadmap.vertices()[context.pick_base()].pose);
    if (u(rng) < 0.5) {
      geometry::Pose rolled = base;
      rolled.linear() = Eigen::AngleAxisd((u(rng) - 0.5) * std::numbers::pi, base.linear().col(2)) * base.linear();
      return frame_.toObject(rolled);
    }
    // Small steps thread the passages; large ones cross open space in few vertices.
    const double scale = u(rng) < 0.5 ? 1.0 : 10.0;
    const Eigen::Vector3d w(gauss(rng), gauss(rng), gauss(rng));
    geometry::Pose moved = base;
    moved.translation() += scale * scales_.sigma_position * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    moved.linear() = Eigen::AngleAxisd(scale * scales_.sigma_angle * w.norm(), w.normalized()) * base.linear();
    return frame_.toObject(crossings_->empty() ? moved : crossings_->keepGapOnCrossing(base, moved));
  }

 private:
  std::shared_ptr<const RingThreading> crossings_;
  SamplerScales scales_;
  RingFrame frame_;
};

// A walk's step: a roll about the ring's axis (how the gap gets from one crossing to the
// other, CenterHook's way out), a step in threading coordinates when the ring threads a
// plate (each crossing slides over the plate, the plane tilts, the gap stays on its
// crossing or moves along the ring: the passages are wide there and thin sheets in SE(3)'s
// own coordinates), else a constant twist.
class RingWalk final : public WalkModel {
 public:
  RingWalk(std::shared_ptr<const RingThreading> crossings, double major_radius, SamplerScales scales,
           RingSamplerShares shares, RingFrame frame)
      : crossings_(std::move(crossings)),
        R_(major_radius),
        scales_(scales),
        shares_(shares),
        frame_(std::move(frame)) {}
  const char* name() const override { return "ring"; }
  WalkStep start(const geometry::Pose& from_object, std::mt19937& rng) const override {
    const geometry::Pose from = frame_.toRing(from_object);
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
    const Eigen::Vector2d da = sp * Eigen::Vector2d(gauss(rng), gauss(rng)),
                          db = sp * Eigen::Vector2d(gauss(rng), gauss(rng));
    const double dtilt = sa * gauss(rng), dgap = sa * gauss(rng);
    auto crossings = crossings_;
    const RingFrame frame = frame_;
    return [=](const geometry::Pose& at_object) mutable -> std::optional<geometry::Pose> {
      const geometry::Pose at = frame.toRing(at_object);
      geometry::Pose to = at;
      if (roll) {
        to.linear() = Eigen::AngleAxisd(roll_angle, at.linear().col(2)) * at.linear();
        return frame.toObject(to);
      }
      if (threaded) {
        auto& t = *threaded;
        t.a += da;
        t.b += db;
        t.tilt += dtilt;
        const double c = (t.b - t.a).norm();
        if (c < 1e-3 || c > 2 * R) return std::nullopt;
        t.gap_from_a = gap_at == 0   ? gap_offset
                       : gap_at == 1 ? ringAngleBetween(t.a, t.b, R) + gap_offset
                                     : t.gap_from_a + dgap;
        return frame.toObject(crossings->pose(t));
      }
      to.translation() += dp;
      if (w.norm() > 0) to.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()) * at.linear();
      return frame.toObject(to);
    };
  }

 private:
  std::shared_ptr<const RingThreading> crossings_;
  double R_;
  SamplerScales scales_;
  RingSamplerShares shares_;
  RingFrame frame_;
};

// One walk model per ring: a walk takes one of them at random.
class AnyOfWalks final : public WalkModel {
 public:
  explicit AnyOfWalks(std::vector<std::shared_ptr<const WalkModel>> walks) : walks_(std::move(walks)) {}
  const char* name() const override { return walks_.front()->name(); }
  WalkStep start(const geometry::Pose& from, std::mt19937& rng) const override {
    return walks_[std::uniform_int_distribution<std::size_t>(0, walks_.size() - 1)(rng)]->start(from, rng);
  }

 private:
  std::vector<std::shared_ptr<const WalkModel>> walks_;
};

// The fixed split rings a plate object can thread, in the reference frame.
std::vector<std::pair<geometry::RingParams, geometry::Pose>> fixedRings(const scene::Scene& scene) {
  std::vector<std::pair<geometry::RingParams, geometry::Pose>> rings;
  if (!std::holds_alternative<collision::HoledPlate>(scene.object.shape.shape)) return rings;
  const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
  for (const auto& o : scene.obstacles)
    if (const auto* ring = std::get_if<collision::SplitRing>(&o.shape.shape); o.fixture && ring)
      rings.emplace_back(ring->params, to_frame * o.pose);
  return rings;
}

}  // namespace

PassageSampling ringPassageSampling(const scene::Scene& scene, SamplerScales scales, RingSamplerShares shares) {
  PassageSampling out;
  if (std::holds_alternative<collision::SplitRing>(scene.object.shape.shape)) {
    const auto& ring = std::get<collision::SplitRing>(scene.object.shape.shape).params;
    auto crossings = std::make_shared<const RingThreading>(scene, ring);
    out.name = crossings->empty() ? "split ring" : "split ring threading plates";
    out.samplers.push_back(
        {std::make_shared<StraddleSampler>(ring, fixtureSurfaces(scene), RingFrame{}), shares.straddle});
    if (!crossings->empty())
      out.samplers.push_back({std::make_shared<CrossingSampler>(crossings, RingFrame{}), shares.crossing});
    out.samplers.push_back({std::make_shared<RingPerturbSampler>(crossings, scales, RingFrame{}), shares.perturb});
    out.walk = std::make_shared<RingWalk>(crossings, ring.major_radius, scales, shares, RingFrame{});
    return out;
  }
  // The plate threaded on fixed rings: each ring's samplers, the shares split between them,
  // drawing the ring against the plate in the plate's own frame.
  const auto rings = fixedRings(scene);
  if (rings.empty())
    throw std::invalid_argument("ring samplers: the object is not a split ring, nor a plate with a split ring fixture");
  const geometry::CardParams& plate = std::get<collision::HoledPlate>(scene.object.shape.shape).params;
  const geometry::SurfacePoints plate_surface(*collision::surfaceMesh(scene.object.shape.shape),
                                              geometry::Pose::Identity());
  const double each = 1.0 / static_cast<double>(rings.size());
  std::vector<std::shared_ptr<const WalkModel>> walks;
  out.name = "plate threaded on a fixed split ring";
  for (const auto& [ring, pose] : rings) {
    const RingFrame frame{pose};
    auto crossings = std::make_shared<const RingThreading>(
        ring, std::vector<RingThreading::Plate>{{geometry::Pose::Identity(), plate}});
    out.samplers.push_back({std::make_shared<StraddleSampler>(ring, plate_surface, frame), each * shares.straddle});
    out.samplers.push_back({std::make_shared<CrossingSampler>(crossings, frame), each * shares.crossing});
    out.samplers.push_back({std::make_shared<RingPerturbSampler>(crossings, scales, frame), each * shares.perturb});
    walks.push_back(std::make_shared<RingWalk>(crossings, ring.major_radius, scales, shares, frame));
  }
  out.walk = std::make_shared<AnyOfWalks>(std::move(walks));
  return out;
}

SamplingPlugin splitRingSamplingPlugin() {
  const RingSamplerShares d;
  SamplingPlugin p;
  p.name = "split_ring_threading";
  p.description =
      "a split ring (the object, or a fixture a plate object is threaded on): the missing arc across the fixtures' "
      "surfaces, threading coordinates against plate fixtures, rolls about the ring's axis";
  p.parameters = {
      {"straddle", d.straddle, 0.0, 1.0, "share of samples with the missing arc across a fixture's surface"},
      {"crossing", d.crossing, 0.0, 1.0, "share drawn by where the ring crosses a plate fixture"},
      {"perturb", d.perturb, 0.0, 1.0, "share of vertex moves: rolls about the axis, twists keeping the gap"},
      {"walk_roll", d.walk_roll, 0.0, 1.0, "of the walks, the share that roll the ring about its axis"},
      {"walk_roll_step", d.walk_roll_step, 0.0, 3.2, "a rolling walk's step [rad]"},
  };
  p.make = [](const scene::Scene& scene, SamplerScales scales, const SamplerParameters& v) {
    return ringPassageSampling(
        scene, scales,
        {v.at("straddle"), v.at("crossing"), v.at("perturb"), v.at("walk_roll"), v.at("walk_roll_step")});
  };
  return p;
}

}  // namespace tangle::object_planning
