// `tangle bench object`: the stored roadmap against OMPL's single-query planners from scratch.
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "auto_build.h"
#include "commands.h"
#include "tangle/benchmark/PlanBenchmark.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/AtomicFile.h"

namespace tangle::app {
namespace op = object_planning;
namespace {

struct ObjectBenchOptions {
  std::vector<std::string> problems;
  std::vector<std::string> planners{"roadmap", "rrtconnect", "kpiece1", "bitrrt", "prm", "lazyprm", "bitstar"};
  int runs = 10;
  double time_limit = 30.0;
  std::string log = "object_benchmark.log", json;
  unsigned seed = 1;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Runs OMPL's benchmark per problem (our roadmap wrapped as an OMPL planner beside OMPL's
// planners from scratch) and writes one OMPL log per problem (OMPL writes one experiment a
// file); the statistics script takes them all: ompl_benchmark_statistics LOG... -d results.db
std::vector<benchmark::ObjectRecord> runObjectBenchmark(const ObjectBenchOptions& o, std::vector<std::string>& logs) {
  std::vector<std::string> problems = o.problems;
  if (problems.empty())
    for (const auto& p : bundledProblemFiles()) problems.push_back(p.string());
  std::vector<benchmark::ObjectRecord> rows;
  for (const auto& file : problems) {
    const auto problem = scene::loadProblem(resolveProblem(file));
    op::ObjectSpace space(*problem.scene, op::Obstacles::All);
    const geometry::Pose to_frame = space.frame().inverse(Eigen::Isometry);
    ompl::geometric::SimpleSetup ss(space.spaceInformation());
    ompl::base::ScopedState<> start(space.spaceInformation()), goal(space.spaceInformation());
    space.toState(to_frame * problem.start, start.get());
    space.toState(to_frame * problem.goal, goal.get());
    ss.setStartAndGoalStates(start, goal);
    ompl::tools::Benchmark benchmark(ss, problem.name);
    std::shared_ptr<const op::Roadmap> roadmap;
    for (const auto& name : o.planners) {
      if (name == "roadmap") {
        if (!roadmap) roadmap = roadmapFor(*problem.scene);
        benchmark.addPlanner(op::makeRoadmapPlanner(space, roadmap, *problem.scene));
      } else {
        benchmark.addPlanner(op::makePlanner(name, space.spaceInformation()));
      }
    }
    ompl::tools::Benchmark::Request request(o.time_limit, 4096.0, static_cast<unsigned>(o.runs), 0.5, true, false,
                                            false);
    std::fprintf(stderr, "== object level, %s: %zu planners x %d runs, %.0f s limit ==\n", problem.name.c_str(),
                 o.planners.size(), o.runs, o.time_limit);
    benchmark.benchmark(request);
    std::string log = o.log;
    const auto dot = log.rfind('.');
    log = (dot == std::string::npos ? log : log.substr(0, dot)) + "_" + problem.name + ".log";
    benchmark.saveResultsToFile(log.c_str());
    logs.push_back(log);
    for (const auto& planner : benchmark.getRecordedExperimentData().planners) {
      std::string name = planner.name;
      if (name.rfind("geometric_", 0) == 0) name = name.substr(10);
      benchmark::ObjectRecord row{problem.name, name};
      row.time_limit_s = o.time_limit;
      std::vector<double> all, solved;
      for (const auto& run : planner.runs) {
        const bool ok = run.count("solved BOOLEAN") && run.at("solved BOOLEAN") == "1" &&
                        run.count("approximate solution BOOLEAN") && run.at("approximate solution BOOLEAN") == "0";
        const double t = std::stod(run.at("time REAL"));
        ++row.runs;
        row.solved += ok;
        all.push_back(ok ? t : o.time_limit);  // a failure counts as the whole limit
        if (ok) solved.push_back(t);
      }
      row.median_s = median(all);
      row.median_solved_s = median(solved);
      rows.push_back(row);
    }
  }
  return rows;
}

std::string logList(const std::vector<std::string>& logs) {
  std::string names;
  for (const auto& l : logs) names += " " + l;
  return names;
}

void benchObject(const ObjectBenchOptions& o) {
  ompl::RNG::setSeed(o.seed);
  std::vector<std::string> logs;
  const auto rows = runObjectBenchmark(o, logs);
  std::printf("\nObject level: stored roadmap vs OMPL single-query planners from scratch (%d runs, %.0f s limit)\n",
              o.runs, o.time_limit);
  std::printf("%-14s %-16s %8s %14s %18s\n", "problem", "planner", "solved", "median time", "median if solved");
  for (const auto& r : rows)
    std::printf("%-14s %-16s %4zu/%-3zu %12.4f s %16.4f s\n", r.problem.c_str(), r.planner.c_str(), r.solved, r.runs,
                r.median_s, r.median_solved_s);
  std::printf(
      "(median time counts a failure as the full limit; OMPL logs:%s; read them with ompl_benchmark_statistics)\n",
      logList(logs).c_str());
  if (!o.json.empty()) {
    nlohmann::json j = {{"format", "tangle-bench"},
                        {"version", 1},
                        {"machine", benchmark::toJson(benchmark::thisMachine(), {}, {})["machine"]},
                        {"results", nlohmann::json::array()},
                        {"runs", nlohmann::json::array()},
                        {"object_results", benchmark::objectJson(rows)}};
    util::writeFileAtomically(o.json, j.dump(1) + "\n");
  }
}

struct RoadmapBenchOptions {
  int seeds = 50;
  std::string only_class;
};

// Success of the stored roadmap over many seeds, in each class's scene and the changed scenes
// its manifest lists; each path re-checked by the independent object-path check.
void benchRoadmap(const RoadmapBenchOptions& o) {
  std::printf("%-12s %-26s %-20s %9s %9s %12s %12s\n", "class", "scene", "problem", "success", "verified", "median ms",
              "max ms");
  int all = 0, all_ok = 0;
  for (const auto& c : problemClasses()) {
    if (!o.only_class.empty() && c.name != o.only_class) continue;
    std::vector<std::filesystem::path> scenes{std::filesystem::path()};
    scenes.insert(scenes.end(), c.changed_scenes.begin(), c.changed_scenes.end());
    // One roadmap per scene file: a changed fixture is revalidated (and said) once per scene.
    std::map<std::filesystem::path, std::shared_ptr<const op::Roadmap>> fitted;
    for (const auto& scene_file : scenes) {
      for (const auto& entry : c.problems) {
        const std::string label = scene_file.empty() ? c.scene_file.filename().string()
                                                     : std::filesystem::relative(scene_file, c.folder).string();
        scene::Problem problem;
        try {
          problem = scene::loadProblem(entry.file, scene_file);
        } catch (const scene::SceneError& e) {  // the problem does not hold in this scene: a failed row
          std::printf("%-12s %-26s %-20s %5d/%-3d not posed here: %s\n", c.name.c_str(), label.c_str(),
                      entry.name.c_str(), 0, o.seeds, e.message().c_str());
          all += o.seeds;
          continue;
        }
        auto& roadmap = fitted[problem.scene->file];
        if (!roadmap) roadmap = roadmapFor(*problem.scene);
        op::RoadmapQuery query(roadmap, *problem.scene);
        const geometry::Pose frame = query.fullSpace().frame(), to_frame = frame.inverse(Eigen::Isometry);
        int ok = 0, verified = 0;
        std::vector<double> times;
        for (int seed = 1; seed <= o.seeds; ++seed) {
          query.forget();
          op::QuerySettings settings;
          settings.seed = static_cast<std::uint32_t>(seed);
          const auto r = query.query(op::stopsIn(to_frame, problem), settings);
          times.push_back(r.time_s * 1e3);
          if (!r.success()) continue;
          ++ok;
          std::vector<geometry::Pose> world;
          for (const auto& p : r.waypoints) world.push_back(frame * p);
          verified += op::checkObjectPath(*problem.scene, world).valid;
        }
        all += o.seeds;
        all_ok += verified;
        std::printf("%-12s %-26s %-20s %5d/%-3d %5d/%-3d %12.2f %12.2f\n", c.name.c_str(), label.c_str(),
                    entry.name.c_str(), ok, o.seeds, verified, o.seeds, median(times),
                    *std::max_element(times.begin(), times.end()));
        std::fflush(stdout);
      }
    }
  }
  std::printf("%d of %d queries solved with a path that passes the independent check\n", all_ok, all);
  if (all_ok != all || all == 0) setExitCode(1);
}

struct BuildBenchOptions {
  int runs = 5;
  int first_seed = 1;
  std::string scene, json;
  op::AutoBuildSettings build;
  std::vector<std::string> sets;
};

// The automatic builder from empty, seeds 1..N: how long until one component serves every
// problem, and whether the built roadmap then answers each problem in the whole scene (the
// builder checks against the fixtures only) with a path that passes the independent check.
void benchBuild(BuildBenchOptions& o) {
  applySettings(op::autoBuildSettingsTable(), o.build, o.sets);
  std::string scene_file = o.scene;
  if (scene_file.empty()) {
    if (problemClasses().empty())
      throw scene::SceneError("--scene", 0, "", "no scene given and no bundled problem class found");
    scene_file = problemClasses().front().scene_file.string();
  }
  const auto problem_files = problemsOfScene(scene_file, "a class folder with a manifest.yaml");
  const int last_seed = o.first_seed + o.runs - 1;
  std::printf("automatic builder (%s samplers), %d runs (seeds %d..%d), at most %.0f s each\n",
              op::choosePassageSampling(*scene::loadScene(scene_file), o.build).name.c_str(), o.runs, o.first_seed,
              last_seed, o.build.time_limit);
  std::printf("%5s %8s %9s %9s %9s %10s %9s %11s\n", "seed", "served", "time s", "vertices", "edges", "largest",
              "queries", "median ms");
  std::vector<double> times;
  int served = 0, answered_all = 0;
  nlohmann::json rows = nlohmann::json::array();
  for (int seed = o.first_seed; seed <= last_seed; ++seed) {
    auto settings = o.build;
    settings.seed = static_cast<std::uint32_t>(seed);
    const auto built = runAutoBuild(scene_file, {}, settings, true);
    times.push_back(built.report.time_s);
    served += built.report.served;
    int answered = 0;
    std::vector<double> query_ms;
    if (built.report.served) {
      auto roadmap = std::make_shared<const op::Roadmap>(built.roadmap);
      for (const auto& file : problem_files) {
        const auto problem = scene::loadProblem(file, built.scene->file);
        const char* name = problem.name.c_str();
        op::RoadmapQuery query(roadmap, *problem.scene);
        const geometry::Pose frame = query.fullSpace().frame(), to_frame = frame.inverse(Eigen::Isometry);
        const auto r = query.query(op::stopsIn(to_frame, problem));
        query_ms.push_back(r.time_s * 1e3);
        if (!r.success()) {
          std::fprintf(stderr, "seed %d, %s: no path (%s): %s\n", seed, name, op::toString(r.status), r.reason.c_str());
          continue;
        }
        std::vector<geometry::Pose> world;
        for (const auto& w : r.waypoints) world.push_back(frame * w);
        const auto check = op::checkObjectPath(*problem.scene, world);
        if (!check.valid)
          std::fprintf(stderr, "seed %d, %s: the path fails the independent check: %s\n", seed, name,
                       check.reason.c_str());
        answered += check.valid;
      }
    }
    answered_all += answered == static_cast<int>(problem_files.size());
    const auto sizes = built.roadmap.componentSizes();
    std::printf("%5d %8s %9.1f %9zu %9zu %10zu %7d/%zu %11.2f\n", seed, built.report.served ? "yes" : "NO",
                built.report.time_s, built.report.vertices, built.report.edges, sizes.empty() ? 0 : sizes.front(),
                answered, problem_files.size(), median(query_ms));
    std::fflush(stdout);
    rows.push_back({{"seed", seed},
                    {"served", built.report.served},
                    {"time_s", built.report.time_s},
                    {"vertices", built.report.vertices},
                    {"edges", built.report.edges},
                    {"largest_component", sizes.empty() ? 0 : sizes.front()},
                    {"components", sizes.size()},
                    {"unserved", built.report.unserved},
                    {"queries_answered", answered},
                    {"query_median_ms", median(query_ms)}});
  }
  std::printf(
      "served %d of %d within %.0f s; median time %.1f s (an unserved run counts as the limit); "
      "%d of %d roadmaps answered all %zu problems with checked paths\n",
      served, o.runs, o.build.time_limit, median(times), answered_all, o.runs, problem_files.size());
  if (!o.json.empty())
    util::writeFileAtomically(
        o.json, nlohmann::json{{"format", "tangle-build-benchmark"},
                               {"version", 1},
                               {"sampling", op::choosePassageSampling(*scene::loadScene(scene_file), o.build).name},
                               {"time_limit_s", o.build.time_limit},
                               {"runs", rows}}
                        .dump(1) +
                    "\n");
  if (answered_all != o.runs) setExitCode(1);
}

struct PlanBenchOptions {
  std::vector<std::string> problems;
  std::size_t runs = 20;
  std::string strategy = "both", json, csv, plot;
  double time_limit = 0.0;
  bool quiet = false;
  int object_runs = 0;  // > 0: the object level joins the report
  double object_time = 30.0;
  RobotChoice robot;
  PlacementChoice placement;
  TimingChoice timing;
  std::size_t threads = 0;
  double grow_time = op::QuerySettings{}.grow_time;
  std::vector<std::string> sets;
};

void benchPlan(const PlanBenchOptions& o) {
  std::vector<manipulation::Strategy> strategies;
  if (o.strategy == "both")
    strategies = {manipulation::Strategy::Lazy, manipulation::Strategy::Paper};
  else if (const auto s = manipulation::strategyFromString(o.strategy))
    strategies = {*s};
  else
    throw std::runtime_error("--strategy: expected lazy, paper or both, got '" + o.strategy + "'");
  if (o.runs == 0) throw std::runtime_error("--runs: at least 1");
  std::vector<std::string> names = o.problems;
  if (names.empty())
    for (const auto& f : bundledProblemFiles()) names.push_back(f.string());
  std::vector<scene::Problem> problems;
  for (const auto& n : names) {
    problems.push_back(scene::loadProblem(resolveProblem(n)));
    if (o.time_limit > 0) problems.back().time_limit = o.time_limit;
  }
  manipulation::ManipulationSettings settings;
  if (o.time_limit > 0) settings.search.time_limit = o.time_limit;
  settings.placement = o.placement.settings();
  settings.timing = o.timing.settings();
  settings.threads = o.threads;
  settings.query.grow_time = o.grow_time;
  applySettings(manipulation::manipulationSettingsTable(), settings, o.sets);
  {  // the reports never replace what the runs read
    std::vector<std::filesystem::path> inputs;
    for (const auto& p : problems) {
      const auto more = sceneInputs(*p.scene);
      const auto robot = o.robot.filesFor(p);
      inputs.insert(inputs.end(), more.begin(), more.end());
      inputs.insert(inputs.end(), {p.file, p.scene->roadmap_file, robot.urdf, robot.srdf, robot.joint_limits});
    }
    for (const auto& [flag, file] : {std::pair{"--json", o.json}, {"--csv", o.csv}, {"--plot", o.plot}})
      if (!file.empty()) refuseInput(file, flag, inputs);
  }
  const auto machine = benchmark::thisMachine();
  std::printf("tangle bench: %zu problem%s x %zu run%s (seeds 1..%zu) x %zu strateg%s; every plan validated\n",
              problems.size(), problems.size() == 1 ? "" : "s", o.runs, o.runs == 1 ? "" : "s", o.runs,
              strategies.size(), strategies.size() == 1 ? "y" : "ies");
  std::printf("machine: %s, %u cores; build %s\n\n", machine.cpu.c_str(), machine.cores, machine.build_type.c_str());
  std::fflush(stdout);
  std::vector<benchmark::RunRecord> runs;
  const std::size_t total = problems.size() * strategies.size() * o.runs;
  for (const auto& p : problems) {
    const auto robot_files = o.robot.filesFor(p);
    const auto model = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits);
    const auto grasps = manipulation::loadGraspSetFor(*p.scene);
    auto roadmap = roadmapFor(*p.scene);
    for (auto strategy : strategies)
      for (std::uint32_t seed = 1; seed <= o.runs; ++seed) {
        runs.push_back(benchmark::runOnce(p, model, grasps, roadmap, strategy, seed, settings));
        const auto& r = runs.back();
        if (!o.quiet) {
          const std::size_t done = runs.size(), width = 30, filled = done * width / total;
          std::fprintf(stderr, "\r[%s%s] %3zu/%zu %-14s %-5s seed %-3u %6.2f s %s%s", std::string(filled, '#').c_str(),
                       std::string(width - filled, '.').c_str(), done, total, p.name.c_str(),
                       manipulation::toString(strategy), seed, r.time_s, r.valid ? "valid" : "FAILED",
                       done == total ? "\n" : "");
          if (!r.valid) std::fprintf(stderr, "\n  %s seed %u: %s\n", p.name.c_str(), seed, r.reason.c_str());
        }
      }
  }
  const auto summaries = benchmark::summarize(runs);
  std::printf("%s", benchmark::table(machine, summaries).c_str());
  // The object level in the same report: the stored roadmap against OMPL from scratch.
  std::vector<benchmark::ObjectRecord> object_rows;
  std::vector<std::string> logs;
  if (o.object_runs > 0) {
    ObjectBenchOptions ob;
    ob.problems = names;
    ob.runs = o.object_runs;
    ob.time_limit = o.object_time;
    object_rows = runObjectBenchmark(ob, logs);
    std::printf("\n%s(%d runs a planner, %.0f s limit; OMPL logs:%s)\n", benchmark::objectTable(object_rows).c_str(),
                o.object_runs, o.object_time, logList(logs).c_str());
  }
  if (strategies.size() == 2) {
    std::printf("\nlazy against paper, median planning time, same runs:\n");
    for (const auto& p : problems) {
      const benchmark::Summary *lazy = nullptr, *paper = nullptr;
      for (const auto& s : summaries)
        if (s.problem == p.name) (s.strategy == "lazy" ? lazy : paper) = &s;
      if (lazy && paper && lazy->time_s.median > 0)
        std::printf("  %-14s lazy %.2f s, paper %.2f s: lazy %.1fx faster; arm planning calls %.0f vs %.0f\n",
                    p.name.c_str(), lazy->time_s.median, paper->time_s.median,
                    paper->time_s.median / lazy->time_s.median, lazy->arm_planner_calls, paper->arm_planner_calls);
    }
  }
  if (!o.json.empty()) {
    auto j = benchmark::toJson(machine, summaries, runs);
    if (!object_rows.empty()) j["object_results"] = benchmark::objectJson(object_rows);
    util::writeFileAtomically(o.json, j.dump(1) + "\n");
  }
  if (!o.csv.empty()) util::writeFileAtomically(o.csv, benchmark::toCsv(runs));
  if (!o.plot.empty()) util::writeFileAtomically(o.plot, benchmark::svgPlot(machine, runs, summaries));
  std::size_t valid = 0;
  for (const auto& r : runs) valid += r.valid;
  std::printf("\n%zu of %zu runs planned and validated\n", valid, runs.size());
  if (valid != runs.size()) setExitCode(1);
}

struct SceneBenchOptions {
  std::vector<std::string> scenes;  // changed scene files; default: every class's manifest list
  std::vector<std::string> problems;
  std::size_t runs = 5;
  std::string strategy = "lazy", json, csv, before;
  double time_limit = 0.0;
  unsigned jobs = 1;
  std::size_t threads = 0;  // 0: the cores shared among the jobs
  bool quiet = false;
  RobotChoice robot;
  PlacementChoice placement;
};

struct SceneTask {
  scene::Problem problem;
  std::string scene_label;
  manipulation::Strategy strategy;
  std::uint32_t seed;
};

benchmark::RunRecord failedRecord(const SceneTask& t, std::string status, std::string reason) {
  benchmark::RunRecord r;
  r.problem = t.problem.name;
  r.scene = t.scene_label;
  r.strategy = manipulation::toString(t.strategy);
  r.seed = t.seed;
  r.status = std::move(status);
  r.reason = std::move(reason);
  return r;
}

// Runs every task, `jobs` at a time, each in a child process of its own (the planner is
// single-threaded and its state is per call, so separate processes are the simple way to use
// every core); a child sends its record back as one JSON line. Records come back in task order.
std::vector<benchmark::RunRecord> runTasks(const std::vector<SceneTask>& tasks, unsigned jobs,
                                           const manipulation::ManipulationSettings& settings, const RobotChoice& robot,
                                           bool quiet) {
  std::vector<benchmark::RunRecord> records(tasks.size());
  std::map<std::string, std::shared_ptr<const robot::RobotModel>> models;
  std::map<std::string, std::shared_ptr<const op::Roadmap>> roadmaps;
  auto runOne = [&](const SceneTask& t) {
    const auto files = robot.filesFor(t.problem);
    auto& model = models[files.urdf.string() + "|" + files.srdf.string()];
    if (!model) model = robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
    // One per scene and file: a scene whose fixtures changed gets a copy revalidated for it.
    auto& roadmap = roadmaps[t.problem.scene->file.string() + "|" + t.problem.scene->roadmap_file.string()];
    if (!roadmap) roadmap = op::loadRoadmapFor(t.problem.scene->roadmap_file, *t.problem.scene).roadmap;
    try {
      auto r = benchmark::runOnce(t.problem, model, manipulation::loadGraspSetFor(*t.problem.scene), roadmap,
                                  t.strategy, t.seed, settings);
      r.scene = t.scene_label;
      return r;
    } catch (const std::exception& e) {
      return failedRecord(t, "error", std::string("error: ") + e.what());
    }
  };
  std::size_t done = 0;
  auto report = [&](std::size_t i) {
    ++done;
    if (quiet) return;
    const auto& r = records[i];
    std::fprintf(stderr, "%4zu/%zu %-24s %-14s seed %-3u %7.2f s  %s\n", done, tasks.size(), r.scene.c_str(),
                 r.problem.c_str(), r.seed, r.time_s, r.valid ? "valid" : r.reason.substr(0, 160).c_str());
  };
  if (jobs <= 1) {
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      records[i] = runOne(tasks[i]);
      report(i);
    }
    return records;
  }
  struct Child {
    pid_t pid;
    int fd;
    std::size_t task;
    std::string out;
  };
  std::vector<Child> running;
  std::size_t next = 0;
  std::fflush(stdout);
  std::fflush(stderr);
  while (next < tasks.size() || !running.empty()) {
    while (next < tasks.size() && running.size() < jobs) {
      int fds[2];
      if (pipe(fds) != 0) throw std::runtime_error("bench scenes: pipe failed");
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("bench scenes: fork failed");
      if (pid == 0) {
        close(fds[0]);
        const std::string line = benchmark::runJson(runOne(tasks[next])).dump() + "\n";
        std::size_t off = 0;
        while (off < line.size()) {
          const ssize_t n = write(fds[1], line.data() + off, line.size() - off);
          if (n <= 0) _exit(3);
          off += static_cast<std::size_t>(n);
        }
        _exit(0);
      }
      close(fds[1]);
      running.push_back({pid, fds[0], next++, {}});
    }
    std::vector<pollfd> polls;
    for (const auto& c : running) polls.push_back({c.fd, POLLIN, 0});
    if (poll(polls.data(), polls.size(), -1) < 0 && errno != EINTR)
      throw std::runtime_error("bench scenes: poll failed");
    for (std::size_t k = running.size(); k-- > 0;) {
      if (!(polls[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      auto& c = running[k];
      char buf[4096];
      const ssize_t n = read(c.fd, buf, sizeof buf);
      if (n > 0) {
        c.out.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      close(c.fd);
      int status = 0;
      waitpid(c.pid, &status, 0);
      auto& r = records[c.task];
      try {
        r = benchmark::runFromJson(nlohmann::json::parse(c.out));
      } catch (const std::exception&) {
        r = failedRecord(tasks[c.task], "error",
                         "error: the run's process ended without a record (status " + std::to_string(status) + ")");
      }
      report(c.task);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  return records;
}

// "valid/runs median" per (scene, problem); failures' answers timed separately.
void benchScenes(const SceneBenchOptions& o) {
  const auto strategy = manipulation::strategyFromString(o.strategy);
  if (!strategy) throw scene::SceneError("--strategy", 0, "", "expected lazy or paper, got '" + o.strategy + "'");
  if (o.jobs == 0 || o.jobs > 64) throw scene::SceneError("--jobs", 0, "", "expected 1 to 64");
  // (scene file, label) pairs and the problems planned in each
  struct SceneEntry {
    std::filesystem::path file;
    std::string label;
    std::vector<std::filesystem::path> problems;
  };
  std::vector<SceneEntry> scenes;
  if (!o.scenes.empty()) {
    std::vector<std::filesystem::path> chosen;
    for (const auto& p : o.problems) chosen.push_back(resolveProblem(p));
    for (const auto& s : o.scenes) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(s, ec)) throw scene::SceneError("--scene", 0, "", "no such file: " + s);
      auto problems = chosen;
      if (problems.empty()) {  // a class's changed scene plans that class's problems
        const auto canonical = std::filesystem::weakly_canonical(s);
        for (const auto& c : problemClasses())
          for (const auto& cs : c.changed_scenes)
            if (std::filesystem::weakly_canonical(cs) == canonical)
              for (const auto& entry : c.problems) problems.push_back(entry.file);
        if (problems.empty()) problems = problemsOfScene(s, "--problem");
      }
      scenes.push_back({s, std::filesystem::path(s).stem().string(), problems});
    }
  } else {
    for (const auto& c : problemClasses())
      for (const auto& s : c.changed_scenes) {
        SceneEntry e{s, s.stem().string(), {}};
        for (const auto& entry : c.problems)
          if (o.problems.empty() || std::find(o.problems.begin(), o.problems.end(), entry.name) != o.problems.end())
            e.problems.push_back(entry.file);
        scenes.push_back(std::move(e));
      }
  }
  std::map<std::pair<std::string, std::string>, std::pair<int, int>> before;  // (scene, problem) -> valid, runs
  if (!o.before.empty()) {
    scene::requireInputFile(o.before);
    std::ifstream in(o.before);
    if (!in) throw scene::SceneError(o.before, 0, "", "--before: cannot read this file");
    try {
      const auto j = nlohmann::json::parse(in);
      for (const auto& r : j.at("runs")) {
        const auto rec = benchmark::runFromJson(r);
        auto& b = before[{rec.scene, rec.problem}];
        b.first += rec.valid;
        ++b.second;
      }
    } catch (const nlohmann::json::exception& e) {
      throw scene::SceneError(o.before, 0, "", std::string("--before: not a tangle bench report: ") + e.what());
    }
  }
  // Load everything first: a bad file is refused before any planning. A problem that does not
  // hold in a scene that loads (a pose of it in collision with an obstacle of that scene) is a
  // failed cell with the loader's reason, not the end of the benchmark.
  std::vector<SceneTask> tasks;
  std::vector<std::string> problem_names;
  std::vector<benchmark::RunRecord> unposed;
  for (const auto& s : scenes) {
    const auto loaded = scene::loadScene(s.file);  // a broken scene file is refused
    auto inputs = sceneInputs(*loaded);
    inputs.insert(inputs.end(), s.problems.begin(), s.problems.end());
    inputs.push_back(o.before);
    for (const auto& [flag, file] : {std::pair{"--json", o.json}, {"--csv", o.csv}})
      if (!file.empty()) refuseInput(file, flag, inputs);
    for (const auto& pf : s.problems) {
      scene::Problem problem;
      try {
        problem = scene::loadProblem(pf, s.file);
      } catch (const scene::SceneError& e) {
        problem.name = pf.stem().string();
        if (std::find(problem_names.begin(), problem_names.end(), problem.name) == problem_names.end())
          problem_names.push_back(problem.name);
        for (std::uint32_t seed = 1; seed <= o.runs; ++seed)
          unposed.push_back(
              failedRecord({problem, s.label, *strategy, seed}, "bad_input",
                           std::string("bad_input: the problem does not hold in this scene: ") + e.what()));
        std::fprintf(stderr, "%s in %s: %s\n", problem.name.c_str(), s.label.c_str(), e.what());
        continue;
      }
      if (o.time_limit > 0) problem.time_limit = o.time_limit;
      if (std::find(problem_names.begin(), problem_names.end(), problem.name) == problem_names.end())
        problem_names.push_back(problem.name);
      for (std::uint32_t seed = 1; seed <= o.runs; ++seed) tasks.push_back({problem, s.label, *strategy, seed});
    }
  }
  if (tasks.empty() && unposed.empty())
    throw scene::SceneError("--scene", 0, "", "no changed scenes to plan in (the manifests list none)");
  manipulation::ManipulationSettings settings;
  settings.search.time_limit = scene::kMaxTimeLimit;  // each problem's own limit governs
  settings.placement = o.placement.settings();
  settings.threads = o.threads > 0 ? o.threads : std::max<std::size_t>(1, std::thread::hardware_concurrency() / o.jobs);
  const auto machine = benchmark::thisMachine();
  std::printf("tangle bench scenes: %zu scenes, %zu runs (seeds 1..%zu, %s, %u at a time); every plan validated\n",
              scenes.size(), tasks.size(), o.runs, o.strategy.c_str(), o.jobs);
  std::printf("machine: %s, %u cores; build %s; tangle %s; %s\n\n", machine.cpu.c_str(), machine.cores,
              machine.build_type.c_str(), machine.version.c_str(), machine.date.c_str());
  std::fflush(stdout);
  auto runs = runTasks(tasks, o.jobs, settings, o.robot, o.quiet);
  runs.insert(runs.end(), unposed.begin(), unposed.end());

  std::printf("%-24s", "scene");
  for (const auto& p : problem_names) std::printf(" %-22s", p.c_str());
  std::printf("\n");
  std::size_t valid = 0, rejected = 0;
  std::vector<double> failure_times;
  std::size_t timeouts = 0;
  for (const auto& s : scenes) {
    std::printf("%-24s", s.label.c_str());
    for (const auto& p : problem_names) {
      int ok = 0, n = 0;
      std::vector<double> times;
      for (const auto& r : runs)
        if (r.scene == s.label && r.problem == p) {
          ++n;
          ok += r.valid;
          times.push_back(r.time_s);
        }
      char cell[64] = "-";
      if (n > 0) {
        std::snprintf(cell, sizeof cell, "%d/%d %.1fs", ok, n, median(times));
        if (const auto b = before.find({s.label, p}); b != before.end())
          std::snprintf(cell + std::strlen(cell), sizeof cell - std::strlen(cell), " (%d/%d)", b->second.first,
                        b->second.second);
      }
      std::printf(" %-22s", cell);
    }
    std::printf("\n");
  }
  for (const auto& r : runs) {
    valid += r.valid;
    rejected += r.success && !r.valid;
    if (!r.valid) {
      failure_times.push_back(r.time_s);
      timeouts += r.status == manipulation::toString(manipulation::ManipulationStatus::Timeout);
    }
  }
  std::size_t before_valid = 0, before_runs = 0;
  for (const auto& [key, b] : before) {
    before_valid += b.first;
    before_runs += b.second;
  }
  std::printf("\n%zu of %zu runs planned and validated (%.1f %%)", valid, runs.size(), 100.0 * valid / runs.size());
  if (before_runs)
    std::printf("; before: %zu of %zu (%.1f %%)", before_valid, before_runs, 100.0 * before_valid / before_runs);
  std::printf(
      "\n%zu failed: median %.2f s to the answer, %zu of them at the time limit; %zu plans the validator rejected\n",
      failure_times.size(), median(failure_times), timeouts, rejected);
  for (const auto& r : runs)
    if (!r.valid)
      std::printf("  %s %s seed %u (%.1f s): %s\n", r.scene.c_str(), r.problem.c_str(), r.seed, r.time_s,
                  r.reason.substr(0, 300).c_str());
  if (!o.json.empty())
    util::writeFileAtomically(o.json, benchmark::toJson(machine, benchmark::summarize(runs), runs).dump(1) + "\n");
  if (!o.csv.empty()) util::writeFileAtomically(o.csv, benchmark::toCsv(runs));
  if (rejected > 0) setExitCode(1);  // a reported success the validator rejects is a bug
}

}  // namespace

void addBenchCommands(CLI::App& app) {
  auto* bench = app.add_subcommand(
      "bench",
      "Plan each problem N times (seeds 1..N), validate every plan, compare with the paper's Table I; "
      "subcommands: the object level and roadmap queries");
  bench->require_subcommand(0, 1);
  static PlanBenchOptions pb;
  bench->add_option("PROBLEM", pb.problems, "problems (default: every bundled one, tangle problems)");
  bench->add_option("--runs", pb.runs, "runs per problem and strategy, seeds 1..N")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000}));
  bench->add_option("--strategy", pb.strategy, "lazy, paper or both")->capture_default_str();
  bench->add_option("--time-limit", pb.time_limit, "seconds per run (default: the problem's)")
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  pb.robot.addOptions(bench);
  pb.placement.addOptions(bench);
  pb.timing.addOptions(bench);
  addThreadsOption(bench, pb.threads);
  addGrowTimeOption(bench, pb.grow_time);
  bench->add_option("--json", pb.json, "write the report as JSON (docs/benchmark-format.md)");
  bench->add_option("--csv", pb.csv, "write one line per run");
  bench->add_option("--plot", pb.plot, "write an SVG plot (time box plots, grasps)");
  bench->add_flag("-q,--quiet", pb.quiet, "no progress bar");
  addSetOption(bench, pb.sets, manipulation::manipulationSettingsTable(), "plan");
  bench
      ->add_option("--object-runs", pb.object_runs,
                   "also run the object level (stored roadmap vs OMPL from scratch) this many times")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  bench->add_option("--object-time", pb.object_time, "time limit of an object-level run [s]")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  bench->callback([bench] {
    if (bench->get_subcommands().empty()) benchPlan(pb);
  });
  static ObjectBenchOptions o;
  auto* object =
      bench->add_subcommand("object", "Stored roadmap vs OMPL's planners from scratch on the object problems");
  object->add_option("PROBLEM", o.problems, "problem files or names (default: every bundled one)");
  object->add_option("--runs", o.runs, "runs per planner and problem")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  object->add_option("--time", o.time_limit, "time limit per run [s]")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  object->add_option("--planners", o.planners, "planners (roadmap = ours)")->capture_default_str();
  object->add_option("--log", o.log, "OMPL benchmark log file")->capture_default_str();
  object->add_option("--seed", o.seed, "OMPL's random seed")->capture_default_str();
  object->add_option("--json", o.json, "write the report as JSON (the tangle bench format, object_results only)");
  object->callback([] { benchObject(o); });

