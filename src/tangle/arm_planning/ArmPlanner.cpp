#include "tangle/arm_planning/ArmPlanner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

#include <algorithm>
#include <chrono>
#include <numbers>

#include "tangle/collision/MotionCheck.h"
#include "tangle/object_planning/Planners.h"

namespace tangle::arm_planning {
namespace ob = ompl::base;

const char* toString(ArmPlanStatus status) {
  switch (status) {
    case ArmPlanStatus::Success:
      return "success";
    case ArmPlanStatus::InvalidStart:
      return "invalid_start";
    case ArmPlanStatus::InvalidGoal:
      return "invalid_goal";
    case ArmPlanStatus::NoPath:
      return "no_path";
    case ArmPlanStatus::Timeout:
      return "timeout";
    case ArmPlanStatus::IkFailed:
      return "ik_failed";
    case ArmPlanStatus::Jump:
      return "jump";
  }
  return "unknown";
}

namespace {

Eigen::VectorXd fromState(const ob::State* s, Eigen::Index n) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  Eigen::VectorXd q(n);
  for (Eigen::Index i = 0; i < n; ++i) q[i] = v->values[i];
  return q;
}

void toState(const Eigen::VectorXd& q, ob::State* s) {
  auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  for (Eigen::Index i = 0; i < q.size(); ++i) v->values[i] = q[i];
}

class Validity final : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, ArmPlanner& p, Eigen::Index n)
      : ob::StateValidityChecker(si), p_(p), n_(n) {}
  bool isValid(const ob::State* s) const override { return p_.isValid(fromState(s, n_)); }

 private:
  ArmPlanner& p_;  // OMPL asks through const methods; the planner's scratch is its own
  Eigen::Index n_;
};

class Motion final : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, ArmPlanner& p, Eigen::Index n) : ob::MotionValidator(si), p_(p), n_(n) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = p_.checkMotion(fromState(a, n_), fromState(b, n_));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last) const override {
    const Eigen::VectorXd qa = fromState(a, n_), qb = fromState(b, n_);
    const std::size_t steps = 64;
    for (std::size_t k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      if (!p_.checkMotion(qa + (t - 1.0 / steps) * (qb - qa), qa + t * (qb - qa))) {
        if (last.first != nullptr) toState(qa + (t - 1.0 / steps) * (qb - qa), last.first);
        last.second = t - 1.0 / steps;
        invalid_++;
        return false;
      }
    }
    valid_++;
    return true;
  }

 private:
  ArmPlanner& p_;  // OMPL asks through const methods; the planner's scratch is its own
  Eigen::Index n_;
};

}  // namespace

ArmPlanner::ArmPlanner(robot::RobotCollision& collision, const std::string& group, const Eigen::VectorXd& rest,
                       ArmPlanningSettings settings)
    : collision_(collision), group_(collision.model().group(group)), full_(rest), settings_(settings) {
  const auto& model = collision.model();
  const auto n = static_cast<Eigen::Index>(group_.variables.size());
  // Reach of each joint: a bound, in every configuration, on the distance of any point it
  // moves (the links below it, hand and fingers included) from its axis, so a bound on how
  // far such a point moves per radian (measured in one configuration, a folded arm would
  // under-sample an extended one).
  // A prismatic joint moves every point below it as far as itself.
  reach_ = robot::chainReach(model, group_);
  // Only the group's links (below its first joint) move: only their pairs need checking.
  collision_.setMovingLinks(robot::linksMovedBy(model, group_));
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& v = model.variables()[static_cast<std::size_t>(group_.variables[static_cast<std::size_t>(i)])];
    const double centre = rest[group_.variables[static_cast<std::size_t>(i)]];
    continuous_.push_back(v.continuous);
    bounds.setLow(static_cast<unsigned>(i), v.continuous ? centre - std::numbers::pi : v.lower);
    bounds.setHigh(static_cast<unsigned>(i), v.continuous ? centre + std::numbers::pi : v.upper);
  }
  space->setBounds(bounds);
  si_ = std::make_shared<ob::SpaceInformation>(space);
  si_->setStateValidityChecker(std::make_shared<Validity>(si_, *this, n));
  si_->setMotionValidator(std::make_shared<Motion>(si_, *this, n));
  si_->setup();
}

