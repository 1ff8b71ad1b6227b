#include "tangle/object_planning/ObjectSpace.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace tangle::object_planning {
namespace ob = ompl::base;

namespace {

class ValidityChecker final : public ob::StateValidityChecker {
 public:
  ValidityChecker(const ob::SpaceInformationPtr& si, ObjectSpace& space)
      : ob::StateValidityChecker(si), space_(space) {}
  bool isValid(const ob::State* state) const override { return space_.isValid(space_.toPose(state)); }

 private:
  ObjectSpace& space_;  // OMPL asks through const methods; the space's world is its scratch
};

// OMPL's bridge to our discretised motion check, so every planner checks motions the same way.
class MotionValidator final : public ob::MotionValidator {
 public:
  MotionValidator(const ob::SpaceInformationPtr& si, ObjectSpace& space) : ob::MotionValidator(si), space_(space) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = space_.isValid(space_.toPose(s2)) && space_.checkMotion(space_.toPose(s1), space_.toPose(s2)).valid;
    (ok ? valid_ : invalid_)++;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    // In order from the start, so the last valid state is the one before the first collision.
    const geometry::Pose a = space_.toPose(s1), b = space_.toPose(s2);
    if (geometry::rotationAngle(a, b) > space_.settings().max_rotation) {
      if (last_valid.first != nullptr) space_.toState(a, last_valid.first);
      last_valid.second = 0.0;
      invalid_++;
      return false;
    }
    const std::size_t n = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(space_.distance(a, b) / space_.settings().resolution)));
    for (std::size_t k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(n);
      if (!space_.isValid(geometry::interpolate(a, b, t))) {
        const double t_ok = static_cast<double>(k - 1) / static_cast<double>(n);
        if (last_valid.first != nullptr) space_.toState(geometry::interpolate(a, b, t_ok), last_valid.first);
        last_valid.second = t_ok;
        invalid_++;
        return false;
      }
    }
    valid_++;
    return true;
  }

 private:
  ObjectSpace& space_;  // OMPL asks through const methods; the space's world is its scratch
};

bool wanted(const scene::Obstacle& o, Obstacles which) {
  switch (which) {
    case Obstacles::All:
      return true;
    case Obstacles::Fixtures:
      return o.fixture;
    case Obstacles::NonFixtures:
      return !o.fixture;
  }
  return true;
}

}  // namespace

ObjectSpace::ObjectSpace(const scene::Scene& scene, Obstacles obstacles, ObjectSpaceSettings settings)
    : settings_(settings), frame_(scene.referencePose()) {
  if (!(settings_.resolution > 0)) throw std::invalid_argument("object space resolution must be positive");
  world_ = collision::makeFclCollisionWorld(scene.contact_tests);
  const geometry::Pose to_frame = frame_.inverse(Eigen::Isometry);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& o : scene.obstacles) {
    const geometry::Pose in_frame = to_frame * o.pose;
    if (o.fixture) {  // the bounds surround the fixtures
      const double r = collision::boundingRadius(o.shape.shape);
      lo = lo.cwiseMin(in_frame.translation() - Eigen::Vector3d::Constant(r));
      hi = hi.cwiseMax(in_frame.translation() + Eigen::Vector3d::Constant(r));
    }
    if (!wanted(o, obstacles)) continue;
    const auto id = world_->addBody(o.name, o.shape.shape, in_frame);
    (void)id;
    ++obstacle_count_;
  }
  object_ = world_->addBody(scene.object.name, scene.object.shape.shape, geometry::Pose::Identity());
  for (collision::BodyId a = 0; a < object_; ++a)
    world_->setStatic(a, true);  // the obstacles: only the object's contacts matter
  radius_ = world_->boundingRadius(object_);
  for (const auto& [name, named] : scene.poses) {
    const Eigen::Vector3d p = (to_frame * scene.worldPose(name)).translation();
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  if (lo.x() > hi.x()) lo = hi = Eigen::Vector3d::Zero();  // neither fixtures nor poses
  lo -= Eigen::Vector3d::Constant(settings_.bounds_margin);
  hi += Eigen::Vector3d::Constant(settings_.bounds_margin);

  space_ = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, lo[i]);
    bounds.setHigh(i, hi[i]);
  }
  space_->setBounds(bounds);
  // Rotation weighed by the object's radius: distances are then metres of point travel.
  space_->setSubspaceWeight(1, radius_);
  si_ = std::make_shared<ob::SpaceInformation>(space_);
  si_->setStateValidityChecker(std::make_shared<ValidityChecker>(si_, *this));
  si_->setMotionValidator(std::make_shared<MotionValidator>(si_, *this));
  si_->setStateValidityCheckingResolution(0.01);  // unused by our motion validator; kept sane
  si_->setup();
}

ObjectSpace::~ObjectSpace() = default;

double ObjectSpace::distance(const geometry::Pose& a, const geometry::Pose& b) const {
  return geometry::maxPointDisplacement(a, b, radius_);
}

