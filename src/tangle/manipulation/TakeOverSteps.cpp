#include "tangle/manipulation/TakeOverSteps.h"

#include <cmath>
#include <stdexcept>

namespace tangle::manipulation {
namespace {

// A moving finger is checked at most this far apart [m]: finer than any wire a gripper closes
// on (the fingers' travel is a few centimetres, so this costs tens of checks).
constexpr double kFingerCheckStep = 0.0005;

}  // namespace

StepResult StepResult::success(std::vector<plan::Segment> segments) {
  StepResult r;
  r.status = StepStatus::Success;
  r.segments = std::move(segments);
  return r;
}

StepResult StepResult::failed(Failure why) {
  StepResult r;
  r.failure = std::move(why);
  return r;
}

Failure armMotionFailure(Action action, const std::string& arm, const arm_planning::ArmPlanResult& r) {
  Failure f = Failure::of(action, r.status == arm_planning::ArmPlanStatus::Timeout ? Cause::OutOfTime : Cause::NoMotion,
                          r.reason);
  f.arm = arm;
  return f;
}

namespace {

Failure blocked(Action action, const std::string& arm) {
  Failure f = Failure::of(action, Cause::FingersBlocked);
  f.arm = arm;
  return f;
}

}  // namespace

DirectArmMotions::DirectArmMotions(robot::RobotCollision& collision, arm_planning::ArmPlanningSettings settings)
    : collision_(collision), settings_(std::move(settings)) {}

arm_planning::ArmPlanResult DirectArmMotions::plan(const std::string& group, const Eigen::VectorXd& rest,
                                                   const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  arm_planning::ArmPlanner planner(collision_, group, rest, settings_);
  return planner.plan(from, to);
}

arm_planning::ArmPlanResult DirectArmMotions::straight(const std::string& group, const Eigen::VectorXd& rest,
                                                       const Eigen::VectorXd& from, double distance) {
  arm_planning::ArmPlanner planner(collision_, group, rest, settings_);
  return planner.straight(from, distance);
}

HeldObject::HeldObject(const robot::RobotModel& model, std::vector<robot::GripperArm> arms, const GraspSet& grasps,
                       robot::RobotCollision& collision)
    : model_(model), arms_(std::move(arms)), grasps_(grasps), collision_(collision) {
  resting_ = collision_.objectPose().value_or(resting_);
}

const robot::GripperArm& HeldObject::arm(const std::string& group) const {
  for (const auto& a : arms_)
    if (a.group == group) return a;
  throw std::out_of_range("no gripping arm " + group);
}

const Grasp& HeldObject::grasp(const std::string& name) const {
  for (const auto& g : grasps_.grasps)
    if (g.name == name) return g;
  throw std::out_of_range("no grasp " + name);
}

void HeldObject::place(const std::vector<plan::Hold>& holds, const geometry::Pose& resting) {
  holds_ = holds;
  collision_.detachObject();
  if (holds.empty()) {
    resting_ = resting;
    collision_.setObjectPose(resting);
    return;
  }
  const auto& a = arm(holds.front().arm);
  collision_.attachObject(model_.group(a.group).tip_link,
                          grasp(holds.front().grasp).object_T_tool.inverse(Eigen::Isometry), a.gripper_links);
}

geometry::Pose HeldObject::pose() const { return collision_.objectPose().value_or(resting_); }

geometry::Pose HeldObject::poseAt(const Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) const {
  if (holds.empty()) return resting_;
  return robot::tipPose(model_, model_.group(holds.front().arm), q) *
         grasp(holds.front().grasp).object_T_tool.inverse(Eigen::Isometry);
}

void HeldObject::touchableBy(const robot::GripperArm& gripper, const Eigen::VectorXd& q,
                             const std::vector<plan::Hold>& holds) {
  const geometry::Pose object = poseAt(q, holds);
  const auto& carrier = holds.empty() ? gripper : arm(holds.front().arm);
  std::vector<std::string> allowed = carrier.gripper_links;
  allowed.insert(allowed.end(), gripper.gripper_links.begin(), gripper.gripper_links.end());
  const auto& tip = model_.group(carrier.group);
  collision_.detachObject();
  collision_.attachObject(tip.tip_link, robot::tipPose(model_, tip, q).inverse(Eigen::Isometry) * object, allowed);
}

TakeOverSteps::TakeOverSteps(std::shared_ptr<const robot::RobotModel> model, std::vector<robot::GripperArm> arms,
                             const GraspSet& grasps, robot::RobotCollision& collision, HeldObject& object,
                             ArmMotions& motions, Eigen::VectorXd tucked)
    : model_(std::move(model)),
      arms_(std::move(arms)),
      grasps_(grasps),
      collision_(collision),
      object_(object),
      motions_(motions),
      tucked_(std::move(tucked)) {}

arm_planning::ArmPlanResult TakeOverSteps::backOff(const std::string& group, const Eigen::VectorXd& rest,
                                                   const Eigen::VectorXd& from) {
  arm_planning::ArmPlanResult r;
  for (double d : {grasps_.pre_grasp_distance, grasps_.pre_grasp_distance / 2, grasps_.pre_grasp_distance / 4}) {
    r = motions_.straight(group, rest, from, -d);
    if (r.success()) break;
  }
  return r;
}

plan::Segment TakeOverSteps::armSegment(plan::SegmentKind kind, const robot::Group& group, Eigen::VectorXd& q,
                                        const std::vector<Eigen::VectorXd>& path,
                                        const std::vector<plan::Hold>& holds) {
  plan::Segment s;
  s.kind = kind;
  s.arm = group.name;
  s.held_by = holds;
  for (const auto& values : path) {
    robot::setGroupValues(group, values, q);
    s.waypoints.push_back({0.0, q, object_.poseAt(q, holds), {}, {}});
  }
  return s;
}

std::optional<plan::Segment> TakeOverSteps::fingers(plan::SegmentKind kind, const robot::GripperArm& arm,
                                                    Eigen::VectorXd& q, const std::vector<double>& targets,
                                                    const std::vector<plan::Hold>& holds) {
  // Checked with the object where `holds` have it now (resting where it was left, or in the hand).
  const geometry::Pose object = object_.poseAt(q, holds);
  object_.touchableBy(arm, q, holds);
  std::optional<double> reached;
  for (double to : targets) {
    const double from = q[arm.finger];
    const auto steps =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(std::abs(to - from) / kFingerCheckStep)));
    Eigen::VectorXd moving = q;
    bool free = true;
    for (std::size_t k = 1; k <= steps && free; ++k) {
      moving[arm.finger] = from + (to - from) * static_cast<double>(k) / static_cast<double>(steps);
      collision_.setPositions(moving);
      free = !collision_.firstContact().has_value();
    }
    if (free) {
      reached = to;
      break;
    }
  }
  object_.place(holds, object);
  if (!reached) return std::nullopt;
  plan::Segment s;
  s.kind = kind;
  s.arm = arm.group;
  s.held_by = holds;
  s.waypoints.push_back({0.0, q, object_.poseAt(q, holds), {}, {}});
  q[arm.finger] = *reached;
  s.waypoints.push_back({0.0, q, object_.poseAt(q, holds), {}, {}});
  return s;
}

