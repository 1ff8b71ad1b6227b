// Level 2 end to end: the bundled problems plan with a fixed seed and the independent
// validator accepts the plans; the plan file and its per-arm trajectories read back; bad
// input is a value with a reason.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../BundledData.h"
#include "../TempDir.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/validation/PlanValidator.h"

using namespace tangle;

namespace {

const std::filesystem::path& kDir = test::kRingCard;

std::shared_ptr<const robot::RobotModel> robotModel() { return test::bundledRobot(); }

manipulation::ManipulationResult planProblem(const scene::Problem& problem, std::uint32_t seed = 1) {
  manipulation::ManipulationSettings settings;
  settings.seed = seed;
  settings.search.time_limit = problem.time_limit;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  return manipulation::planManipulation(problem, robotModel(), grasps, roadmap, settings);
}

}  // namespace

class BundledProblem : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledProblem, PlansAndTheValidatorAcceptsThePlan) {
  // "CLASS/PROBLEM" or "CLASS/PROBLEM@SEED"
  const auto at = GetParam().find('@');
  const std::uint32_t seed =
      at == std::string::npos ? 1 : static_cast<std::uint32_t>(std::stoul(GetParam().substr(at + 1)));
  auto problem = scene::loadProblem(kDir.parent_path() / (GetParam().substr(0, at) + ".yaml"));
  // A test of what is planned, not how fast: under the sanitizers, beside the browser test,
  // CenterHook's 60 s limit was reached (Release plans it in about 2 s).
  problem.time_limit = 600;
  const auto r = planProblem(problem, seed);
  ASSERT_TRUE(r.success()) << manipulation::toString(r.status) << ": " << r.reason;
  const auto report = validation::validatePlan(r.plan, problem, robotModel());
  std::string why;
  for (const auto& v : report.violations) why += v.kind + " at " + std::to_string(v.time) + ": " + v.message + "\n";
  EXPECT_TRUE(report.valid()) << why;
  const auto& st = r.plan.stats;
  EXPECT_GE(st.grasps, 1u);
  EXPECT_EQ(st.grasp_switches + 1, st.grasps);
  EXPECT_EQ(st.grasp_sequence.size(), st.grasps);
  EXPECT_GT(st.arm_planner_calls, 0u);
  EXPECT_GT(st.ik_calls, 0u);
  // Every segment continues where the one before ended.
  for (std::size_t i = 1; i < r.plan.segments.size(); ++i)
    EXPECT_LT(
        (r.plan.segments[i].waypoints.front().q - r.plan.segments[i - 1].waypoints.back().q).cwiseAbs().maxCoeff(),
        1e-9)
        << i;
}

// Every bundled class's problems (problems/CLASS/PROBLEM), with its stored roadmap and grasps,
// seed 1 unless named: this suite runs under ASan too, so the seeds are ones that plan without
// a stall (docs/benchmarks.md has seeds 1-5 of every problem).
INSTANTIATE_TEST_SUITE_P(Problems, BundledProblem,
                         ::testing::Values("ring_card/takeout", "ring_card/flip_reinsert", "ring_card/change_hole",
                                           "ring_card/center_hook", "keychain/take_off@7", "keychain/put_on",
                                           "keychain/turn_over", "coat_hanger/lift_off@8", "coat_hanger/turn_around",
                                           "coat_hanger/move_past@3"),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;
                           std::replace(name.begin(), name.end(), '/', '_');
                           std::replace(name.begin(), name.end(), '@', '_');
                           return name;
                         });

TEST(PlanFile, ReadsBackWhatWasWrittenAndExportsTrajectories) {
  const auto problem = scene::loadProblem(kDir / "change_hole.yaml");
  const auto r = planProblem(problem);
  ASSERT_TRUE(r.success()) << r.reason;
  const test::TempDir dir("tangle_test_plan");
  const auto file = dir / "plan.json";
  plan::savePlan(r.plan, file);
  const auto back = plan::loadPlan(file);
  ASSERT_EQ(back.segments.size(), r.plan.segments.size());
  EXPECT_EQ(back.variables, r.plan.variables);
  EXPECT_EQ(back.stats.grasps, r.plan.stats.grasps);
  for (std::size_t i = 0; i < back.segments.size(); ++i) {
    EXPECT_EQ(back.segments[i].kind, r.plan.segments[i].kind);
    ASSERT_EQ(back.segments[i].waypoints.size(), r.plan.segments[i].waypoints.size());
    for (std::size_t k = 0; k < back.segments[i].waypoints.size(); ++k)
      EXPECT_LT((back.segments[i].waypoints[k].q - r.plan.segments[i].waypoints[k].q).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_TRUE(validation::validatePlan(back, problem, robotModel()).valid());
  std::filesystem::remove(file);

  const auto traj = plan::jointTrajectory(r.plan, {"r_shoulder_pan_joint", "r_gripper_l_finger_joint"});
  ASSERT_EQ(traj["joint_names"].size(), 2u);
  double last = -1;
  for (const auto& p : traj["points"]) {
    const double t = p["time_from_start"]["sec"].template get<double>() +
                     1e-9 * p["time_from_start"]["nanosec"].template get<double>();
    EXPECT_GT(t, last);
    last = t;
    EXPECT_EQ(p["positions"].size(), 2u);
  }
  EXPECT_NEAR(last, r.plan.duration(), 1e-6);
}

TEST(PlanFile, AMalformedFileIsOneErrorNamingTheField) {
  const test::TempDir dir("tangle_bad_plan");
  const auto file = dir / "tangle_bad_plan.json";
  std::ofstream(file) << R"({"format": "tangle-plan", "version": 1, "problem": "x", "robot": "r", "variables": ["a"],
                           "segments": [{"kind": "fly", "arm": "", "held_by": [], "waypoints": []}]})";
  try {
    plan::loadPlan(file);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("segments[0].kind"), std::string::npos) << e.what();
  }
  std::filesystem::remove(file);
}

TEST(ManipulationInput, ARobotStartInCollisionIsAReasonNotACrash) {
  auto problem = scene::loadProblem(kDir / "takeout.yaml");
  problem.robot_start.joints = {{"r_shoulder_pan_joint", 0.7}, {"l_shoulder_pan_joint", -0.7}};
  problem.robot_start.state.clear();
  const auto r = planProblem(problem);
  EXPECT_EQ(r.status, manipulation::ManipulationStatus::BadInput);
  EXPECT_NE(r.reason.find("collision"), std::string::npos) << r.reason;
}

// The second bundled robot (two Panda-like arms, robots/make_panda_dual_arm.py) plans a bundled
// problem with the same grasp file and roadmap, and the validator accepts the plan with it.
TEST(SecondRobot, ThePandaArmsPlanFlipReinsertAndTheValidatorAcceptsIt) {
  const auto panda = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/panda_dual_arm.urdf",
                                             std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/panda_dual_arm.srdf");
  auto problem = scene::loadProblem(kDir / "flip_reinsert.yaml");
  problem.time_limit = 600;
  manipulation::ManipulationSettings settings;
  settings.search.time_limit = problem.time_limit;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  const auto r = manipulation::planManipulation(problem, panda, grasps, roadmap, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(r.plan.robot, "panda_dual_arm");
  EXPECT_GE(r.plan.stats.grasp_switches, 1u) << "handed from arm to arm";
  // The planner ran the independent validator with this robot (settings.validate); its verdict:
  EXPECT_TRUE(settings.validate);
  EXPECT_TRUE(r.validation.valid()) << (r.validation.violations.empty() ? "" : r.validation.violations.front().message);
  EXPECT_GT(r.validation.states_checked, 10000u);
}
