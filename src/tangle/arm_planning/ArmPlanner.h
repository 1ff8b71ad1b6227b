#pragma once
/// \file
/// \brief Joint-space planning for one arm with the rest of the world fixed (OMPL), path
///        simplification, and straight approach/retreat moves along the gripper's axis.

#include <ompl/base/SpaceInformation.h>

#include <string>
#include <vector>

#include "tangle/arm_planning/ArmPlanningSettings.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"

namespace tangle::arm_planning {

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
