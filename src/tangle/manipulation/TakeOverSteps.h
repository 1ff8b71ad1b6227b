#pragma once
/// \file
/// \brief The steps a take-over is made of (MoveIt Task Constructor's stages): an arm tucks
///        away or moves to a state (transit), a gripper opens or closes, the approach to a
///        grasp is found by backing off from it, the old hand releases the object and retreats.
///        Each step returns {status, failure, segments} and advances the robot state only when
///        it succeeds. `HeldObject` is the one owner of where the object is: in a hand, or
///        resting where it was left.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangle/arm_planning/ArmPlanner.h"
#include "tangle/manipulation/Failure.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/robot/RobotModel.h"

namespace tangle::manipulation {

enum class StepStatus { Success, Failed };

/// \brief What a step adds to the plan, or why it cannot.
struct StepResult {
  StepStatus status = StepStatus::Failed;
  Failure failure;                      ///< why it failed (its arm named; meaningless on success)
  std::vector<plan::Segment> segments;  ///< in order; none when there was nothing to do
  [[nodiscard]] bool ok() const { return status == StepStatus::Success; }
  static StepResult success(std::vector<plan::Segment> segments = {});
  static StepResult failed(Failure why);
};

/// \brief An arm planner's failure as a step's: its status as the cause, its words as the detail.
Failure armMotionFailure(Action action, const std::string& arm, const arm_planning::ArmPlanResult& r);

/// \brief What the steps ask of arm planning, in the collision world as the steps leave it: a
///        planned motion of an arm and a straight one along its tool's x axis. The planner's
///        own reuses earlier answers, keeps to the search's time and defers certification;
///        `DirectArmMotions` asks an ArmPlanner each time.
class ArmMotions {
 public:
  virtual ~ArmMotions() = default;
  virtual arm_planning::ArmPlanResult plan(const std::string& group, const Eigen::VectorXd& rest,
                                           const Eigen::VectorXd& from, const Eigen::VectorXd& to) = 0;
  virtual arm_planning::ArmPlanResult straight(const std::string& group, const Eigen::VectorXd& rest,
                                               const Eigen::VectorXd& from, double distance) = 0;
};

/// \brief ArmMotions by an ArmPlanner on `collision` for every call.
class DirectArmMotions final : public ArmMotions {
 public:
  DirectArmMotions(robot::RobotCollision& collision, arm_planning::ArmPlanningSettings settings);
  arm_planning::ArmPlanResult plan(const std::string& group, const Eigen::VectorXd& rest, const Eigen::VectorXd& from,
                                   const Eigen::VectorXd& to) override;
  arm_planning::ArmPlanResult straight(const std::string& group, const Eigen::VectorXd& rest,
                                       const Eigen::VectorXd& from, double distance) override;

 private:
  robot::RobotCollision& collision_;
  arm_planning::ArmPlanningSettings settings_;
};

/// \brief Where the object is while level 2 plans: carried by the first of `holds` (attached
///        to its tool, its gripper allowed to touch it) or, held by nobody, resting where it
///        was put; mirrored into the RobotCollision it was made with.
class HeldObject {
 public:
  HeldObject(const robot::RobotModel& model, std::vector<robot::GripperArm> arms, const GraspSet& grasps,
             robot::RobotCollision& collision);

  /// \brief The object in the hand of the first of `holds`, or at `resting` when `holds` is empty.
  void place(const std::vector<plan::Hold>& holds, const geometry::Pose& resting);
  [[nodiscard]] const std::vector<plan::Hold>& holds() const { return holds_; }
  /// \brief Where it rests when nobody holds it (where it was last placed so).
  [[nodiscard]] const geometry::Pose& resting() const { return resting_; }
  /// \brief The object's pose in the collision world now.
  [[nodiscard]] geometry::Pose pose() const;
  /// \brief The object's pose with the robot at `q` and these holds (resting() when none).
  [[nodiscard]] geometry::Pose poseAt(const Eigen::VectorXd& q, const std::vector<plan::Hold>& holds) const;
  /// \brief Where `holds` have it with the robot at `q`, attached to the holder's tool (to
  ///        `gripper`'s when none), both `gripper`'s fingers and the holder's allowed to touch
  ///        it: what a gripper that takes it or lets it go may do (place() it again after).
  void touchableBy(const robot::GripperArm& gripper, const Eigen::VectorXd& q, const std::vector<plan::Hold>& holds);