ArmPlanner::~ArmPlanner() { collision_.setMovingLinks({}); }

bool ArmPlanner::isValid(const Eigen::VectorXd& values) {
  robot::setGroupValues(group_, values, full_);
  if (!collision_.model().withinLimits(full_)) return false;
  return collision_.isValid(full_);
}

std::string ArmPlanner::contactAt(const Eigen::VectorXd& values) {
  robot::setGroupValues(group_, values, full_);
  if (!collision_.model().withinLimits(full_)) return "joint limits";
  collision_.setPositions(full_);
  const auto c = collision_.firstContact();
  return c ? c->a + " with " + c->b : "";
}

bool ArmPlanner::checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return checkMotion(a, b, settings_.resolution);
}

bool ArmPlanner::checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double resolution) {
  double travel = 0;  // a bound on how far any arm point moves
  for (Eigen::Index i = 0; i < a.size(); ++i) travel += std::abs(b[i] - a[i]) * reach_[static_cast<std::size_t>(i)];
  const auto steps = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(travel / resolution)));
  // Joint limits are a box: with both ends inside, every state between them is.
  robot::setGroupValues(group_, b, full_);
  if (!collision_.model().withinLimits(full_)) return false;
  robot::setGroupValues(group_, a, full_);
  if (!collision_.model().withinLimits(full_)) {
    Eigen::VectorXd q(a.size());
    return collision::checkDiscretized(steps,
                                       [&](double t) {
                                         q = a + t * (b - a);
                                         return !isValid(q);
                                       })
        .valid;
  }
  // The states every `resolution` of travel, the stretches far from everything skipped whole.
  motion_q_.resize(a.size());
  return collision_.statesFree(steps, travel / static_cast<double>(steps),
                               [&](std::size_t s) -> const Eigen::VectorXd& {
                                 motion_q_ = a + (static_cast<double>(s) / static_cast<double>(steps)) * (b - a);
                                 robot::setGroupValues(group_, motion_q_, full_);
                                 return full_;
                               });
}

