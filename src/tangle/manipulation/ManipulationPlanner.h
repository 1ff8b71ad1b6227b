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

#include "tangle/manipulation/GraspSet.h"
#include "tangle/manipulation/ManipulationSettings.h"
#include "tangle/manipulation/Search.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"
#include "tangle/validation/PlanValidator.h"

namespace tangle::manipulation {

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

/// \brief One attempt of level 2's search (SearchResult::attempts) by name: together, why each
///        grasp was or was not taken (`tangle plan --explain`).
struct SearchAttempt {
  std::size_t object_path = 1;  ///< which of level 1's object paths the search was on (1: the first)
  AttemptKind kind = AttemptKind::Follow;
  std::string arm;                 ///< the arm's group: it follows, takes over, lets go or releases
  std::string grasp;               ///< its grasp (the one it holds, for let_go and finish)
  std::size_t at = 0;              ///< path state
  std::size_t reach = 0;           ///< follow, take_over: the state the grasp carries the object to (exclusive)
  bool ok = false;                 ///< follow: it carries the object past the holding grasp; the rest: it worked
  std::optional<Failure> failure;  ///< why it stopped or failed, when known (describe() says it)
};

/// \brief A plan, or why there is none.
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
