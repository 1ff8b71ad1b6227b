#pragma once
/// \file
/// \brief Inverse kinematics of a chain group: a warm-started damped least-squares solver
///        that stays near its seed (for following a path) and a global one with random
///        restarts (TRAC-IK-like in spirit), both within joint limits, both saying why they fail.

#include <cstdint>
#include <random>
#include <string>

#include "tangle/robot/RobotModel.h"

namespace tangle::robot {

/// \brief Settings of both solvers.
struct IkSettings {
  double position_tolerance = 1e-5;     ///< [m]
  double orientation_tolerance = 1e-4;  ///< [rad]
  int max_iterations = 60;              ///< per attempt
  double damping = 0.005;               ///< of the least-squares step (larger stalls near the solution)
  double max_step = 0.5;                ///< largest joint change per iteration [rad]
  double time_limit = 0.005;            ///< the global solver's budget [s]
  /// The global solver's restarts; 0: as many as time_limit allows. A count makes the result
  /// the same on a slow machine (or a sanitizer build) as on a fast one.
  int max_restarts = 0;
  std::uint32_t seed = 1;  ///< the global solver's restarts
};

enum class IkStatus { Success, NotConverged, Timeout };

/// \brief "success", "not_converged", "timeout".
const char* toString(IkStatus status);

/// \brief A solution (the group's variables, root to tip) or why there is none.
struct IkResult {
  IkStatus status = IkStatus::NotConverged;
  Eigen::VectorXd q;               ///< the group's variables
  double position_error = 0.0;     ///< [m]
  double orientation_error = 0.0;  ///< [rad]
  int iterations = 0;
  int restarts = 0;
  std::string reason;
  [[nodiscard]] bool success() const { return status == IkStatus::Success; }
};

/// \brief Damped least squares from `seed` (the group's variables): converges to the nearest
///        solution, never leaves the joint limits. `positions` (all the robot's variables)
///        give the joints outside the group, those above the chain (a torso) included;
///        none: RobotModel::neutral().
IkResult solveIkLocal(const RobotModel& model, const Group& group, const geometry::Pose& target,
                      const Eigen::VectorXd& seed, const IkSettings& settings = {},
                      const Eigen::VectorXd* positions = nullptr);

/// \brief The local solver from `seed`, then from random seeds within the limits until one
///        converges or `time_limit` runs out.
IkResult solveIkGlobal(const RobotModel& model, const Group& group, const geometry::Pose& target,
                       const Eigen::VectorXd& seed, const IkSettings& settings = {},
                       const Eigen::VectorXd* positions = nullptr);

/// \brief The group's variables read from a full position vector, and written back.
Eigen::VectorXd groupValues(const Group& group, const Eigen::VectorXd& q);
void setGroupValues(const Group& group, const Eigen::VectorXd& values, Eigen::VectorXd& q);

}  // namespace tangle::robot
