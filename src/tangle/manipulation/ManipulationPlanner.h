#pragma once
/// \file
/// \brief Level 2 of the paper: the robot's arms drag the object along the object path of
///        level 1, handing it from one arm to the other when a grasp can follow no further
///        (approach, grasp, the old arm's release, retreat and tuck), or putting it down where
///        it rests and taking it again (a one-armed robot), chosen by the search of Search.h.
///        The result is a plan::Plan.

#include <functional>
#include <memory>
#include <string>

#include "tangle/arm_planning/ArmPlanner.h"
#include "tangle/manipulation/Follow.h"
#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/manipulation/PutDown.h"
#include "tangle/manipulation/RobotPlacement.h"
#include "tangle/manipulation/Search.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"
#include "tangle/trajectory/TimeParameterization.h"
#include "tangle/validation/PlanValidator.h"

namespace tangle::manipulation {

/// \brief Settings of manipulation planning (every level's), with defaults.
struct ManipulationSettings {
  SearchSettings search;
  FollowSettings follow;
  arm_planning::ArmPlanningSettings arm;
  object_planning::QuerySettings query;
  /// IK branches tried for a grasp's first state when one collides (the arm is redundant:
  /// another elbow position may clear the other arm or the card); the longest follow wins.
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
  /// The stretch routed around: this many path states from the first one no grasp passed.
  std::size_t avoid_states = 40;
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
  std::uint32_t seed = 1;  ///< IK restarts, the query's shortcuts, OMPL's planners
  /// Threads that measure the follows of a take-over point at once (every grasp of every arm
  /// there); 0: one per core. The plan is the same for any number.
  std::size_t threads = 0;
  /// Check the plan with the independent validator before reporting success (its time is
  /// stats.validation_time_s, not part of total_time_s).
  bool validate = true;
  validation::ValidationSettings validation;
};

/// \brief The geometry behind level 2's search as a SearchSpace (the robot, the scene and the
///        object path, world poses): what planManipulation searches. For tools and
///        benchmarks that drive single steps (a follow, one handover). `problem`, `grasps`,
///        `settings` and `stats` must outlive it.
std::unique_ptr<SearchSpace> makeHandoverSpace(std::shared_ptr<const robot::RobotModel> model,
                                               const scene::Problem& problem, const GraspSet& grasps,
                                               std::vector<geometry::Pose> path, const ManipulationSettings& settings,
                                               plan::PlanStats& stats);

/// InvalidPlan: the search found a plan that the independent validator rejects (a planner bug;
/// the plan is kept in the result for inspection, the reason holds the first violation).
enum class ManipulationStatus { Success, BadInput, NoObjectPath, NoGraspSequence, Timeout, InvalidPlan };

/// \brief How many of `via`, in order, `poses` pass: each within the validator's position and
///        angle tolerances of a pose at or after where the one before was passed (as the
///        validator's `via` check counts them).
std::size_t viasPassed(const std::vector<geometry::Pose>& poses, const std::vector<geometry::Pose>& via,
                       const validation::ValidationSettings& tolerances);

/// \brief "success", "bad_input", ...
const char* toString(ManipulationStatus status);

/// \brief A plan, or why there is none.
/// \brief One attempt of level 2's search (SearchResult::attempts) by name: together, why each
///        grasp was or was not taken (`tangle plan --explain`).
struct SearchAttempt {
  std::size_t object_path = 1;  ///< which of level 1's object paths the search was on (1: the first)
  std::string kind;             ///< "follow", "let_go", "take_over", "confirm", "finish"
  std::string arm;              ///< the arm's group: it follows, takes over, lets go or releases
  std::string grasp;            ///< its grasp (the one it holds, for let_go and finish)
  std::size_t at = 0;           ///< path state
  std::size_t reach = 0;        ///< follow, take_over: the state the grasp carries the object to (exclusive)
  bool ok = false;              ///< follow: it carries the object past the holding grasp; the rest: it worked
  std::string reason;           ///< why it stopped or failed, when known
};

struct ManipulationResult {
  ManipulationStatus status = ManipulationStatus::NoGraspSequence;
  std::string reason;
  std::vector<SearchAttempt> attempts;      ///< every attempt of the search, on each object path in turn
  plan::Plan plan;                          ///< complete on success (and for InvalidPlan); its stats also on failure
  validation::ValidationReport validation;  ///< the validator's verdict, when settings.validate and a plan was found
  [[nodiscard]] bool success() const { return status == ManipulationStatus::Success; }
};

/// \brief The attempts as text for people, one line per take-over state and arm for its follows
///        (how many grasps hold the object there, the farthest, what stops the others) and one
///        per take-over, let-go check, confirmation and release (what failed and why).
std::string explainAttempts(const std::vector<SearchAttempt>& attempts);

/// \brief Progress messages for people ("handover at state 56: ...").
using ProgressFn = std::function<void(const std::string&)>;

/// \brief The robot configuration a problem starts from (its group state and joints).
Eigen::VectorXd startConfiguration(const robot::RobotModel& model, const scene::Problem& problem);

/// \brief Plans `problem` with `grasps` on `roadmap` (which must match the scene's
///        fingerprint). Outcomes are values; misuse (a model without arms) throws.
ManipulationResult planManipulation(const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
                                    const GraspSet& grasps, std::shared_ptr<const object_planning::Roadmap> roadmap,
                                    const ManipulationSettings& settings = {}, const ProgressFn& progress = {});

}  // namespace tangle::manipulation
