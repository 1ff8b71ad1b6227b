#pragma once
/// \file
/// \brief The independent validator: replays a plan at fine resolution and checks it against
///        the problem with the robot and collision layers only (no planner code): collisions
///        (the object may touch only the gripper holding it, or the one closing on it or
///        opening from it), joint limits, continuity (no teleport, speeds within limits, no
///        jump in a transfer), the object always held by a closed gripper between start and
///        goal at the pose its grasp says, with two fingers on it where each hold begins, and
///        start and goal as the problem states them. Grasps are the scene's grasp file's and
///        the plan's own (plan::Plan::grasps). It reads the plan (PlanRecord.h) and the grasp
///        file itself, and the URDF for its kinematics, limits and collision bodies.

#include <memory>
#include <string>
#include <vector>

#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"
#include "tangle/validation/PlanRecord.h"

namespace tangle::validation {

/// \brief Tolerances and resolution of the validator.
struct ValidationSettings {
  double resolution = 0.003;         ///< largest travel of any robot point between checked states [m]
  double max_joint_jump = 0.1;       ///< transfers: largest joint change between waypoints [rad]
  double speed_tolerance = 1.05;     ///< joint speeds may reach this multiple of their limits
  double position_tolerance = 5e-4;  ///< object pose against the grasp, start, goal [m]
  double angle_tolerance = 5e-3;     ///< [rad]
  /// A holding gripper stays this close to its grasp's closed value, either way [m]: opened
  /// 0.4 mm per side, a pad no longer touches a wire; closed past it, it presses through.
  double finger_tolerance = 1e-4;
  /// Where a hold begins, at least two of the hand's finger links (those its finger variable
  /// moves) are this near the object or touching it [m]: a grasp holds something.
  double contact_tolerance = 1e-3;
  /// Where a hand holds the object, it reaches at most this deep into any link of the hand
  /// [m]: three times the 0.5 mm the bundled grasps press (0.5-0.68 mm by this measure, the
  /// deepest where a pad crosses a bend of a wire), short of the 2 mm a straight pad reaches
  /// into a wire that curves under it when closed to the width at one point.
  double max_squeeze = 1.5e-3;
  /// The validator meshes procedural shapes itself, its facets within this of the true
  /// surface [m]: penetrations shallower than that may pass.
  double mesh_tolerance = 2e-5;
  double seam_tolerance = 1e-6;  ///< a segment starts this close to where the one before ended [rad or m]
  /// Put down between start and goal, the object rests on the upward face of a box obstacle:
  /// its lowest point at most this far over it [m] (and at most contact_tolerance into it)...
  double rest_gap = 1.5e-3;
  /// ... and its centre of mass at least this far inside the polygon of its points that touch
  /// the face (within contact_tolerance of its lowest) [m].
  double rest_margin = 2e-3;
  std::size_t max_states_per_move = 1000000;  ///< a move needing more states at `resolution` is refused as malformed
  std::size_t max_reports_per_kind = 10;      ///< further violations of a kind are only counted
  /// The acceleration limit of a joint the robot's joint limits file gives none (MoveIt's default).
  double default_acceleration = 1.0;
  /// Between timed waypoints (velocities and accelerations given) the executed quintics are
  /// sampled this many times per move for their velocities and accelerations.
  std::size_t dynamics_samples = 32;
  /// A controller's period [s]: two waypoints at one time (a seam, a repeated waypoint) may
  /// differ in velocity by at most what the acceleration limit gives in one period.
  double control_period = 1e-3;
  /// Threads that replay a long plan's states at once, each a piece of its segments; 0: one
  /// per core. The report is the same for any number.
  std::size_t threads = 0;
};

/// \brief One way the plan fails, and when.
struct Violation {
  double time = 0.0;  ///< [s] from the plan's start
  std::string kind;   ///< collision, joint_limits, velocity, acceleration, teleport, seam, continuity, jump, grasp,
                      ///< no_contact, squeeze, open_gripper, drop, start, goal, via, robot_pose, format
  std::string message;
  std::vector<std::string> bodies;  ///< collision: the two bodies in contact (links, obstacles, the object)
};

/// \brief What the validator found.
struct ValidationReport {
  std::vector<Violation> violations;  ///< the first few of each kind, in time order per kind
  std::size_t violation_count = 0;    ///< all, reported or not
  std::size_t states_checked = 0;
  /// The largest joint velocity and acceleration met, as a fraction of the joint's limit (on
  /// the executed quintics where the plan is timed; velocities also between untimed
  /// waypoints, as the average of each move; accelerations 0 there: none given).
  double max_velocity_ratio = 0.0;
  double max_acceleration_ratio = 0.0;
  [[nodiscard]] bool valid() const { return violation_count == 0; }
};

/// \brief Checks `plan`, as the validator read it from its file (loadPlanRecord), against
///        `problem` (its scene, start and goal, the grasp file its scene names) and `model`.
ValidationReport validatePlan(const PlanRecord& plan, const scene::Problem& problem,
                              std::shared_ptr<const robot::RobotModel> model, const ValidationSettings& settings = {});

/// \brief Checks a plan in memory as its file would be checked: written as JSON and read again
///        by the validator's own reader; what that reader refuses (a NaN) is a `format` violation.
ValidationReport validatePlan(const plan::Plan& plan, const scene::Problem& problem,
                              std::shared_ptr<const robot::RobotModel> model, const ValidationSettings& settings = {});

/// \brief How one grasp holds the object, measured as the validator measures a hold.
struct GraspFit {
  std::string grasp, arm;
  std::string fault;     ///< empty when the hand holds the object between its fingers within max_squeeze
  double squeeze = 0.0;  ///< how deep the object reaches into the hand [m]
};

/// \brief Every grasp of the problem's grasp file and `extra`, with every gripping arm: the
///        hand closed on the object as the grasp says.
std::vector<GraspFit> measureGrasps(const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
                                    const std::vector<plan::PlanGrasp>& extra = {},
                                    const ValidationSettings& settings = {});

}  // namespace tangle::validation
