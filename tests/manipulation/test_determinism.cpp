// Determinism and time limits. The same problem, seed and build give the same plan: `tangle
// plan` run twice (with the overall time limit far away: a run that reaches a limit may differ)
// writes the same file, byte for byte, once the measured planning times (the
// only fields that cannot repeat) are left out. A tiny time limit is a Timeout value, returned
// within the limit plus 10 % or 50 ms, with the partial progress in the reason.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

// The plan file without the stats' measured times.
std::string withoutTimes(const std::filesystem::path& file) {
  std::ifstream in(file);
  auto j = nlohmann::json::parse(in);
  for (auto it = j["stats"].begin(); it != j["stats"].end();)
    it = it.key().ends_with("_time_s") ? j["stats"].erase(it) : std::next(it);
  return j.dump(1);
}

std::string plannedFile(const std::string& problem, int run) {
  const auto file = std::filesystem::temp_directory_path() / ("tangle_determinism_" + problem + "_" + std::to_string(run) + ".json");
  const std::string cmd = std::string(TANGLE_CLI) + " plan " + problem + " --seed 7 --time-limit 600 -q -o " + file.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return file.string();
}

}  // namespace

class SamePlanTwice : public ::testing::TestWithParam<std::string> {};

TEST_P(SamePlanTwice, ByteForByteButTheMeasuredTimes) {
  const auto a = plannedFile(GetParam(), 1), b = plannedFile(GetParam(), 2);
  const auto ta = withoutTimes(a), tb = withoutTimes(b);
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_TRUE(ta == tb) << GetParam() << ": two runs with seed 7 differ";
  std::filesystem::remove(a);
  std::filesystem::remove(b);
}

INSTANTIATE_TEST_SUITE_P(Problems, SamePlanTwice, ::testing::Values("takeout", "flip_reinsert", "change_hole", "center_hook"));

class TinyTimeLimit : public ::testing::TestWithParam<std::string> {};

TEST_P(TinyTimeLimit, IsATimeoutWithinTheLimit) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  const auto problem = scene::loadProblem(kSource / "problems/ring_card" / (GetParam() + ".yaml"));
  const auto model = robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  auto roadmap = std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  const double limit = 0.1;  // every problem needs more (the fastest TakeOut run: 0.16 s)
  settings.search.time_limit = limit;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, manipulation::ManipulationStatus::Timeout) << manipulation::toString(r.status) << ": " << r.reason;
  EXPECT_LE(took, limit + std::max(0.1 * limit, 0.05)) << "returned after " << took << " s";
  // The partial progress: how far the grasps got, or that the object level itself ran out.
  EXPECT_TRUE(r.reason.find("farthest") != std::string::npos || r.reason.find("object path") == 0) << r.reason;
  EXPECT_GT(r.plan.stats.total_time_s, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Problems, TinyTimeLimit, ::testing::Values("takeout", "flip_reinsert", "change_hole", "center_hook"));
