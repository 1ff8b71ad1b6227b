// Plans a problem with both levels from C++ and checks the plan with the validator:
//   plan_problem [PROBLEM] [SEED]   (a problem's name, or a problem file; default takeout)
// Build against an installed tangle: examples/cpp/CMakeLists.txt (find_package(tangle)).
#include <ompl/util/Console.h>

#include <cstdio>
#include <string>

#include "tangle/tangle.h"

int main(int argc, char** argv) {
  using namespace tangle;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string name = argc > 1 ? argv[1] : "takeout";
  // Names are looked up on the problem search path ($TANGLE_PROBLEM_PATH, then the bundled classes).
  const auto problem = scene::loadProblem(scene::resolveProblemFile(name, scene::problemClassesOnPath()));
  const auto robot_files = scene::robotFor(problem);  // the problem's robot, else its scene's
  const auto robot = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits);
  const auto grasps = manipulation::loadGraspSetFor(*problem.scene);
  // Revalidated in memory when the scene's fixtures changed since the roadmap was stored.
  const auto fitted = object_planning::loadRoadmapFor(problem.scene->roadmap_file, *problem.scene);
  if (fitted.revalidated) std::fprintf(stderr, "%s\n", fitted.note(problem.scene->roadmap_file.string()).c_str());
  const auto roadmap = fitted.roadmap;

  manipulation::ManipulationSettings settings;  // plain values with defaults
  settings.seed = argc > 2 ? static_cast<std::uint32_t>(std::stoul(argv[2])) : 1;
  const auto result = manipulation::planManipulation(problem, robot, grasps, roadmap, settings);
  if (!result.success()) {
    std::printf("%s: no plan (%s): %s\n", problem.name.c_str(), manipulation::toString(result.status),
                result.reason.c_str());
    return 1;
  }
  const auto report = validation::validatePlan(result.plan, problem, robot);  // independent of the planner
  std::printf("%s: %zu grasps, %zu waypoints, %.1f s of motion, %s\n", problem.name.c_str(), result.plan.stats.grasps,
              result.plan.waypointCount(), result.plan.duration(), report.valid() ? "valid" : "INVALID");
  plan::savePlan(result.plan, problem.name + ".json");
  return report.valid() ? 0 : 1;
}
