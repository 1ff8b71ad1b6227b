// Level 2 in scenes it was not tuned for (problems/ring_card/changed/): the way onto a table
// that moved against the card, more grasps when the file's dead-end, detours around an
// obstacle that blocks every stored route, and a failure that says where and why.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "../BundledData.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/validation/PlanValidator.h"

using namespace tangle;

namespace {

const std::filesystem::path& kDir = test::kRingCard;

std::shared_ptr<const robot::RobotModel> robotModel() { return test::bundledRobot(); }

struct Planned {
  scene::Problem problem;
  manipulation::ManipulationResult result;
};

Planned planIn(const std::string& problem_name, const std::string& scene_file,
               manipulation::ManipulationSettings settings = {}) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Planned p{scene::loadProblem(kDir / (problem_name + ".yaml"), kDir / "changed" / scene_file), {}};
  // What is planned, not how fast (the sanitizers are ten times slower).
  p.problem.time_limit = 600;
  settings.search.time_limit = p.problem.time_limit;
  const auto grasps = manipulation::loadGraspSet(p.problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(p.problem.scene->roadmap_file));
  p.result = manipulation::planManipulation(p.problem, robotModel(), grasps, roadmap, settings);
  return p;
}

void expectValid(const Planned& p) {
  ASSERT_TRUE(p.result.success()) << manipulation::toString(p.result.status) << ": " << p.result.reason;
  const auto report = validation::validatePlan(p.result.plan, p.problem, robotModel());
  std::string why;
  for (const auto& v : report.violations) why += v.kind + " at " + std::to_string(v.time) + ": " + v.message + "\n";
  EXPECT_TRUE(report.valid()) << why;
}

}  // namespace

// The card moved 3 cm away and 5 cm aside, the table did not: the table goal and the pose
// above it are attached to the table, so the last motion is straight down (it timed out with
// the ring 12 states short of the goal when they moved with the card).
TEST(ChangedScenes, TakeOutComesDownOntoTheTableWhereTheTableIs) {
  const auto p = planIn("takeout", "card_moved.yaml");
  expectValid(p);
  EXPECT_EQ(p.result.plan.stats.object_paths, 1u);
}

// A block in front of the card's middle: no grasp of the file can take the ring hanging
// through both holes, the search dead-ends, and grasps generated from the ring's shape do it.
// The plan carries the generated grasps it uses, and the validator checks them from the plan.
TEST(ChangedScenes, GeneratedGraspsTakeOverWhenTheFilesDeadEnd) {
  const auto p = planIn("center_hook", "extra_obstacle.yaml");
  expectValid(p);
  ASSERT_FALSE(p.result.plan.grasps.empty());
  for (const auto& g : p.result.plan.grasps) EXPECT_EQ(g.name.rfind("generated_", 0), 0u) << g.name;
  bool used = false;
  for (const auto& s : p.result.plan.stats.grasp_sequence) used |= s.find(":generated_") != std::string::npos;
  EXPECT_TRUE(used);
}

// ChangeHole beside the block, seed 2: the first grasp found for it is a generated one whose
// open fingers touch the card at the grasp pose (a plan the validator rejected, reported as
// invalid_plan). Every take-over checks the open hand there now: the plan made validates.
TEST(ChangedScenes, TheOpenHandAtAFirstGraspTouchesNothing) {
  manipulation::ManipulationSettings settings;
  settings.seed = 2;
  expectValid(planIn("change_hole", "extra_obstacle.yaml", settings));
}

// Without generated grasps and with one object path, the same problem fails at once, and the
// reason says which state of which path stopped it.
TEST(ChangedScenes, AFailureNamesThePathAndTheStateThatStoppedIt) {
  manipulation::ManipulationSettings settings;
  settings.more_grasps = 0;
  settings.max_object_paths = 1;
  const auto p = planIn("center_hook", "extra_obstacle.yaml", settings);
  ASSERT_EQ(p.result.status, manipulation::ManipulationStatus::NoGraspSequence) << p.result.reason;
  EXPECT_NE(p.result.reason.find("path 1 (806 states, 24 grasps): dead end at state"), std::string::npos)
      << p.result.reason;
  EXPECT_EQ(p.result.plan.stats.object_paths, 1u);
}

// A pillar in front of hole A blocks every stored route out of it (a vertex inside the
// pillar): level 1 plans a detour around the blocked stretch, and level 2 follows it.
TEST(ChangedScenes, ADetourAroundAPillarThatBlocksEveryStoredRoute) {
  manipulation::ManipulationSettings settings;
  settings.query.time_limit = 60;  // what is planned, not how fast: the detour's planner under the sanitizers
  settings.query.bridge_time = 30;
  const auto p = planIn("takeout", "pillar_front.yaml", settings);
  expectValid(p);
}
