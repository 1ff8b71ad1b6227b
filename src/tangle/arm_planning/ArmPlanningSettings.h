#pragma once
/// \file
/// \brief The settings of one arm's motion planning (ArmPlanner.h), in a header of their own:
///        what a settings struct holds needs no planner.

#include <cstddef>
#include <string>

#include "tangle/robot/InverseKinematics.h"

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

}  // namespace tangle::arm_planning