  [[nodiscard]] const robot::GripperArm& arm(const std::string& group) const;
  [[nodiscard]] const Grasp& grasp(const std::string& name) const;

 private:
  const robot::RobotModel& model_;
  std::vector<robot::GripperArm> arms_;
  const GraspSet& grasps_;
  robot::RobotCollision& collision_;
  std::vector<plan::Hold> holds_;
  geometry::Pose resting_ = geometry::Pose::Identity();
};

/// \brief The steps, on one collision world (the object's place in it owned by `object`).
class TakeOverSteps {
 public:
  /// \param tucked the robot state whose arm values are where an arm tucks away.
  TakeOverSteps(std::shared_ptr<const robot::RobotModel> model, std::vector<robot::GripperArm> arms,
                const GraspSet& grasps, robot::RobotCollision& collision, HeldObject& object, ArmMotions& motions,
                Eigen::VectorXd tucked);

  /// \brief `arm` moves from `q` to its values in `to` (a planned motion): a Transit segment.
  StepResult transit(int arm, Eigen::VectorXd& q, const Eigen::VectorXd& to, const std::vector<plan::Hold>& holds);
  /// \brief `arm` moves to where it tucks away; nothing to do when it is there.
  StepResult tuck(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds);
  /// \brief `arm`'s gripper opens fully (the grasp file's finger_open); nothing when it is open.
  StepResult open(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds);
  /// \brief `arm`'s gripper closes on the object to `grasp`'s closed value: a Grasp segment.
  StepResult close(int arm, const Grasp& grasp, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds);
  /// \brief `arm`'s gripper opens to the first of the grasp file's openings (widest first) it
  ///        reaches without touching anything but the object: a Release segment; `holds` are
  ///        those after it lets go.
  StepResult release(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds);
  /// \brief `arm` backs straight off along its tool's axis from where it is: a Retreat segment.
  StepResult retreat(int arm, Eigen::VectorXd& q, const std::vector<plan::Hold>& holds);
  /// \brief The approach of `arm` to its grasp at `grasp_values`, found backwards (the open
  ///        hand at the grasp touches nothing; a straight back-off from it), and the transit
  ///        from `q` to where it starts: a Transit and an Approach segment.
  StepResult approach(int arm, Eigen::VectorXd& q, const Eigen::VectorXd& grasp_values,
                      const std::vector<plan::Hold>& holds);

  /// \brief A straight back-off of `group` from `from` (the robot at `rest` otherwise) along the
  ///        tool's axis: the grasp file's pre-grasp distance, else half, else a quarter of it.
  arm_planning::ArmPlanResult backOff(const std::string& group, const Eigen::VectorXd& rest,
                                      const Eigen::VectorXd& from);
  /// \brief The segment that moves `group` along `path` from `q` (advanced to its end).
  plan::Segment armSegment(plan::SegmentKind kind, const robot::Group& group, Eigen::VectorXd& q,
                           const std::vector<Eigen::VectorXd>& path, const std::vector<plan::Hold>& holds);
  /// \brief A gripper moves from `q` to the first of `targets` it reaches touching nothing but
  ///        the object (which it may: it takes or lets go of it); the segment, or nothing.
  std::optional<plan::Segment> fingers(plan::SegmentKind kind, const robot::GripperArm& arm, Eigen::VectorXd& q,
                                       const std::vector<double>& targets, const std::vector<plan::Hold>& holds);

  [[nodiscard]] const std::vector<robot::GripperArm>& arms() const { return arms_; }

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  std::vector<robot::GripperArm> arms_;
  const GraspSet& grasps_;
  robot::RobotCollision& collision_;
  HeldObject& object_;
  ArmMotions& motions_;
  Eigen::VectorXd tucked_;
};

}  // namespace tangle::manipulation
