#pragma once
/// \file
/// \brief Replanning from a reached state (the paper: "if the solution becomes infeasible,
///        then replanning is possible, with the currently reached configuration as a starting
///        point"): a plan was being executed, the scene changed (an obstacle appeared ahead);
///        the rest is planned from where the robot is, the object held as it is there.
///
/// The rest starts at a state the plan passes and the validator checked: the last waypoint, at
/// or before the time asked, of a transit (an arm moving freely) or a transfer (the holding
/// arm carrying the object), where at most one hand touches the object. The robot stops there:
/// the segment it was in is cut at that waypoint and timed again to end at rest. The rest is
/// planned by planManipulation from that state (the robot's joints, the object's pose, the hold
/// as ManipulationSettings::start_hold; via poses the plan passed before are left out), and the
/// plan up to the cut and the rest, stitched, must pass the independent validator in the
/// changed scene.

#include <memory>
#include <optional>
#include <string>

#include "tangle/manipulation/ManipulationPlanner.h"

namespace tangle::manipulation {

/// \brief The rest of a plan, planned again from a reached state, and the whole plan stitched.
struct ReplanResult {
  ManipulationStatus status = ManipulationStatus::BadInput;
  std::string reason;
  double cut_time = 0.0;                    ///< [s] in the old plan: where the rest begins (the robot stopped there)
  std::size_t cut_segment = 0;              ///< the old plan's segment that was cut
  std::optional<plan::Hold> hold;           ///< who held the object there (none: it rested)
  scene::Problem rest_problem;              ///< what was planned: the changed scene, from the reached state
  plan::Plan rest;                          ///< from the reached state (time 0) to the goal
  plan::Plan stitched;                      ///< the old plan up to the cut (stopping there), then the rest
  validation::ValidationReport validation;  ///< the stitched plan against `problem` in its scene
  double planning_time_s = 0.0;             ///< the rest's planning (both levels)
  [[nodiscard]] bool success() const { return status == ManipulationStatus::Success && validation.valid(); }
};

/// \brief Plans the rest of `plan` from its state at `at` seconds (see the file comment) in
///        `problem`, the task the plan was made for with the changed scene (its start, goal and
///        via poses the plan's). A time outside [0, duration), a plan for another robot or
///        problem, or one whose waypoints are not timed as they were executed, is BadInput
///        with the reason; no plan is a value, not an exception.
ReplanResult replanFrom(const plan::Plan& plan, double at, const scene::Problem& problem,
                        std::shared_ptr<const robot::RobotModel> model, const GraspSet& grasps,
                        std::shared_ptr<const object_planning::Roadmap> roadmap,
                        const ManipulationSettings& settings = {}, const ProgressFn& progress = {});

/// \brief For benchmarks and tests: `problem`'s scene with a sphere of `radius` that appears
///        ahead of time `at` on `plan`: on the object's surface (its highest point) at one of the
///        poses the plan carries it through after `at` + 0.5 s, such that the validator finds the
///        plan touching it only after `at`, the object's start and goal poses are clear of
///        it, and it is in free space (at least `radius` from every obstacle already there).
///        The object's highest point at up to `tries` poses evenly spread is tried first, then
///        at twice as many the point leading its motion and the points farthest along +-x,
///        +-y and -z; nothing when none does.
std::optional<std::shared_ptr<const scene::Scene>> sceneWithObstacleAhead(
    const plan::Plan& plan, double at, const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
    double radius = 0.01, std::size_t tries = 12);

}  // namespace tangle::manipulation
