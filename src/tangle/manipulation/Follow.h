#pragma once
/// \file
/// \brief Following: one arm drags the held object along the dense object path with one
///        grasp; warm-started IK at every state, collision, reachability and a joint-jump
///        limit; it stops at the first failure and says why. How far a grasp follows is the
///        paper's measure for choosing grasps ("longest follow").

#include <chrono>
#include <string>
#include <vector>

#include "tangle/manipulation/Failure.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"

namespace tangle::manipulation {

/// \brief Settings of following.
struct FollowSettings {
  double max_joint_jump = 0.1;  ///< largest joint change between two path states [rad]
  /// Between two path states the arm moves in joint space (what the plan executes); states
  /// between them are checked when a link or the held object moves more than this [m] (the
  /// validator's resolution), measured by forward kinematics at both states.
  double resolution = 0.003;
  /// For the first state (global) and the rest (warm). Looser than the IK defaults: the held
  /// object's pose is taken from the arm's forward kinematics (0.1 mm, 1 mrad from the object
  /// path), and every check is done at that pose; more iterations because near the edge of
  /// the reach the damped steps converge slowly; a short global budget (see below).
  robot::IkSettings ik = [] {
    robot::IkSettings s;
    s.position_tolerance = 1e-4;
    s.orientation_tolerance = 1e-3;
    s.max_iterations = 100;
    // The first state's global IK: reachable targets converge in ~0.1 ms (bench_robot);
    // most grasps tried at a handover are out of reach, and each would spend the whole budget.
    // Bounded by restarts, not time, so that a slow machine plans as a fast one does (and the
    // same seed gives the same plan: under ASan 15 restarts took close to a 0.1 s cap, and a
    // loaded machine then planned differently). The time is only a safety net.
    s.max_restarts = 15;
    s.time_limit = 2.0;
    return s;
  }();
};

/// \brief Why following stopped.
enum class FollowStop { Complete, Unreachable, Jump, Collision, OutOfTime };

/// \brief How far a grasp followed the path, and why it stopped.
struct FollowResult {
  FollowStop stop = FollowStop::Unreachable;
  std::size_t followed = 0;        ///< path states reached (0: not even the first)
  bool complete = false;           ///< reached the last state
  std::optional<Failure> failure;  ///< why it stopped (Action::Follow, the state); none when complete
  /// A collision stop that no IK branch avoids: at the state where it stopped, a body fixed to
  /// the tool (or the held object) touches one the arm does not move, where the object path
  /// puts them whatever the arm's configuration. Another branch follows no farther.
  bool every_branch = false;
  std::vector<Eigen::VectorXd> arm;  ///< the group's values at each followed state
  std::size_t ik_calls = 0;          ///< IK solves made
};

/// \brief Follows `object_path` (world poses) from `from` on, holding the object with
///        `grasp` in `group` (a chain whose tip is the tool frame). `collision` is scratch:
///        the object gets attached to the tool with the gripper's links allowed to touch it.
///        `rest` holds every other variable (the other arm, the fingers). `seed` seeds the
///        first IK (group values); later states are warm-started from the previous one. Past
///        `deadline` it stops (FollowStop::OutOfTime) with what it followed so far.
FollowResult followPath(robot::RobotCollision& collision, const std::string& group,
                        const std::vector<std::string>& gripper_links, const Grasp& grasp,
                        const std::vector<geometry::Pose>& object_path, std::size_t from, const Eigen::VectorXd& rest,
                        const Eigen::VectorXd& seed, const FollowSettings& settings = {},
                        std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());

}  // namespace tangle::manipulation
