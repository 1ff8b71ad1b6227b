#include "tangle/object_planning/PassageSamplers.h"

#include <ompl/base/spaces/SE3StateSpace.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tangle/geometry/MeshSampling.h"

namespace tangle::object_planning {
namespace {

Eigen::Quaterniond uniformRotation(std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  return Eigen::Quaterniond(Eigen::Vector4d(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized());
}

geometry::Pose twisted(const geometry::Pose& base, const Eigen::Vector3d& dp, const Eigen::Vector3d& w) {
  geometry::Pose moved = base;
  moved.translation() += dp;
  if (w.norm() > 0) moved.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()) * base.linear();
  return moved;
}

Eigen::Vector3d gaussian3(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> gauss(0.0, sigma);
  return {gauss(rng), gauss(rng), gauss(rng)};
}

// Where samples near the fixtures fall: the fixtures' bounding box (reference frame) grown by
// the object's radius, so the object can touch any of their faces from outside.
struct Region {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());

  explicit Region(const scene::Scene& scene) {
    const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
    for (const auto& o : scene.obstacles) {
      if (!o.fixture) continue;
      const auto mesh = collision::surfaceMesh(o.shape.shape);
      for (const auto& v : mesh->vertices) {
        const Eigen::Vector3d p = to_frame * o.pose * v;
        low = low.cwiseMin(p);
        high = high.cwiseMax(p);
      }
    }
    const double grow = collision::boundingRadius(scene.object.shape.shape);
    low.array() -= grow;
    high.array() += grow;
  }
  [[nodiscard]] bool empty() const { return !(low.array() <= high.array()).all(); }
};

Eigen::Vector3d uniformIn(const Eigen::Vector3d& low, const Eigen::Vector3d& high, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return {low.x() + u(rng) * (high.x() - low.x()), low.y() + u(rng) * (high.y() - low.y()),
          low.z() + u(rng) * (high.z() - low.z())};
}

// The space's own bounds, for samplers with no fixtures to be near.
std::pair<Eigen::Vector3d, Eigen::Vector3d> spaceBounds(const ObjectSpace& space) {
  const auto& b = space.spaceInformation()->getStateSpace()->as<ompl::base::SE3StateSpace>()->getBounds();
  return {{b.low[0], b.low[1], b.low[2]}, {b.high[0], b.high[1], b.high[2]}};
}

class UniformSampler final : public PoseSampler {
 public:
  const char* name() const override { return "uniform"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    const auto [low, high] = spaceBounds(context.space);
    return geometry::makePose(uniformIn(low, high, rng), uniformRotation(rng));
  }
};

// A pose near the fixtures, or anywhere in the bounds when there are none.
geometry::Pose nearFixtures(const Region& region, const SamplingContext& context, std::mt19937& rng) {
  const auto [low, high] = region.empty() ? spaceBounds(context.space) : std::pair{region.low, region.high};
  return geometry::makePose(uniformIn(low, high, rng), uniformRotation(rng));
}

class GaussianSampler final : public PoseSampler {
 public:
  GaussianSampler(const scene::Scene& scene, SamplerScales scales) : region_(scene), scales_(scales) {}
  const char* name() const override { return "gaussian"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    const geometry::Pose a = nearFixtures(region_, context, rng);
    const geometry::Pose b =
        twisted(a, gaussian3(rng, 3 * scales_.sigma_position), gaussian3(rng, 3 * scales_.sigma_angle));
    const bool free_a = context.space.isValid(a), free_b = context.space.isValid(b);
    if (free_a == free_b) return std::nullopt;
    return free_a ? a : b;
  }

 private:
  Region region_;
  SamplerScales scales_;
};

class BridgeSampler final : public PoseSampler {
 public:
  BridgeSampler(const scene::Scene& scene, SamplerScales scales) : region_(scene), scales_(scales) {}
  const char* name() const override { return "bridge"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    const geometry::Pose a = nearFixtures(region_, context, rng);
    if (context.space.isValid(a)) return std::nullopt;
    const geometry::Pose b =
        twisted(a, gaussian3(rng, 5 * scales_.sigma_position), gaussian3(rng, 5 * scales_.sigma_angle));
    if (context.space.isValid(b)) return std::nullopt;
    const geometry::Pose mid = geometry::interpolate(a, b, 0.5);
    if (!context.space.isValid(mid)) return std::nullopt;
    return mid;
  }