ArmPlanResult ArmPlanner::plan(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  ArmPlanResult r;
  auto fail = [&](ArmPlanStatus s, std::string why) {
    r.status = s;
    r.reason = std::move(why);
    r.time_s = elapsed();
    return r;
  };
  if (auto c = contactAt(start); !c.empty()) return fail(ArmPlanStatus::InvalidStart, group_.name + " start: " + c);
  if (auto c = contactAt(goal); !c.empty()) return fail(ArmPlanStatus::InvalidGoal, group_.name + " goal: " + c);
  const auto certified = [&](const std::vector<Eigen::VectorXd>& path) {
    if (settings_.certify_resolution <= 0) return true;
    for (std::size_t i = 1; i < path.size(); ++i)
      if (!checkMotion(path[i - 1], path[i], settings_.certify_resolution)) return false;
    return true;
  };
  // The straight motion first, checked once at the finer of the two resolutions: a path of
  // one motion needs no other check.
  const double finest = settings_.certify_resolution > 0 ? std::min(settings_.resolution, settings_.certify_resolution)
                                                         : settings_.resolution;
  if (checkMotion(start, goal, finest)) {
    r.path = {start, goal};
  } else {
    // Continuous joints: one turn either side of both ends (IK may put them anywhere).
    auto* space = si_->getStateSpace()->as<ob::RealVectorStateSpace>();
    ob::RealVectorBounds bounds = space->getBounds();
    for (std::size_t i = 0; i < continuous_.size(); ++i)
      if (continuous_[i]) {
        const auto k = static_cast<Eigen::Index>(i);
        bounds.setLow(static_cast<unsigned>(i), std::min(start[k], goal[k]) - std::numbers::pi);
        bounds.setHigh(static_cast<unsigned>(i), std::max(start[k], goal[k]) + std::numbers::pi);
      }
    space->setBounds(bounds);
    ob::ScopedState<> s(si_), g(si_);
    toState(start, s.get());
    toState(goal, g.get());
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    pdef->setStartAndGoalStates(s, g);
    auto planner = object_planning::makePlanner(settings_.planner, si_);
    planner->setProblemDefinition(pdef);
    planner->setup();
    // Bounded by iterations, so that a slower machine or build plans the same motions; the time
    // is a safety net (and the search's deadline). RRTConnect asks the condition once an iteration.
    std::size_t iterations = 0;
    const double budget = std::max(0.0, settings_.time_limit - elapsed());
    const auto deadline =
        std::chrono::steady_clock::now() +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(budget));
    const ob::PlannerTerminationCondition ptc([&] {
      return (settings_.max_iterations > 0 && ++iterations > settings_.max_iterations) ||
             std::chrono::steady_clock::now() > deadline;
    });
    const ob::PlannerStatus status = planner->solve(ptc);
    if (status != ob::PlannerStatus::EXACT_SOLUTION)
      return fail(status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::APPROXIMATE_SOLUTION
                      ? ArmPlanStatus::Timeout
                      : ArmPlanStatus::NoPath,
                  group_.name + ": " + settings_.planner + " found no path in " +
                      std::to_string(std::min(iterations, settings_.max_iterations)) + " iterations, " +
                      std::to_string(elapsed()) + " s (" + status.asString() + ")");
    auto& path = *pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>();
    const auto ts = std::chrono::steady_clock::now();
    if (settings_.simplify && std::chrono::steady_clock::now() < deadline) {  // out of time: the path as found
      ompl::geometric::PathSimplifier simplifier(si_);
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path);
    }
    r.simplify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) r.path.push_back(fromState(path.getState(i), start.size()));
    if (!certified(r.path))
      return fail(ArmPlanStatus::NoPath, group_.name +
                                             ": the path grazes an obstacle between its checked states (certified at " +
                                             std::to_string(settings_.certify_resolution * 1000) + " mm)");
  }
  r.status = ArmPlanStatus::Success;
  r.time_s = elapsed();
  return r;
}

ArmPlanResult ArmPlanner::straight(const Eigen::VectorXd& start, double distance) {
  const auto t0 = std::chrono::steady_clock::now();
  ArmPlanResult r;
  const auto& model = collision_.model();
  robot::setGroupValues(group_, start, full_);
  const geometry::Pose tool0 = robot::tipPose(model, group_, full_);
  const double total = std::abs(distance);
  Eigen::VectorXd q = start;
  r.path.push_back(q);
  double done = 0.0;
  double step = settings_.straight_step;
  auto stop = [&](ArmPlanStatus s, const std::string& why) {
    r.status = s;
    r.reason = group_.name + " straight move stopped at " + std::to_string(done) + " m: " + why;
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  while (done < total - 1e-12) {
    const double next = std::min(total, done + step);
    geometry::Pose target = tool0;
    target.translation() += tool0.linear().col(0) * (distance < 0 ? -next : next);
    const auto ik = robot::solveIkLocal(model, group_, target, q, settings_.ik, &full_);
    if (!ik.success()) return stop(ArmPlanStatus::IkFailed, ik.reason);
    if ((ik.q - q).cwiseAbs().maxCoeff() > settings_.max_joint_jump) {
      // Near a singularity the joints move fast but continuously: smaller steps shrink the
      // change; a flip to another IK branch does not shrink, and stops the move.
      if (step > settings_.straight_step / 8) {
        step /= 2;
        continue;
      }
      return stop(ArmPlanStatus::Jump, "a joint would jump");
    }
    if (!checkMotion(q, ik.q)) return stop(ArmPlanStatus::NoPath, "collision: " + contactAt(ik.q));
    q = ik.q;
    r.path.push_back(q);
    done = next;
    step = std::min(settings_.straight_step, step * 2);
  }
  r.status = ArmPlanStatus::Success;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace tangle::arm_planning
