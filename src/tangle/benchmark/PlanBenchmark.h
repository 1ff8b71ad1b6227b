#pragma once
/// \file
/// \brief The planning benchmark behind `tangle bench`: each problem planned N times with
///        seeds 1..N per strategy, every plan validated independently, summarised beside the
///        paper's Table I, written as JSON (docs/benchmark-format.md), CSV and an SVG plot.

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tangle/manipulation/ManipulationPlanner.h"

namespace tangle::benchmark {

/// \brief One planning run.
struct RunRecord {
  std::string problem;
  std::string scene;  ///< the scene's name (a changed scene, or the problem's own)
  std::string strategy;
  std::uint32_t seed = 0;
  bool success = false;  ///< the planner returned a plan
  bool valid = false;    ///< and the independent validator accepted it
  std::string status;    ///< the planner's status ("success", "timeout", ...: manipulation::toString)
  std::string reason;    ///< why not, when not
  double time_s = 0.0;   ///< planning, both levels
  double object_s = 0.0, following_s = 0.0, arm_planning_s = 0.0, validation_s = 0.0;
  std::size_t grasps = 0, grasp_switches = 0, backtracks = 0, arm_planner_calls = 0, ik_calls = 0;
  std::size_t threads = 1;  ///< threads that measured follows at once
  /// The valid plan's motion: how long it runs [s], how many segments stop at each waypoint,
  /// the largest joint velocity and acceleration as fractions of their limits (the validator's).
  double execution_s = 0.0;
  std::size_t stopping_segments = 0;
  double max_velocity_ratio = 0.0, max_acceleration_ratio = 0.0;
};

/// \brief Mean, standard deviation (sample), median, min and max.
struct Stats {
  double mean = 0.0, std = 0.0, median = 0.0, min = 0.0, max = 0.0;
};
/// \brief Stats of `values` (all zero when empty).
Stats statsOf(std::vector<double> values);

/// \brief The paper's Table I row of a problem, if it has one.
struct PaperRow {
  double time_mean_s = 0.0, time_std_s = 0.0, grasps = 0.0;
};
std::optional<PaperRow> paperRow(const std::string& problem);

/// \brief One problem and strategy over its runs. Times over every run (a failed run costs
///        what it cost), grasps and switches over the valid ones.
struct Summary {
  std::string problem, strategy;
  std::size_t runs = 0, successes = 0, valid = 0;
  Stats time_s;
  Stats grasps, grasp_switches;
  /// Of the valid runs: planning and the validator's check (the time to a validated plan), and
  /// the plan's motion (how long the robot takes to do it) [s].
  Stats validated_s, motion_s;
  double object_s = 0.0, following_s = 0.0, arm_planning_s = 0.0, validation_s = 0.0;  ///< means
  double arm_planner_calls = 0.0, ik_calls = 0.0, backtracks = 0.0;                    ///< means
};

/// \brief Summaries per (problem, strategy), in the order they first appear.
std::vector<Summary> summarize(const std::vector<RunRecord>& runs);

/// \brief The machine and build a benchmark ran on.
struct Machine {
  std::string cpu;
  unsigned cores = 0;
  std::string build_type;
  std::string date;  ///< UTC, ISO 8601
  std::string version;
};
Machine thisMachine();

/// \brief One run: plan `problem` with `strategy` and `seed`, validate the plan.
RunRecord runOnce(const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
                  const manipulation::GraspSet& grasps, std::shared_ptr<const object_planning::Roadmap> roadmap,
                  manipulation::Strategy strategy, std::uint32_t seed, const manipulation::ManipulationSettings& base);

/// \brief One run as the report's "runs" entry (docs/benchmark-format.md), and back
///        (nlohmann::json::exception when a field is missing or of the wrong type).
nlohmann::json runJson(const RunRecord& run);
RunRecord runFromJson(const nlohmann::json& run);

/// \brief The report as JSON: {"machine": {...}, "results": [summary...], "runs": [run...]}.
nlohmann::json toJson(const Machine& machine, const std::vector<Summary>& summaries,
                      const std::vector<RunRecord>& runs);
/// \brief One line per run, with a header.
std::string toCsv(const std::vector<RunRecord>& runs);
/// \brief The table shaped like the paper's Table I, ours beside the paper's, with the ratio.
std::string table(const Machine& machine, const std::vector<Summary>& summaries);
/// \brief Box plots of planning time (log scale) per problem and strategy, grasps beside.
std::string svgPlot(const Machine& machine, const std::vector<RunRecord>& runs, const std::vector<Summary>& summaries);

/// \brief The object level of one problem for one planner (`tangle bench object`, or
///        `tangle bench --object-runs N`): the stored roadmap or an OMPL planner from scratch.
struct ObjectRecord {
  std::string problem, planner;
  std::size_t runs = 0, solved = 0;
  double median_s = 0.0;         ///< a failure counts as the whole time limit
  double median_solved_s = 0.0;  ///< over solved runs (0 when none)
  double time_limit_s = 0.0;
};

/// \brief The records as the report's "object_results" array (docs/benchmark-format.md).
nlohmann::json objectJson(const std::vector<ObjectRecord>& records);
/// \brief The records as a table: one line per problem, one column per planner.
std::string objectTable(const std::vector<ObjectRecord>& records);

}  // namespace tangle::benchmark
