// `tangle bench replan`: for each problem and seed, plan it, let an obstacle appear ahead of
// the object at half the plan's time, replan the rest from the state reached there, and
// validate the stitched plan in the changed scene.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tangle/manipulation/Replan.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/AtomicFile.h"

namespace tangle::app {

namespace {

struct ReplanBenchOptions {
  std::vector<std::string> problems;
  std::size_t runs = 5;
  double radius = 0.01;
  std::string json;
  bool verbose = false;
  RobotChoice robot;
  TimingChoice timing;
  std::size_t threads = 0;
  double grow_time = object_planning::QuerySettings{}.grow_time;
  double time_limit = 0.0;  // for the rest; 0: the problem's
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

void benchReplan(const ReplanBenchOptions& o) {
  std::vector<std::string> names = o.problems;
  if (names.empty())
    for (const auto& f : bundledProblemFiles()) names.push_back(f.string());
  std::printf(
      "tangle bench replan: %zu problems x %zu seeds: plan, a %.0f mm sphere appears ahead of the object at half time, "
      "replan the rest from there, validate the stitched plan in the changed scene\n\n",
      names.size(), o.runs, 2e3 * o.radius);
  std::printf(
      "| problem | seed | cut at [s] | held by | replanned | replan time [s] | rest [s of motion] | note "
      "|\n|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  nlohmann::json rows = nlohmann::json::array();
  std::size_t total = 0, valid = 0;
  std::vector<double> times;
  for (const auto& name : names) {
    const auto problem = scene::loadProblem(resolveProblem(name));
    const auto files = o.robot.filesFor(problem);
    const auto model = robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
    const auto grasps = manipulation::loadGraspSetFor(*problem.scene);
    auto roadmap = roadmapFor(*problem.scene);
    for (std::uint32_t seed = 1; seed <= o.runs; ++seed) {
      ++total;
      manipulation::ManipulationSettings settings;
      settings.seed = seed;
      settings.search.time_limit = problem.time_limit;
      settings.timing = o.timing.settings();
      settings.threads = o.threads;
      settings.query.grow_time = o.grow_time;
      nlohmann::json row = {{"problem", problem.name}, {"seed", seed}};
      auto finish = [&](const std::string& note, bool ok) {
        row["valid"] = ok;
        row["note"] = note;
        std::printf("| %s | %u | %s | %s | %s | %s | %s | %s |\n", problem.name.c_str(), seed,
                    row.contains("cut_s") ? std::to_string(row["cut_s"].get<double>()).substr(0, 6).c_str() : "-",
                    row.value("held_by", std::string("-")).c_str(), ok ? "valid" : "no",
                    row.contains("replan_s") ? std::to_string(row["replan_s"].get<double>()).substr(0, 5).c_str() : "-",
                    row.contains("rest_s") ? std::to_string(row["rest_s"].get<double>()).substr(0, 5).c_str() : "-",
                    note.substr(0, 160).c_str());
        std::fflush(stdout);
        rows.push_back(row);
      };
      const auto first = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
      if (!first.success()) {
        finish(std::string("no first plan: ") + first.reason, false);
        continue;
      }
      const double at = 0.5 * first.plan.duration();
      const auto changed = manipulation::sceneWithObstacleAhead(first.plan, at, problem, model, o.radius);
      if (!changed) {
        finish("no place for an obstacle ahead that the plan meets only after half time", false);
        continue;
      }
      const auto& sphere = (*changed)->obstacles.back().pose.translation();
      row["obstacle"] = {sphere.x(), sphere.y(), sphere.z()};
      scene::Problem in_changed = problem;
      in_changed.scene = *changed;
      if (o.time_limit > 0) in_changed.time_limit = settings.search.time_limit = o.time_limit;
      const auto progress = [&](const std::string& m) {
        if (o.verbose) std::fprintf(stderr, "  %s\n", m.c_str());
      };
      const auto r = manipulation::replanFrom(first.plan, at, in_changed, model, grasps, roadmap, settings, progress);
      row["cut_s"] = r.cut_time;
      row["held_by"] = r.hold ? r.hold->arm : std::string("nobody");
      row["replan_s"] = r.planning_time_s;
      row["status"] = manipulation::toString(r.status);
      if (r.success()) {
        row["rest_s"] = r.rest.duration();
        row["stitched_s"] = r.stitched.duration();
        row["object_paths"] = r.rest.stats.object_paths;
        ++valid;
        times.push_back(r.planning_time_s);
      }
      finish(r.success() ? "" : r.reason, r.success());
    }
  }
  std::printf("\n%zu of %zu replanned and validated; replanning time median %.2f s (min %.2f, max %.2f)\n", valid,
              total, median(times), times.empty() ? 0.0 : *std::min_element(times.begin(), times.end()),
              times.empty() ? 0.0 : *std::max_element(times.begin(), times.end()));
  if (!o.json.empty())
    util::writeFileAtomically(o.json,
                              nlohmann::json{{"runs", rows}, {"valid", valid}, {"total", total}}.dump(1) + "\n");
}

}  // namespace

void addReplanBench(CLI::App* bench) {
  static ReplanBenchOptions o;
  auto* cmd = bench->add_subcommand(
      "replan",
      "Plan, let an obstacle appear ahead of the object at half time, replan the rest from there, "
      "validate the stitched plan in the changed scene (seeds 1..N)");
  cmd->add_option("PROBLEM", o.problems, "problems (default: every bundled one)");
  cmd->add_option("--runs", o.runs, "seeds 1..N")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000}));
  cmd->add_option("--radius", o.radius, "the sphere's radius [m]")->capture_default_str()->check(finiteIn(0.001, 0.1));
  cmd->add_option("--json", o.json, "write every run as JSON");
  cmd->add_flag("-v,--verbose", o.verbose, "the replanning's progress lines");
  o.robot.addOptions(cmd);
  o.timing.addOptions(cmd);
  addThreadsOption(cmd, o.threads);
  addGrowTimeOption(cmd, o.grow_time);
  cmd->add_option("--time-limit", o.time_limit, "seconds for each rest (default: the problem's)")
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  cmd->callback([] { benchReplan(o); });
}

}  // namespace tangle::app
