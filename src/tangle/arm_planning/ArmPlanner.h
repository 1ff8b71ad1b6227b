#pragma once
/// \file
/// \brief Joint-space planning for one arm with the rest of the world fixed (OMPL), path
///        simplification, and straight approach/retreat moves along the gripper's axis.

#include <ompl/base/SpaceInformation.h>

#include <string>
#include <vector>

#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"

namespace tangle::arm_planning {

/// \brief Settings of arm planning.
struct ArmPlanningSettings {
  std::string planner = "rrtconnect";  ///< any name of object_planning::plannerNames()
  /// Iterations of the planner per call (0: no bound). The primary bound: 400 RRTConnect
  /// iterations with 2 mm motion checks take about 0.5 s here; successful calls needed at most
  /// about 150. A count, not a time, so that a slower machine or build plans the same motions.
  std::size_t max_iterations = 400;
  double time_limit = 10.0;   ///< per call [s]: a safety net behind max_iterations
  double resolution = 0.002;  ///< largest travel of any arm point between checked states [m] (the validator: 3 mm)
  /// The paths plan() returns are checked again this finely [m] (0: not): a discrete check
  /// can step over a graze (an edge of the hand past a 3 mm wire), which the validator, whose
  /// states fall elsewhere, then finds. A path that fails is not returned. (Straight moves,
  /// 2 mm tool steps, are not certified.)
  double certify_resolution = 0.001;
  bool simplify = true;
  double max_joint_jump = 0.1;   ///< straight moves: largest joint change between steps [rad]
  double straight_step = 0.002;  ///< straight moves: Cartesian step [m]
  /// Straight moves' IK: 0.1 mm, 1 mrad (as following; the damped steps are slow to
  /// converge tighter near the edge of the reach).
  robot::IkSettings ik = [] {
    robot::IkSettings s;
    s.position_tolerance = 1e-4;
    s.orientation_tolerance = 1e-3;
    s.max_iterations = 100;
    return s;
  }();
};

enum class ArmPlanStatus { Success, InvalidStart, InvalidGoal, NoPath, Timeout, IkFailed, Jump };

/// \brief "success", "invalid_start", ...
const char* toString(ArmPlanStatus status);

/// \brief A joint-space path of the group (root to tip variables), or why there is none.
struct ArmPlanResult {
  ArmPlanStatus status = ArmPlanStatus::NoPath;
  std::string reason;
  std::vector<Eigen::VectorXd> path;  ///< waypoints; consecutive ones joined by checked straight motions
  double time_s = 0.0;
  double simplify_s = 0.0;
  [[nodiscard]] bool success() const { return status == ArmPlanStatus::Success; }
};

/// \brief Plans for one chain group; everything else stays where `rest` (all variables) puts
///        it. Uses the caller's RobotCollision as scratch (one planner per thread).
class ArmPlanner {
 public:
  ArmPlanner(robot::RobotCollision& collision, const std::string& group, const Eigen::VectorXd& rest,
             ArmPlanningSettings settings = {});
  ~ArmPlanner();

  /// \brief A collision-free path from `start` to `goal` (group values).
  ArmPlanResult plan(const Eigen::VectorXd& start, const Eigen::VectorXd& goal);
  /// \brief A straight move of the tool by `distance` along its own x axis (the gripper's
  ///        approach direction; negative retreats), followed by warm-started IK.
  ArmPlanResult straight(const Eigen::VectorXd& start, double distance);

  /// \brief Whether the group at `values` (rest fixed) is collision-free.
  [[nodiscard]] bool isValid(const Eigen::VectorXd& values);
  /// \brief Checks the straight joint-space motion at the resolution.
  [[nodiscard]] bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
  /// \brief Checks it at another resolution [m] (the certifying one).
  [[nodiscard]] bool checkMotion(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double resolution);
  [[nodiscard]] std::string contactAt(const Eigen::VectorXd& values);
  [[nodiscard]] const robot::Group& group() const { return group_; }

 private:
  robot::RobotCollision& collision_;
  const robot::Group& group_;
  Eigen::VectorXd full_;      // the whole robot's positions (rest, the group's set per check)
  Eigen::VectorXd motion_q_;  // checkMotion's scratch
  ArmPlanningSettings settings_;
  std::vector<double> reach_;  // per group variable: how far a point it moves travels per unit (robot::reachBelow)
  std::vector<bool> continuous_;
  ompl::base::SpaceInformationPtr si_;
};

}  // namespace tangle::arm_planning
