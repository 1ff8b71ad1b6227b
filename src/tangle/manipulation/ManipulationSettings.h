#pragma once
/// \file
/// \brief The settings of level 2 (and of the level-1 queries it makes), with their defaults.

#include <cstdint>
#include <optional>
#include <vector>

#include "tangle/arm_planning/ArmPlanningSettings.h"
#include "tangle/manipulation/Follow.h"
#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/PutDown.h"
#include "tangle/manipulation/RobotPlacement.h"
#include "tangle/manipulation/Search.h"
#include "tangle/object_planning/QuerySettings.h"
#include "tangle/plan/Plan.h"
#include "tangle/trajectory/TimeParameterization.h"
#include "tangle/util/SettingsTable.h"
#include "tangle/validation/PlanValidator.h"

namespace tangle::manipulation {

/// \brief Settings of manipulation planning (every level's), with defaults.
struct ManipulationSettings {
  SearchSettings search;
  FollowSettings follow;
  arm_planning::ArmPlanningSettings arm;
  object_planning::QuerySettings query;
  /// IK branches tried for a grasp's first state when one collides (the arm is redundant:
  /// another elbow position may clear the other arm or a fixture); the longest follow wins.
  std::size_t first_state_attempts = 8;
  /// Level 2 talks back (the lazy strategy): when the grasp search stalls on an object path
  /// or dead-ends, level 1 is asked for another one that routes around the stretch the arms
  /// could not carry the object past, within the same time limit; at most this many paths in
  /// all (paths through a placement, PutDownSettings, included). The paper strategy plans on
  /// the first path only, as the paper does.
  std::size_t max_object_paths = 4;
  /// More grasps when the given set does not do (the lazy strategy): when the search dead-ends
  /// or stalls, this many grasps generated from the object's shape for the robot's hand
  /// (GraspGeneration, seeded with the call's seed) join the set's own, best spread first,
  /// before level 1 is asked for another path. 0 turns it off; the plan carries the
  /// generated grasps it uses (plan::Plan::grasps).
  std::size_t more_grasps = 48;
  /// Batches of `more_grasps` generated, each with its own seed: the first as above, the others
  /// only when nothing else is left (no other path, no put-down), on the path searched last.
  std::size_t more_grasp_rounds = 3;
  GraspGenerationSettings grasp_generation;  ///< its max_grasps and seed are set from the above
  /// A path is given up when this many take-overs in a row were planned without a chain of
  /// grasps carrying the object farther, unless it is the last path allowed. Counted in work,
  /// not seconds: the same seed makes the same plan on a slower machine or build.
  std::size_t stall_take_overs = 60;
  /// With nothing left to try (no more grasps to add, no other path), the search gives up
  /// after this many stalls in a row (0: it runs to the time limit): fail fast.
  std::size_t idle_stalls = 2;
  /// The stretch routed around: this many path states from the first one no grasp passed,
  /// every `avoid_step`-th of them given to level 1 as a pose to route around.
  std::size_t avoid_states = 40;
  std::size_t avoid_step = 4;
  /// A given grasp is left out when the closed hand presses deeper into the object than the
  /// validator's squeeze limit less this margin [m] (the two measure the depth differently).
  double squeeze_margin = 0.2e-3;
  /// How densely that depth is measured (the object's surface and the hand's bodies sampled).
  HandDepthSettings hand_depth;
  /// The holding arm carrying the object to where it puts it down: IK tried this many times
  /// for the arm there, and the planned motion resampled to waypoints at most `carry_step`
  /// apart in every joint [rad].
  std::uint32_t carry_ik_attempts = 4;
  double carry_step = 0.05;
  /// Changing grasps by putting the object down where it rests stably (on a table) and taking
  /// it again: at path states that rest anyway, and on object paths level 1 is asked for
  /// through a placement near where the grasps got stuck (PutDown.h). A one-armed robot
  /// changes grasps only so.
  PutDownSettings put_down;
  /// Where the robot stands (and its torso): searched after the first object path when
  /// `placement.search`; the plan records the pose (plan::Plan::robot_pose) and the stats
  /// what was found. Off by default: the robot stands where the problem says.
  RobotPlacementSettings placement;
  /// The plan's timing: time-optimal under the joints' velocity and acceleration limits by
  /// default (trajectory/TimeParameterization.h); a segment whose smooth curve the validator
  /// rejects stops at each waypoint instead.
  trajectory::TimingSettings timing;
  /// The object starts held by this arm (`arm`) with this grasp (`grasp`, of the grasp set),
  /// the robot where the problem starts it: replanning from a reached state (Replan.h). The
  /// chain of grasps begins with that hold instead of a first take-over; the hold must put the
  /// object at the problem's start (within the validator's tolerances), else BadInput. The
  /// robot then stays where it stands (no placement search).
  std::optional<plan::Hold> start_hold;
  /// An object path to try first (world poses from the problem's start, dense): the rest of
  /// an object path being executed (Replan.h). Checked in the problem's scene by level 1's
  /// independent path check; where it is blocked, level 1 plans on from a few states before
  /// the block (or back along object_path_before). Level 1 is asked as usual when it does not do.
  std::vector<geometry::Pose> first_object_path;
  /// The object path that led to the start (world poses, ending at it): where the given path
  /// is blocked, level 1 may also be asked from a state back along it.
  std::vector<geometry::Pose> object_path_before;
  /// Where the given path is blocked, level 1 takes over from a state this many states before
  /// the block, then `lead_in_growth` times as many, and so on back to the start.
  std::size_t lead_in_back = 10;
  std::size_t lead_in_growth = 3;
  std::uint32_t seed = 1;  ///< IK restarts, the query's shortcuts, OMPL's planners
  /// Threads that measure the follows of a take-over point at once (every grasp of every arm
  /// there); 0: one per core. The plan is the same for any number.
  std::size_t threads = 0;
  /// Check the plan with the independent validator before reporting success (its time is
  /// stats.validation_time_s, not part of total_time_s).
  bool validate = true;
  validation::ValidationSettings validation;
};

/// \brief The tunables of ManipulationSettings by name ("follow.resolution"), with their
///        defaults, ranges, units and docs: what `tangle settings` lists and `--set` writes.
///        The seed, threads, time limit, strategy and the like have flags of their own.
const std::vector<util::SettingField<ManipulationSettings>>& manipulationSettingsTable();

/// \brief std::invalid_argument naming the field when settings that each lie in their range
///        cannot work together (a grasp generation whose max_depth is below its squeeze).
void checkSettings(const ManipulationSettings& settings);

}  // namespace tangle::manipulation
