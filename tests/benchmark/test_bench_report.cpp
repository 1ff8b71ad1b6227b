// The benchmark report: summaries count failures as failures, the JSON has the documented
// shape and reads back, the table and the plot name every problem and strategy; a real run on
// TakeOut is valid, and one with a time limit too short to plan is a counted failure.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <nlohmann/json.hpp>

#include "tangle/benchmark/PlanBenchmark.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

benchmark::RunRecord run(const std::string& problem, const std::string& strategy, std::uint32_t seed, double t,
                         bool valid, std::size_t grasps) {
  benchmark::RunRecord r;
  r.problem = problem;
  r.strategy = strategy;
  r.seed = seed;
  r.success = valid;
  r.valid = valid;
  r.time_s = t;
  r.grasps = valid ? grasps : 0;
  r.grasp_switches = valid ? grasps - 1 : 0;
  r.arm_planner_calls = 10;
  r.following_s = t / 2;
  if (!valid) r.reason = "timeout: no sequence of grasps found within 0.1 s";
  return r;
}

}  // namespace

TEST(BenchReport, StatsOfValues) {
  const auto s = benchmark::statsOf({3.0, 1.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_NEAR(s.std, 1.2909944, 1e-6);  // sample standard deviation
  EXPECT_DOUBLE_EQ(benchmark::statsOf({}).mean, 0.0);
}

TEST(BenchReport, FailuresAreCountedNotDroppedAndTheJsonReadsBack) {
  const std::vector<benchmark::RunRecord> runs{
      run("takeout", "lazy", 1, 0.5, true, 4), run("takeout", "lazy", 2, 0.7, true, 3),
      run("takeout", "lazy", 3, 0.1, false, 0), run("takeout", "paper", 1, 1.5, true, 4)};
  const auto summaries = benchmark::summarize(runs);
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0].strategy, "lazy");
  EXPECT_EQ(summaries[0].runs, 3u);
  EXPECT_EQ(summaries[0].successes, 2u);
  EXPECT_EQ(summaries[0].valid, 2u);
  EXPECT_NEAR(summaries[0].time_s.mean, (0.5 + 0.7 + 0.1) / 3, 1e-12) << "a failed run's time counts";
  EXPECT_DOUBLE_EQ(summaries[0].grasps.mean, 3.5) << "grasps over the valid runs";

  const benchmark::Machine machine{"test cpu", 2, "Release", "2026-12-14T00:00:00Z", "0.1.0"};
  const nlohmann::json j = nlohmann::json::parse(benchmark::toJson(machine, summaries, runs).dump());
  EXPECT_EQ(j["machine"]["cpu"], "test cpu");
  EXPECT_EQ(j["machine"]["cores"], 2);
  ASSERT_EQ(j["results"].size(), 2u);
  const auto& r = j["results"][0];
  EXPECT_EQ(r["problem"], "takeout");
  EXPECT_EQ(r["strategy"], "lazy");
  EXPECT_EQ(r["runs"], 3);
  EXPECT_EQ(r["successes"], 2);
  EXPECT_EQ(r["valid"], 2);
  for (const char* k : {"mean", "std", "median", "min", "max"}) EXPECT_TRUE(r["time_s"].contains(k)) << k;
  EXPECT_TRUE(r["grasp_switches"].contains("mean"));
  EXPECT_TRUE(r["grasp_switches"].contains("max"));
  for (const char* k : {"object", "following", "arm_planning", "validation"})
    EXPECT_TRUE(r["breakdown_s"].contains(k)) << k;
  EXPECT_DOUBLE_EQ(r["paper"]["time_mean_s"].get<double>(), 85.6);
  EXPECT_EQ(j["runs"].size(), 4u);
  EXPECT_FALSE(j["runs"][2]["valid"].get<bool>());
  EXPECT_FALSE(j["runs"][2]["reason"].get<std::string>().empty());

  const std::string table = benchmark::table(machine, summaries);
  EXPECT_NE(table.find("takeout"), std::string::npos);
  EXPECT_NE(table.find("2/3"), std::string::npos) << table;
  EXPECT_NE(table.find("85.6"), std::string::npos) << table;
  const std::string svg = benchmark::svgPlot(machine, runs, summaries);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("paper"), std::string::npos);
  const std::string csv = benchmark::toCsv(runs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
}

TEST(BenchReport, ARealRunIsValidAndATooShortLimitIsAFailure) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto problem = scene::loadProblem(std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card/takeout.yaml");
  const auto model = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                             std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  const auto ok = benchmark::runOnce(problem, model, grasps, roadmap, manipulation::Strategy::Lazy, 1, settings);
  EXPECT_TRUE(ok.success && ok.valid) << ok.reason;
  EXPECT_GT(ok.validation_s, 0.0);
  settings.search.time_limit = 1e-4;
  const auto late = benchmark::runOnce(problem, model, grasps, roadmap, manipulation::Strategy::Lazy, 1, settings);
  EXPECT_FALSE(late.success);
  EXPECT_FALSE(late.valid);
  EXPECT_NE(late.reason.find("timeout"), std::string::npos) << late.reason;
}

TEST(BenchReport, ObjectLevelRecordsJoinTheReport) {
  std::vector<benchmark::ObjectRecord> records{{"takeout", "TangleRoadmap", 3, 3, 0.0015, 0.0015, 30.0},
                                               {"takeout", "RRTConnect", 3, 0, 30.0, 0.0, 30.0}};
  const auto j = benchmark::objectJson(records);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[1]["planner"], "RRTConnect");
  EXPECT_EQ(j[1]["solved"], 0u);
  EXPECT_DOUBLE_EQ(j[1]["time_s"]["median"].get<double>(), 30.0) << "a failure counts as the whole limit";
  EXPECT_DOUBLE_EQ(j[0]["time_s"]["median_solved"].get<double>(), 0.0015);
  const auto table = benchmark::objectTable(records);
  EXPECT_NE(table.find("3/3"), std::string::npos) << table;
  EXPECT_NE(table.find("0/3"), std::string::npos) << table;
}
