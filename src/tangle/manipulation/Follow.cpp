#include "tangle/manipulation/Follow.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace tangle::manipulation {

namespace {

// How far the arm's moving bodies (and the held object) travel between two arm states: each
// moving link's radius about its frame (its collision shapes), and the object's about the
// tool, so that how far a point of it moves is at most its frame's shift plus the turn times
// that radius. Forward kinematics at the previous state is kept from the last call.
class ArmTravel {
 public:
  ArmTravel(const robot::RobotModel& model, const robot::Group& group, double object_radius)
      : model_(model), group_(group), moving_(robot::linksMovedBy(model, group)), object_radius_(object_radius) {
    for (int l : moving_) {
      double radius = 0.0;
      for (const auto& e : model.links()[static_cast<std::size_t>(l)].collision)
        radius = std::max(radius, e.origin.translation().norm() + collision::boundingRadius(e.shape));
      link_radius_.push_back(radius);
    }
    // Each joint's turn times its reach (links below it, and the held object about the tool).
    reach_ = robot::chainReach(model, group, object_radius);
  }

  // A bound on how far any point of a moving body gets while the arm moves straight in joint
  // space from group values `a` to `b`: the pairs whose boxes stay farther apart than that
  // need no check between the two states.
  [[nodiscard]] double jointTravel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    double bound = 0.0;
    for (Eigen::Index i = 0; i < a.size(); ++i) bound += std::abs(b[i] - a[i]) * reach_[static_cast<std::size_t>(i)];
    return bound;
  }

  // The farthest a moving body's point gets from full state `a` to `b` (its frame's shift
  // plus its turn times its radius); `b`'s kinematics become the next call's `a`'s.
  double travel(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    if (!before_known_) robot::forwardKinematics(model_, a, before_);
    robot::forwardKinematics(model_, b, after_);
    before_known_ = true;
    double most = 0.0;
    for (std::size_t i = 0; i < moving_.size(); ++i) {
      const auto& pa = before_.link_poses[static_cast<std::size_t>(moving_[i])];
      const auto& pb = after_.link_poses[static_cast<std::size_t>(moving_[i])];
      const double radius = moving_[i] == group_.tip ? std::max(link_radius_[i], object_radius_) : link_radius_[i];
      most = std::max(most, (pb.translation() - pa.translation()).norm() + geometry::rotationAngle(pa, pb) * radius);
    }
    std::swap(before_, after_);  // `after` is this state's: the next step's `before`
    return most;
  }

 private:
  const robot::RobotModel& model_;
  const robot::Group& group_;
  std::vector<int> moving_;
  std::vector<double> link_radius_;
  double object_radius_;
  std::vector<double> reach_;
  robot::RobotData before_, after_;
  bool before_known_ = false;
};

}  // namespace

FollowResult followPath(robot::RobotCollision& collision, const std::string& group_name,
                        const std::vector<std::string>& gripper_links, const Grasp& grasp,
                        const std::vector<geometry::Pose>& object_path, std::size_t from, const Eigen::VectorXd& rest,
                        const Eigen::VectorXd& seed, const FollowSettings& settings,
                        std::chrono::steady_clock::time_point deadline) {
  const auto& model = collision.model();
  const auto& group = model.group(group_name);
  collision.attachObject(group.tip_link, grasp.object_T_tool.inverse(Eigen::Isometry), gripper_links);
  // Only the arm and the object it carries move: the pairs among the rest were valid before
  // (the other arm waits where it was planned to), so only pairs with a moving body are checked.
  collision.setMovingLinks(robot::linksMovedBy(model, group));
  struct Reset {
    robot::RobotCollision& c;
    ~Reset() { c.setMovingLinks({}); }
  } reset{collision};
  const std::vector<int> fixed_to_tool = robot::linksFixedToTip(model, group);
  ArmTravel arm_travel(
      model, group, grasp.object_T_tool.inverse(Eigen::Isometry).translation().norm() + collision.heldObjectRadius());
  FollowResult r;
  Eigen::VectorXd full = rest;
  Eigen::VectorXd previous = seed;
  for (std::size_t k = from; k < object_path.size(); ++k) {
    if ((k - from) % 16 == 15 && std::chrono::steady_clock::now() > deadline) {
      r.stop = FollowStop::OutOfTime;
      r.failure = Failure::of(Action::Follow, Cause::OutOfTime);
      r.failure->state = k;
      return r;
    }
    const geometry::Pose target = object_path[k] * grasp.object_T_tool;
    const auto ik = k == from ? robot::solveIkGlobal(model, group, target, previous, settings.ik, &rest)
                              : robot::solveIkLocal(model, group, target, previous, settings.ik, &rest);
    ++r.ik_calls;
    if (!ik.success()) {
      r.stop = FollowStop::Unreachable;
      r.failure = Failure::of(Action::Follow, Cause::Unreachable, ik.reason);
      r.failure->state = k;
      return r;
    }
    if (k != from) {
      const double jump = (ik.q - previous).cwiseAbs().maxCoeff();
      if (jump > settings.max_joint_jump) {
        r.stop = FollowStop::Jump;
        r.failure = Failure::of(Action::Follow, Cause::JointJump);
        r.failure->state = k;
        r.failure->value = jump;
        r.failure->limit = settings.max_joint_jump;
        return r;
      }
    }
    std::optional<robot::RobotContact> contact;
    if (k != from && settings.resolution > 0) {
      Eigen::VectorXd next = full;
      robot::setGroupValues(group, ik.q, next);
      const auto steps =
          static_cast<std::size_t>(std::max(1.0, std::ceil(arm_travel.travel(full, next) / settings.resolution)));
      // The states between the two path states and this one, coarse to fine: a stretch where
      // every near pair stays farther apart than its bodies can move is free as a whole.
      const double step_travel = arm_travel.jointTravel(previous, ik.q) / static_cast<double>(steps);
      const auto state = [&](std::size_t s) -> const Eigen::VectorXd& {
        if (s == steps) return next;
        robot::setGroupValues(
            group, previous + (ik.q - previous) * (static_cast<double>(s) / static_cast<double>(steps)), full);
        return full;
      };
      if (!collision.statesFree(steps, step_travel, state)) contact = collision.firstContact();
      full = next;
    } else {
      robot::setGroupValues(group, ik.q, full);
      collision.setPositions(full);
      contact = collision.firstContact();
    }
    if (const auto& c = contact) {
      r.stop = FollowStop::Collision;
      r.failure = Failure::collision(Action::Follow, c->a, c->b, k);
      // The contact may have been met between the states; at the state itself, does the
      // tool's end touch what stays?
      collision.setPositions(full);
      r.every_branch = collision.firstContactOf(fixed_to_tool).has_value();
      return r;
    }
    r.arm.push_back(ik.q);
    r.followed = r.arm.size();
    previous = ik.q;
  }
  r.complete = true;
  r.stop = FollowStop::Complete;
  return r;
}

}  // namespace tangle::manipulation