 private:
  Region region_;
  SamplerScales scales_;
};

class ContactSampler final : public PoseSampler {
 public:
  ContactSampler(const scene::Scene& scene, SamplerScales scales)
      : fixtures_(fixtureSurfaces(scene)),
        object_(*collision::surfaceMesh(scene.object.shape.shape), geometry::Pose::Identity()),
        scales_(scales) {}
  const char* name() const override { return "contact"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    if (fixtures_.empty() || object_.empty()) return std::nullopt;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const auto [pf, nf] = fixtures_.sample(rng);
    const auto [po, no] = object_.sample(rng);
    // The object's normal against the fixture's, then any turn about the fixture's normal.
    const Eigen::Matrix3d rotation = Eigen::AngleAxisd(2 * std::numbers::pi * u(rng), nf).toRotationMatrix() *
                                     Eigen::Quaterniond::FromTwoVectors(no, -nf).toRotationMatrix();
    geometry::Pose pose = geometry::Pose::Identity();
    pose.linear() = rotation;
    pose.translation() = pf + nf * (u(rng) * scales_.contact_gap) - rotation * po;
    // Retraction: out along the fixture's normal while the object still hits something.
    for (std::size_t k = 0; k <= scales_.retraction_steps; ++k) {
      if (context.space.isValid(pose)) return pose;
      pose.translation() += nf * scales_.contact_gap;
    }
    return std::nullopt;
  }

 private:
  geometry::SurfacePoints fixtures_;
  geometry::SurfacePoints object_;
  SamplerScales scales_;
};

class PerturbSampler final : public PoseSampler {
 public:
  explicit PerturbSampler(SamplerScales scales) : scales_(scales) {}
  const char* name() const override { return "perturb"; }
  std::optional<geometry::Pose> sample(std::mt19937& rng, const SamplingContext& context) const override {
    if (context.roadmap.vertices().empty()) return std::nullopt;
    const geometry::Pose base = context.roadmap.vertices()[context.pick_base()].pose;
    // Small steps thread the passages; large ones cross open space in few vertices.
    const double scale = std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.5 ? 1.0 : 10.0;
    return twisted(base, gaussian3(rng, scale * scales_.sigma_position), gaussian3(rng, scale * scales_.sigma_angle));
  }

 private:
  SamplerScales scales_;
};

class TwistWalk final : public WalkModel {
 public:
  explicit TwistWalk(SamplerScales scales) : scales_(scales) {}
  const char* name() const override { return "twist"; }
  WalkStep start(const geometry::Pose&, std::mt19937& rng) const override {
    const Eigen::Vector3d dp = gaussian3(rng, scales_.walk_step * scales_.sigma_position);
    const Eigen::Vector3d w = gaussian3(rng, scales_.walk_step * scales_.sigma_angle);
    return [dp, w](const geometry::Pose& from) -> std::optional<geometry::Pose> { return twisted(from, dp, w); };
  }

 private:
  SamplerScales scales_;
};

}  // namespace

geometry::SurfacePoints fixtureSurfaces(const scene::Scene& scene) {
  const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
  geometry::SurfacePoints points;
  for (const auto& o : scene.obstacles)
    if (o.fixture) points.add(*collision::surfaceMesh(o.shape.shape), to_frame * o.pose);
  return points;
}

std::shared_ptr<const PoseSampler> uniformSampler() { return std::make_shared<UniformSampler>(); }
std::shared_ptr<const PoseSampler> gaussianSampler(const scene::Scene& scene, SamplerScales scales) {
  return std::make_shared<GaussianSampler>(scene, scales);
}
std::shared_ptr<const PoseSampler> bridgeSampler(const scene::Scene& scene, SamplerScales scales) {
  return std::make_shared<BridgeSampler>(scene, scales);
}
std::shared_ptr<const PoseSampler> contactSampler(const scene::Scene& scene, SamplerScales scales) {
  return std::make_shared<ContactSampler>(scene, scales);
}
std::shared_ptr<const PoseSampler> perturbSampler(SamplerScales scales) {
  return std::make_shared<PerturbSampler>(scales);
}
std::shared_ptr<const WalkModel> twistWalk(SamplerScales scales) { return std::make_shared<TwistWalk>(scales); }

PassageSampling generalPassageSampling(const scene::Scene& scene, SamplerScales scales, GeneralSamplerShares shares) {
  PassageSampling out;
  out.name = "general";
  out.samplers = {{contactSampler(scene, scales), shares.contact},
                  {gaussianSampler(scene, scales), shares.gaussian},
                  {bridgeSampler(scene, scales), shares.bridge},
                  {perturbSampler(scales), shares.perturb}};
  out.walk = twistWalk(scales);
  return out;
}

scene::Scene withPaddedObject(const scene::Scene& scene, double padding) {
  if (!std::isfinite(padding) || padding < 0)
    throw std::invalid_argument("withPaddedObject: the padding must be finite and not negative");
  scene::Scene padded = scene;
  padded.object.shape.shape = collision::grownShape(scene.object.shape.shape, padding);
  return padded;
}

}  // namespace tangle::object_planning
