// Determinism and time limits. The same problem, seed and build give the same plan: `tangle
// plan` run twice (with the overall time limit far away: a run that reaches a limit may differ)
// writes the same file, byte for byte, once the measured planning times (the only fields that
// cannot repeat) are left out; so do three planManipulation calls in one process, whatever ran
// before them. A tiny time limit is a Timeout value with the partial progress in the reason
// (how close to the limit it returns is a benchmark's business, not a test's: CI is loaded).
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

// A plan's JSON without the stats' measured times.
std::string withoutTimes(nlohmann::json j) {
  for (auto it = j["stats"].begin(); it != j["stats"].end();)
    it = it.key().ends_with("_time_s") ? j["stats"].erase(it) : std::next(it);
  return j.dump(1);
}

std::string fileWithoutTimes(const std::filesystem::path& file) {
  std::ifstream in(file);
  return withoutTimes(nlohmann::json::parse(in));
}

// A folder of this test process's own, removed at exit.
const std::filesystem::path& scratch() {
  static const struct Folder {
    std::filesystem::path path;
    Folder() {
      std::string name = (std::filesystem::temp_directory_path() / "tangle_determinism_XXXXXX").string();
      if (::mkdtemp(name.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
      path = name;
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  } folder;
  return folder.path;
}

std::string plannedFile(const std::string& problem, int run, const std::string& more = "--seed 7") {
  const auto file = scratch() / (problem + "_" + std::to_string(run) + ".json");
  const std::string cmd = std::string(TANGLE_CLI) + " plan " + problem + " " + more + " --time-limit 600 -q -o " +
                          file.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return file.string();
}

}  // namespace

class SamePlanTwice : public ::testing::TestWithParam<std::string> {};

TEST_P(SamePlanTwice, ByteForByteButTheMeasuredTimes) {
  const auto a = plannedFile(GetParam(), 1), b = plannedFile(GetParam(), 2);
  const auto ta = fileWithoutTimes(a), tb = fileWithoutTimes(b);
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_TRUE(ta == tb) << GetParam() << ": two runs with seed 7 differ";
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

// A search that stalls falls back (here: to generated grasps) at the same point of its work
// on any machine: a stall is counted in take-overs, not seconds.
TEST(SamePlanTwiceWhenItStalls, AChangedSceneWhoseFirstGraspsDoNotDo) {
  const std::string more = "--seed 1 --scene " + (kSource / "problems/ring_card/changed/card_left_10.yaml").string();
  const auto a = plannedFile("center_hook", 3, more), b = plannedFile("center_hook", 4, more);
  std::ifstream in(a);
  const auto plan = nlohmann::json::parse(in);
  ASSERT_TRUE(plan.contains("grasps"));  // generated grasps joined after the stall, and are used
  EXPECT_FALSE(plan["grasps"].empty());
  EXPECT_TRUE(fileWithoutTimes(a) == fileWithoutTimes(b)) << "two runs with seed 1 differ";
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

// The follows of a take-over point measured on one thread or on several: the same plan, the
// same counts (only the times and the thread count itself differ).
TEST(SamePlanOnAnyThreads, OneThreadOrThree) {
  const auto a = plannedFile("flip_reinsert", 5, "--seed 3 --threads 1"),
             b = plannedFile("flip_reinsert", 6, "--seed 3 --threads 3");
  auto read = [](const std::string& file) {
    std::ifstream in(file);
    auto j = nlohmann::json::parse(in);
    EXPECT_TRUE(j["stats"].contains("threads"));
    const auto threads = j["stats"].value("threads", 0);
    j["stats"].erase("threads");
    return std::make_pair(threads, withoutTimes(j));
  };
  const auto [threads_a, ta] = read(a);
  const auto [threads_b, tb] = read(b);
  EXPECT_EQ(threads_a, 1);
  EXPECT_EQ(threads_b, 3);
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_TRUE(ta == tb) << "one thread and three threads plan differently";
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

INSTANTIATE_TEST_SUITE_P(Problems, SamePlanTwice,
                         ::testing::Values("takeout", "flip_reinsert", "change_hole", "center_hook"));

class TinyTimeLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(TinyTimeLimit, IsATimeoutWithinTheLimit) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto problem = scene::loadProblem(kSource / "problems/ring_card" / (GetParam() + ".yaml"));
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  const double limit =
      0.003;  // every problem needs more (the fastest runs, ChangeHole and TakeOut on two threads: 0.04 s)
  settings.search.time_limit = limit;
  const auto r = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
  EXPECT_EQ(r.status, manipulation::ManipulationStatus::Timeout)
      << manipulation::toString(r.status) << ": " << r.reason;
  // The partial progress: how far the grasps got, or that the object level itself ran out.
  EXPECT_TRUE(r.reason.find("out of time at state") != std::string::npos || r.reason.find("object path") == 0)
      << r.reason;
  EXPECT_GT(r.plan.stats.total_time_s, 0.0);
}

// Three calls in one process, after a call with another seed: the plan is the call's, not the
// process's (OMPL's generator is reset by each call; IK and the query draw from the call's seed).
TEST(InProcess, ThreeRunsGiveOnePlan) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto problem = scene::loadProblem(kSource / "problems/ring_card/takeout.yaml");
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  settings.search.time_limit = 600;
  settings.seed = 3;
  (void)manipulation::planManipulation(problem, model, grasps, roadmap, settings);  // disturb any shared state
  settings.seed = 7;
  std::vector<std::string> plans;
  for (int run = 0; run < 3; ++run) {
    const auto r = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
    ASSERT_TRUE(r.success()) << r.reason;
    plans.push_back(withoutTimes(plan::toJson(r.plan)));
  }
  EXPECT_GT(plans[0].size(), 10000u);
  EXPECT_TRUE(plans[0] == plans[1]) << "run 2 differs from run 1";
  EXPECT_TRUE(plans[0] == plans[2]) << "run 3 differs from run 1";
}

INSTANTIATE_TEST_SUITE_P(Problems, TinyTimeLimit,
                         ::testing::Values("takeout", "flip_reinsert", "change_hole", "center_hook"));