StepResult TakeOverSteps::transit(int arm, Eigen::VectorXd& q, const Eigen::VectorXd& to,
                                  const std::vector<plan::Hold>& holds) {
  const auto& group = model_->group(arms_.at(static_cast<std::size_t>(arm)).group);
  const auto r = motions_.plan(group.name, q, robot::groupValues(group, q), robot::groupValues(group, to));
  if (!r.success()) return StepResult::failed(armMotionFailure(Action::Transit, group.name, r));
  return StepResult::success({armSegment(plan::SegmentKind::Transit, group, q, r.path, holds)});
}

StepResult TakeOverSteps::tuck(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) {
  const auto& group = model_->group(arms_.at(static_cast<std::size_t>(arm)).group);
  if ((robot::groupValues(group, q) - robot::groupValues(group, tucked_)).cwiseAbs().maxCoeff() <= 1e-9)
    return StepResult::success();
  return transit(arm, q, tucked_, holds);
}

StepResult TakeOverSteps::open(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) {
  const auto& a = arms_.at(static_cast<std::size_t>(arm));
  if (std::abs(q[a.finger] - grasps_.finger_open) <= 1e-9) return StepResult::success();
  auto s = fingers(plan::SegmentKind::Release, a, q, {grasps_.finger_open}, holds);
  if (!s) return StepResult::failed(blocked(Action::Open, a.group));
  return StepResult::success({std::move(*s)});
}

