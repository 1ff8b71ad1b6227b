#include "tangle/manipulation/ManipulationPlanner.h"

#include "tangle/manipulation/detail/HandoverSpace.h"
#include "tangle/manipulation/detail/PlanningRun.h"

namespace tangle::manipulation {

const char* toString(ManipulationStatus status) {
  switch (status) {
    case ManipulationStatus::Success:
      return "success";
    case ManipulationStatus::BadInput:
      return "bad_input";
    case ManipulationStatus::NoObjectPath:
      return "no_object_path";
    case ManipulationStatus::NoGraspSequence:
      return "no_grasp_sequence";
    case ManipulationStatus::Timeout:
      return "timeout";
    case ManipulationStatus::InvalidPlan:
      return "invalid_plan";
  }
  return "unknown";
}

std::size_t viasPassed(const std::vector<geometry::Pose>& poses, const std::vector<geometry::Pose>& via,
                       const validation::ValidationSettings& tolerances) {
  std::size_t passed = 0, w = 0;
  while (passed < via.size()) {
    while (w < poses.size() &&
           !((poses[w].translation() - via[passed].translation()).norm() <= tolerances.position_tolerance &&
             geometry::rotationAngle(poses[w], via[passed]) <= tolerances.angle_tolerance))
      ++w;
    if (w == poses.size()) break;
    ++passed;
  }
  return passed;
}

Eigen::VectorXd startConfiguration(const robot::RobotModel& model, const scene::Problem& problem) {
  Eigen::VectorXd q = model.neutral();
  if (!problem.robot_start.state.empty()) q = model.withState(problem.robot_start.state, q);
  return model.withValues(problem.robot_start.joints, q);
}

std::unique_ptr<SearchSpace> makeHandoverSpace(std::shared_ptr<const robot::RobotModel> model,
                                               const scene::Problem& problem, const GraspSet& grasps,
                                               std::vector<geometry::Pose> path, const ManipulationSettings& settings,
                                               plan::PlanStats& stats) {
  return std::make_unique<detail::HandoverSpace>(std::move(model), problem, grasps, std::move(path), settings,
                                                 detail::Report{}, stats);
}

// The algorithm (the paper's Fig. 3, and what level 2 does when its grasps get stuck); each
// stage is a method of PlanningRun in a file of its own (PlanningRun.h says which).
ManipulationResult planManipulation(const scene::Problem& asked, std::shared_ptr<const robot::RobotModel> model,
                                    const GraspSet& grasps, std::shared_ptr<const object_planning::Roadmap> roadmap,
                                    const ManipulationSettings& settings, const ProgressFn& progress) {
  robot::requireGrippingArms(*model, asked.rest_state);
  requireGraspsFit(grasps, asked.scene->object);
  settings.timing.check();
  checkSettings(settings);
  detail::PlanningRun run(asked, std::move(model), grasps, std::move(roadmap), settings, progress);

  // The robot's start is checked once, before any path (after where it stands is searched, if it is).
  if (!run.placementSearched())
    if (const auto bad = run.badStart()) return run.done(ManipulationStatus::BadInput, *bad);
  // The grasps the robot's hand can close with, and the hold the object starts in.
  if (const auto bad = run.fitGrasps()) return run.done(ManipulationStatus::BadInput, *bad);

  // Level 1: the object's path (the one given, else the stored roadmap's).
  detail::ObjectPath object = run.firstObjectPath();
  if (!object.query.success())
    return run.done(object.query.status == object_planning::QueryStatus::Timeout ? ManipulationStatus::Timeout
                                                                                 : ManipulationStatus::NoObjectPath,
                    "object path: " + object.query.reason);
  if (run.placementSearched())
    if (const auto bad = run.placeRobot(object)) return run.done(ManipulationStatus::BadInput, *bad);

  // Level 2 on each object path in turn: the grasp search along it; where the arms cannot carry
  // the object on, more grasps, a detour of level 1, a path through a placement, or the robot
  // standing elsewhere.
  for (;;) {
    if (run.searchOn(object)) return run.complete();
    if (!run.tryNext(object)) return run.failed();
  }
}

}  // namespace tangle::manipulation