  static RoadmapBenchOptions r;
  auto* roadmap =
      bench->add_subcommand("roadmap", "Stored-roadmap queries over many seeds, in the bundled and changed scenes");
  roadmap->add_option("--seeds", r.seeds, "seeds per problem and scene")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  roadmap->add_option("--class", r.only_class, "only this problem class");
  roadmap->callback([] { benchRoadmap(r); });

  static SceneBenchOptions sc;
  auto* scenes = bench->add_subcommand(
      "scenes",
      "Plan the problems in changed scenes (the manifests' changed_scenes, or --scene), seeds 1..N, "
      "every plan validated: the table of scene x problem");
  scenes->add_option("--scene", sc.scenes, "changed scene files (default: every class manifest's changed_scenes)");
  scenes->add_option("--problem", sc.problems, "only these problems (names, or files with --scene)");
  scenes->add_option("--runs", sc.runs, "runs per scene and problem, seeds 1..N")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000}));
  scenes->add_option("--strategy", sc.strategy, "lazy or paper")->capture_default_str();
  scenes->add_option("--time-limit", sc.time_limit, "seconds per run (default: the problem's)")
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  scenes->add_option("--jobs", sc.jobs, "runs at a time, each in its own process")->capture_default_str();
  scenes
      ->add_option("--threads", sc.threads,
                   "threads of each run that measure follows at once (0: the cores shared among the jobs)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{0}, std::size_t{256}));
  scenes->add_option("--before", sc.before, "a report (--json) of an earlier run: its valid counts beside each cell");
  scenes->add_option("--json", sc.json, "write the report as JSON (docs/benchmark-format.md; runs carry their scene)");
  scenes->add_option("--csv", sc.csv, "write one line per run");
  scenes->add_flag("-q,--quiet", sc.quiet, "no progress lines");
  sc.robot.addOptions(scenes);
  sc.placement.addOptions(scenes);
  scenes->callback([] { benchScenes(sc); });

  static BuildBenchOptions b;
  auto* build = bench->add_subcommand(
      "build", "The automatic roadmap builder from empty, seeds 1..N: time until every problem is served");
  build->add_option("--runs", b.runs, "runs, seeds F..F+N-1")->capture_default_str()->check(CLI::Range(1, 100000));
  build->add_option("--first-seed", b.first_seed, "F: the first run's seed")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000000));
  build->add_option("--time", b.build.time_limit, "time limit per run [s]")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  build
      ->add_option("--sampling", b.build.sampling,
                   "samplers: auto (the plug-in the scene declares, sampling: {plugin: ...}, else the general ones) "
                   "or general")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "general"}));
  build->add_option(
      "--scene", b.scene,
      "scene file of a class folder (default: the first bundled class's); its manifest's problems are served");
  build->add_option("--json", b.json, "write one record per run as JSON");
  addSetOption(build, b.sets, op::autoBuildSettingsTable(), "build");
  build->callback([] { benchBuild(b); });
  addReplanBench(bench);
}

}  // namespace tangle::app