bool ObjectSpace::isValid(const geometry::Pose& pose) {
  ++state_checks_;
  if (obstacle_count_ == 0) return true;
  world_->setPose(object_, pose);
  return !world_->firstContact(object_).has_value();
}

std::string ObjectSpace::contactAt(const geometry::Pose& pose) {
  world_->setPose(object_, pose);
  const auto contact = world_->firstContact(object_);
  return contact ? world_->name(contact->b) : std::string();
}

collision::MotionCheckResult ObjectSpace::checkMotion(const geometry::Pose& a, const geometry::Pose& b) {
  return checkMotion(a, b, settings_.resolution);
}

collision::MotionCheckResult ObjectSpace::checkMotion(const geometry::Pose& a, const geometry::Pose& b,
                                                      double resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("ObjectSpace::checkMotion: the resolution must be positive");
  if (geometry::rotationAngle(a, b) > settings_.max_rotation) {
    collision::MotionCheckResult too_far;
    too_far.valid = false;
    too_far.invalid_at = 0.0;
    return too_far;
  }
  if (obstacle_count_ == 0) return {};
  collision::MotionCheckSettings s;
  s.resolution = resolution;
  auto result = collision::checkMotion(*world_, object_, a, b, s);
  state_checks_ += result.states_checked;
  return result;
}

bool ObjectSpace::inBounds(const geometry::Pose& pose) const {
  const auto& b = space_->getBounds();
  for (int i = 0; i < 3; ++i)
    if (pose.translation()[i] < b.low[i] || pose.translation()[i] > b.high[i]) return false;
  return true;
}

void ObjectSpace::toState(const geometry::Pose& pose, ob::State* state) const {
  auto* s = state->as<ob::SE3StateSpace::StateType>();
  s->setXYZ(pose.translation().x(), pose.translation().y(), pose.translation().z());
  const Eigen::Quaterniond q = geometry::orientationOf(pose);
  s->rotation().w = q.w();
  s->rotation().x = q.x();
  s->rotation().y = q.y();
  s->rotation().z = q.z();
}

geometry::Pose ObjectSpace::toPose(const ob::State* state) const {
  const auto* s = state->as<ob::SE3StateSpace::StateType>();
  const auto& r = s->rotation();
  return geometry::makePose(Eigen::Vector3d(s->getX(), s->getY(), s->getZ()), Eigen::Quaterniond(r.w, r.x, r.y, r.z));
}

}  // namespace tangle::object_planning

namespace tangle::object_planning {
namespace {

// FNV-1a over a canonical text: stable across machines and builds.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ull;
    }
    h ^= 0xff;  // separator
    h *= 1099511628211ull;
  }
  void add(double v) {
    // Rounded to 1e-9 so that parse/print round trips do not change the fingerprint.
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.9f", std::abs(v) < 5e-10 ? 0.0 : v);
    add(std::string(buf));
  }
};

std::string hexOf(const Fnv& f) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(f.h));
  return hex;
}

void addShape(Fnv& f, const scene::ShapeSpec& s) {
  f.add(s.type);
  collision::forEachParameter(
      s.shape, [&](double x) { f.add(x); }, [&](long long i) { f.add(std::to_string(i)); });
}

}  // namespace

std::string geometryFingerprint(const scene::Scene& scene, double resolution) {
  Fnv f;
  f.add("tangle-roadmap-geometry/1");
  f.add(resolution);
  addShape(f, scene.object.shape);
  std::vector<const scene::Obstacle*> fixtures;
  for (const auto& o : scene.obstacles)
    if (o.fixture) fixtures.push_back(&o);
  std::sort(fixtures.begin(), fixtures.end(), [](auto* a, auto* b) { return a->name < b->name; });
  for (const auto* o : fixtures) {
    f.add(o->name);
    addShape(f, o->shape);
  }
  return hexOf(f);
}

std::string objectFingerprint(const scene::Scene& scene) {
  Fnv f;
  f.add("tangle-roadmap-object/1");
  addShape(f, scene.object.shape);
  return hexOf(f);
}

std::vector<FixturePose> fixturePoses(const scene::Scene& scene) {
  const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
  std::vector<FixturePose> out;
  for (const auto& o : scene.obstacles)
    if (o.fixture) out.push_back({o.name, to_frame * o.pose});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::string fixtureDifference(const std::vector<FixturePose>& stored, const std::vector<FixturePose>& current) {
  if (stored.size() != current.size()) return "the number of fixtures differs";
  for (std::size_t i = 0; i < stored.size(); ++i) {
    if (stored[i].name != current[i].name) return "fixture '" + stored[i].name + "' is missing";
    const double dt = (stored[i].pose.translation() - current[i].pose.translation()).norm();
    const double dr = geometry::rotationAngle(stored[i].pose, current[i].pose);
    if (dt > 1e-5 || dr > 1e-4)
      return "fixture '" + stored[i].name + "' moved against the reference frame by " + std::to_string(dt) + " m and " +
             std::to_string(dr) + " rad";
  }
  return "";
}

}  // namespace tangle::object_planning