StepResult TakeOverSteps::close(int arm, const Grasp& grasp, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) {
  const auto& a = arms_.at(static_cast<std::size_t>(arm));
  auto s = fingers(plan::SegmentKind::Grasp, a, q, {grasps_.closedFor(grasp)}, holds);
  if (!s) return StepResult::failed(blocked(Action::Close, a.group));
  return StepResult::success({std::move(*s)});
}

StepResult TakeOverSteps::release(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) {
  const auto& a = arms_.at(static_cast<std::size_t>(arm));
  auto s = fingers(plan::SegmentKind::Release, a, q, grasps_.finger_openings, holds);
  if (!s) return StepResult::failed(blocked(Action::Release, a.group));
  return StepResult::success({std::move(*s)});
}

StepResult TakeOverSteps::retreat(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) {
  const auto& group = model_->group(arms_.at(static_cast<std::size_t>(arm)).group);
  const auto back = backOff(group.name, q, robot::groupValues(group, q));
  if (!back.success()) return StepResult::failed(armMotionFailure(Action::Retreat, group.name, back));
  return StepResult::success({armSegment(plan::SegmentKind::Retreat, group, q, back.path, holds)});
}

StepResult TakeOverSteps::approach(int arm, Eigen::VectorXd& q, const Eigen::VectorXd& grasp_values,
                                   const std::vector<plan::Hold>& holds) {
  const auto& group = model_->group(arms_.at(static_cast<std::size_t>(arm)).group);
  Eigen::VectorXd at_grasp = q;
  robot::setGroupValues(group, grasp_values, at_grasp);
  // The open hand at the grasp, where the approach ends: a back-off checks the states it moves
  // to, not the one it starts from.
  collision_.setPositions(at_grasp);
  if (const auto hit = collision_.firstContact()) {
    Failure f = Failure::collision(Action::Approach, hit->a, hit->b);
    f.arm = group.name;
    return StepResult::failed(std::move(f));
  }
  auto back = backOff(group.name, at_grasp, grasp_values);
  if (!back.success()) {
    back.reason = "no straight approach: " + back.reason;
    return StepResult::failed(armMotionFailure(Action::Approach, group.name, back));
  }
  auto transit = motions_.plan(group.name, q, robot::groupValues(group, q), back.path.back());
  if (!transit.success()) {
    transit.reason = "no transit to the pre-grasp: " + transit.reason;
    return StepResult::failed(armMotionFailure(Action::Approach, group.name, transit));
  }
  Eigen::VectorXd moved = q;
  std::vector<plan::Segment> segments{armSegment(plan::SegmentKind::Transit, group, moved, transit.path, holds)};
  const std::vector<Eigen::VectorXd> forward(back.path.rbegin(), back.path.rend());
  segments.push_back(armSegment(plan::SegmentKind::Approach, group, moved, forward, holds));
  q = moved;
  return StepResult::success(std::move(segments));
}

}  // namespace tangle::manipulation
