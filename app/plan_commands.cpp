// `tangle plan` (level 2 on a problem, written as a plan file) and `tangle validate` (the
// independent validator on a plan file).
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/Replan.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/AtomicFile.h"
#include "tangle/validation/PlanValidator.h"
#include "tangle/viewer/ViewerData.h"

namespace tangle::app {

void PlacementChoice::addOptions(CLI::App* command) {
  command->add_flag("--place-robot", search,
                    "search where the robot stands (moved and turned on the floor) and its torso, for the arms to "
                    "reach the object path");
  command->add_option("--place-robot-shift", shift, "how far it may move, along x and along y [m]")
      ->capture_default_str()
      ->check(finiteIn(0, 5));
  command->add_option("--place-robot-turn", turn_deg, "how far it may turn, either way [deg]")
      ->capture_default_str()
      ->check(finiteIn(0, 180));
  command->add_option("--place-robot-joints", joints,
                      "joints no arm moves to search within their limits (default: all of them, a torso)");
}

void addThreadsOption(CLI::App* command, std::size_t& threads) {
  command
      ->add_option(
          "--threads", threads,
          "threads that measure the grasps' follows at once (0: one per core); the plan is the same for any number")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{0}, std::size_t{256}));
}

void addGrowTimeOption(CLI::App* command, double& seconds) {
  command
      ->add_option("--grow-time", seconds,
                   "seconds level 1 may grow the roadmap in this scene (the automatic builder) when its routes are "
                   "blocked or it "
                   "connects no start and goal (0: never; the roadmap file is not changed)")
      ->capture_default_str()
      ->check(finiteIn(0, scene::kMaxTimeLimit));
}

void TimingChoice::addOptions(CLI::App* command) {
  command
      ->add_option("--timing", timing,
                   "time_optimal (continuous velocities within the velocity and acceleration limits) or velocity_only "
                   "(each step at the "
                   "slowest joint's velocity limit, no accelerations)")
      ->capture_default_str()
      ->check(CLI::IsMember({"time_optimal", "velocity_only"}));
  command->add_option("--velocity-scale", velocity_scale, "fraction of every joint's velocity limit the timing uses")
      ->capture_default_str()
      ->check(finiteIn(0, 1, true));
  command
      ->add_option("--acceleration-scale", acceleration_scale,
                   "fraction of every joint's acceleration limit the timing uses")
      ->capture_default_str()
      ->check(finiteIn(0, 1, true));
}

trajectory::TimingSettings TimingChoice::settings() const {
  trajectory::TimingSettings s;
  s.timing = timing == "velocity_only" ? trajectory::Timing::VelocityOnly : trajectory::Timing::TimeOptimal;
  s.velocity_scale = velocity_scale;
  s.acceleration_scale = acceleration_scale;
  return s;
}

void PlacementChoice::check(const robot::RobotModel& model) const {
  try {
    (void)manipulation::placementJoints(model, settings());
  } catch (const std::invalid_argument& e) {
    throw scene::SceneError("--place-robot-joints", 0, "", e.what());
  }
}

manipulation::RobotPlacementSettings PlacementChoice::settings() const {
  manipulation::RobotPlacementSettings s;
  s.search = search;
  s.max_shift = shift;
  s.max_turn = turn_deg * M_PI / 180.0;
  s.joints = joints;
  return s;
}

namespace {

struct PlanOptions {
  std::string problem, output, scene, strategy = "lazy", trajectories, html;
  RobotChoice robot;
  PlacementChoice placement;
  TimingChoice timing;
  std::uint32_t seed = 1;
  std::size_t threads = 0;
  double time_limit = 0.0;
  double grow_time = object_planning::QuerySettings{}.grow_time;
  std::size_t put_downs = manipulation::PutDownSettings{}.max_paths;
  std::size_t more_grasps = manipulation::ManipulationSettings{}.more_grasps;
  bool quiet = false;
  bool explain = false;
  std::vector<std::string> sets;
};

struct ValidateOptions {
  std::string problem, plan, scene;
  RobotChoice robot;
  double resolution = 0.003;
  std::size_t threads = 0;
  bool json = false;
};

// Outputs are checked before any planning: none may be an input or another output, and each
// must be writable where it is named.
void checkOutputs(const std::vector<std::pair<std::string, std::filesystem::path>>& outputs,
                  const scene::Problem& problem, const std::vector<std::filesystem::path>& more_inputs = {}) {
  std::vector<std::filesystem::path> inputs = sceneInputs(*problem.scene);
  inputs.insert(inputs.end(), {problem.file, problem.scene->roadmap_file});
  if (problem.robot)
    inputs.insert(inputs.end(), {problem.robot->urdf, problem.robot->srdf, problem.robot->joint_limits});
  inputs.insert(inputs.end(), more_inputs.begin(), more_inputs.end());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, file] = outputs[i];
    for (const auto& in : inputs)
      if (sameFile(file, in))
        throw scene::SceneError(file, 0, flag, "would overwrite an input of the problem (" + in.string() + ")");
    for (std::size_t j = 0; j < i; ++j)
      if (sameFile(file, outputs[j].second))
        throw scene::SceneError(file, 0, flag, "is also the file of " + outputs[j].first);
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec)) throw scene::SceneError(file, 0, flag, "is a folder, not a file");
    const auto parent = std::filesystem::absolute(file).parent_path();
    if (!std::filesystem::is_directory(parent, ec))
      throw scene::SceneError(file, 0, flag, "no such folder: " + parent.string());
  }
}

void checkOutputs(const PlanOptions& o, const scene::Problem& problem, const scene::RobotFiles& robot) {
  std::vector<std::pair<std::string, std::filesystem::path>> outputs{{"-o", o.output}};
  if (!o.html.empty()) outputs.emplace_back("--html", o.html);
  checkOutputs(outputs, problem, {robot.urdf, robot.srdf, robot.joint_limits});
  if (!o.trajectories.empty()) {  // a folder, made when planned; never a file
    std::error_code ec;
    const std::filesystem::path folder(o.trajectories);
    if (std::filesystem::exists(folder, ec) && !std::filesystem::is_directory(folder, ec))
      throw scene::SceneError(folder, 0, "--trajectories", "is a file, not a folder");
    const auto parent = std::filesystem::absolute(folder).parent_path();
    if (!std::filesystem::is_directory(parent, ec))
      throw scene::SceneError(folder, 0, "--trajectories", "no such folder: " + parent.string());
  }
}

// What planning a problem needs besides the robot: the grasps and the stored roadmap of its
// scene, and the settings every command starts from.
struct PlanningInputs {
  manipulation::GraspSet grasps;
  std::shared_ptr<const object_planning::Roadmap> roadmap;
  manipulation::ManipulationSettings settings;
};
PlanningInputs planningInputs(const scene::Problem& problem, manipulation::Strategy strategy, std::uint32_t seed,
                              const TimingChoice& timing, std::size_t threads, double grow_time) {
  PlanningInputs in{manipulation::loadGraspSetFor(*problem.scene), roadmapFor(*problem.scene), {}};
  in.settings.search.strategy = strategy;
  in.settings.seed = seed;
  in.settings.search.time_limit = problem.time_limit;
  in.settings.timing = timing.settings();
  in.settings.threads = threads;
  in.settings.query.grow_time = grow_time;
  return in;
}

struct ReplanOptions {
  std::string problem, plan, scene, output, stitched, strategy = "lazy";
  RobotChoice robot;
  TimingChoice timing;
  double at = 0.0, time_limit = 0.0;
  double grow_time = object_planning::QuerySettings{}.grow_time;
  std::uint32_t seed = 1;
  std::size_t threads = 0;
  bool quiet = false;
  std::vector<std::string> sets;
};

void runReplan(const ReplanOptions& o) {
  const auto strategy = manipulation::strategyFromString(o.strategy);
  if (!strategy) throw scene::SceneError("--strategy", 0, "", "expected lazy or paper, got '" + o.strategy + "'");
  auto problem = scene::loadProblem(resolveProblem(o.problem), o.scene);
  std::vector<std::pair<std::string, std::filesystem::path>> outputs{{"-o", o.output}};
  if (!o.stitched.empty()) outputs.emplace_back("--stitched", o.stitched);
  const auto robot_files = o.robot.filesFor(problem);
  checkOutputs(outputs, problem, {o.plan, robot_files.urdf, robot_files.srdf, robot_files.joint_limits});
  if (o.time_limit > 0) problem.time_limit = o.time_limit;
  const auto old = plan::loadPlan(o.plan);
  const auto model = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits);
  robot::requireGrippingArms(*model, problem.rest_state);
  if (old.problem != problem.name)
    throw scene::SceneError(o.plan, 0, "problem",
                            "the plan is for problem '" + old.problem + "', not '" + problem.name + "'");
  if (!(o.at < old.duration()))
    throw scene::SceneError("--at", 0, "",
                            "the plan's motion ends at " + std::to_string(old.duration()) +
                                " s: nothing is left after " + std::to_string(o.at) + " s");
  auto [grasps, roadmap, settings] = planningInputs(problem, *strategy, o.seed, o.timing, o.threads, o.grow_time);
  applySettings(manipulation::manipulationSettingsTable(), settings, o.sets);
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const std::string& m) {
    if (!o.quiet)
      std::fprintf(stderr, "[%6.2f s] %s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), m.c_str());
  };
  const auto r = manipulation::replanFrom(old, o.at, problem, model, grasps, roadmap, settings, progress);
  // The plan does not fit the problem, the robot or its own holds: bad input (exit 2).
  if (r.status == manipulation::ManipulationStatus::BadInput) throw scene::SceneError(o.plan, 0, "", r.reason);
  if (!r.success()) {
    std::fprintf(stderr, "error: %s: no rest from t = %.3f s (%s): %s [%.2f s]\n", problem.name.c_str(), r.cut_time,
                 manipulation::toString(r.status), r.reason.c_str(), r.planning_time_s);
    setExitCode(1);
    return;
  }
  plan::savePlan(r.rest, o.output);
  if (!o.stitched.empty()) plan::savePlan(r.stitched, o.stitched);
  std::printf(
      "%s: replanned from t = %.3f s (segment %zu, the object %s) in %.2f s: %zu segments, %.1f s of motion -> %s; "
      "the stitched plan is valid in %s (%.1f s of motion)%s%s\n",
      problem.name.c_str(), r.cut_time, r.cut_segment, r.hold ? ("held by " + r.hold->arm).c_str() : "resting",
      r.planning_time_s, r.rest.segments.size(), r.rest.duration(), o.output.c_str(), problem.scene->name.c_str(),
      r.stitched.duration(), o.stitched.empty() ? "" : " -> ", o.stitched.c_str());
}

void runPlan(const PlanOptions& o) {
  const auto strategy = manipulation::strategyFromString(o.strategy);
  if (!strategy) throw scene::SceneError("--strategy", 0, "", "expected lazy or paper, got '" + o.strategy + "'");
  auto problem = scene::loadProblem(resolveProblem(o.problem), o.scene);
  const auto robot_files = o.robot.filesFor(problem);
  checkOutputs(o, problem, robot_files);
  if (o.time_limit > 0) problem.time_limit = o.time_limit;  // the flag replaces the problem's limit, up or down
  const auto model = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits);
  robot::requireGrippingArms(*model, problem.rest_state);
  o.placement.check(*model);
  if (problem.robot_placement && !problem.robot_placement->joints.empty()) {
    manipulation::RobotPlacementSettings named;
    named.joints = problem.robot_placement->joints;
    try {
      (void)manipulation::placementJoints(*model, named);
    } catch (const std::invalid_argument& e) {
      throw scene::SceneError(problem.file, 0, "robot_placement.joints", e.what());
    }
  }
  auto [grasps, roadmap, settings] = planningInputs(problem, *strategy, o.seed, o.timing, o.threads, o.grow_time);
  settings.placement = o.placement.settings();
  settings.put_down.max_paths = o.put_downs;
  settings.more_grasps = o.more_grasps;
  applySettings(manipulation::manipulationSettingsTable(), settings, o.sets);
  const auto t0 = std::chrono::steady_clock::now();
  auto progress = [&](const std::string& m) {
    if (!o.quiet)
      std::fprintf(stderr, "[%6.2f s] %s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), m.c_str());
  };
  const auto r = manipulation::planManipulation(problem, model, grasps, roadmap, settings, progress);
  const auto& st = r.plan.stats;
  if (o.explain) std::printf("what level 2 tried:\n%s", manipulation::explainAttempts(r.attempts).c_str());
  if (!r.success()) {
    std::fprintf(stderr, "error: %s: no plan (%s): %s [%.2f s, %zu arm planning calls, %zu backtracks]\n",
                 problem.name.c_str(), manipulation::toString(r.status), r.reason.c_str(), st.total_time_s,
                 st.arm_planner_calls, st.backtracks);
    setExitCode(1);
    return;
  }
  plan::savePlan(r.plan, o.output);
  if (!o.trajectories.empty()) {
    std::filesystem::create_directories(o.trajectories);
    for (const auto& arm : robot::grippingArms(*model)) {
      std::vector<std::string> joints;
      for (int v : model->group(arm.group).variables)
        joints.push_back(model->variables()[static_cast<std::size_t>(v)].name);
      joints.push_back(model->variables()[static_cast<std::size_t>(arm.finger)].name);
      const auto file = std::filesystem::path(o.trajectories) / (problem.name + "_" + arm.group + ".json");
      util::writeFileAtomically(file, plan::jointTrajectory(r.plan, joints).dump(1) + "\n");
    }
  }
  if (!o.html.empty()) viewer::writePlanReport(o.html, r.plan, problem, *model, roadmap.get());
  std::printf(
      "%s: planned in %.2f s (object %.3f s, following %.2f s, arm planning %.2f s): %zu grasps, %zu switches, %zu "
      "backtracks, "
      "%zu arm planning calls, %zu IK calls; %zu waypoints, %.1f s of motion -> %s\n",
      problem.name.c_str(), st.total_time_s, st.object_planning_time_s, st.following_time_s, st.arm_planning_time_s,
      st.grasps, st.grasp_switches, st.backtracks, st.arm_planner_calls, st.ik_calls, r.plan.waypointCount(),
      r.plan.duration(), o.output.c_str());
}

void runValidate(const ValidateOptions& o) {
  const auto problem = scene::loadProblem(resolveProblem(o.problem), o.scene);
  const auto plan = validation::loadPlanRecord(o.plan);  // the validator's own reading of the file
  // The robot the plan names, when it is a bundled one and no flag says otherwise (a plan made
  // with `tangle plan --robot`); else the problem's.
  auto robot_files = o.robot.filesFor(problem);
  if (o.robot.name.empty() && o.robot.urdf.empty())
    for (const auto& r : scene::bundledRobots())
      if (r.name == plan.robot && r.files.urdf != robot_files.urdf) robot_files = r.files;
  const auto model = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits);
  validation::ValidationSettings settings;
  settings.resolution = o.resolution;
  settings.threads = o.threads;
  const auto report = validation::validatePlan(plan, problem, model, settings);
  if (o.json) {
    nlohmann::json j = {{"valid", report.valid()},
                        {"violation_count", report.violation_count},
                        {"states_checked", report.states_checked},
                        {"duration_s", plan.duration()},
                        {"max_velocity_ratio", report.max_velocity_ratio},
                        {"max_acceleration_ratio", report.max_acceleration_ratio}};
    auto& vs = j["violations"] = nlohmann::json::array();
    for (const auto& v : report.violations) vs.push_back({{"time", v.time}, {"kind", v.kind}, {"message", v.message}});
    std::printf("%s\n", j.dump(1).c_str());
  } else if (report.valid()) {
    std::printf(
        "valid: %s, %zu segments, %.1f s of motion, %zu states checked; joints at most %.3f of their velocity limits, "
        "%.3f of their acceleration limits\n",
        o.plan.c_str(), plan.segments.size(), plan.duration(), report.states_checked, report.max_velocity_ratio,
        report.max_acceleration_ratio);
  } else {
    std::printf("invalid: %s: %zu violations\n", o.plan.c_str(), report.violation_count);
    for (const auto& v : report.violations)
      std::printf("  t = %8.3f s  %-12s %s\n", v.time, v.kind.c_str(), v.message.c_str());
    if (report.violation_count > report.violations.size())
      std::printf("  (%zu more not shown)\n", report.violation_count - report.violations.size());
  }
  setExitCode(report.valid() ? 0 : 1);
}

}  // namespace

void addPlanCommands(CLI::App& app) {
  static PlanOptions p;
  auto* plan = app.add_subcommand("plan", "Plan a problem with both levels and write the plan file");
  plan->add_option("PROBLEM", p.problem, "problem file, or a bundled problem's name (tangle problems lists them)")
      ->required();
  plan->add_option("-o,--output", p.output, "plan file to write (JSON, docs/plan-format.md)")->required();
  plan->add_option("--scene", p.scene, "plan in this scene instead of the problem's (a changed scene)");
  plan->add_option("--seed", p.seed, "random seed (IK restarts, OMPL, shortcuts)")->capture_default_str();
  plan->add_option("--strategy", p.strategy,
                   "lazy (follow first, plan the chosen grasp) or paper (plan every candidate first)")
      ->capture_default_str();
  plan->add_option("--time-limit", p.time_limit, "seconds for the whole plan (default: the problem's)")
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  plan->add_option("--trajectories", p.trajectories,
                   "also write one ROS JointTrajectory-shaped JSON per arm into this folder");
  plan->add_option("--html", p.html,
                   "also write a self-contained HTML file that plays the plan in a browser (no server)");
  plan->add_option("--put-downs", p.put_downs,
                   "object paths through a placement on a table that level 2 may ask for, to put the object down and "
                   "take it again "
                   "(0: never; a one-armed robot changes grasps only so)")
      ->capture_default_str()
      ->check(CLI::Range(0, 16));
  plan->add_option("--more-grasps", p.more_grasps,
                   "grasps generated a batch when the grasp file's cannot go on (0: never generate; each batch "
                   "counts against the time limit)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1024));
  p.robot.addOptions(plan);
  p.placement.addOptions(plan);
  p.timing.addOptions(plan);
  addThreadsOption(plan, p.threads);
  addGrowTimeOption(plan, p.grow_time);
  plan->add_flag("-q,--quiet", p.quiet, "no progress lines");
  addSetOption(plan, p.sets, manipulation::manipulationSettingsTable(), "plan");
  plan->add_flag("--explain", p.explain,
                 "print what level 2 tried, by take-over state: how many grasps hold the object there and how far, "
                 "what stops the others, "
                 "each take-over planned and why one failed");
  plan->callback([] { runPlan(p); });

  static ValidateOptions v;
  static ReplanOptions rp;
  auto* replan =
      app.add_subcommand("replan",
                         "Plan the rest of a plan from where the robot is at a time along it, in a changed scene; "
                         "the plan up to there and the rest, stitched, validated in that scene");
  replan->add_option("PROBLEM", rp.problem, "the problem the plan was made for (file, or a bundled problem's name)")
      ->required();
  replan->add_option("PLAN", rp.plan, "the plan being executed")->required();
  replan
      ->add_option("--at", rp.at,
                   "seconds along the plan: the rest starts at its last free or carrying waypoint at or before this")
      ->required()
      ->check(finiteIn(0, 1e9));
  replan->add_option("--scene", rp.scene, "the changed scene (an obstacle appeared); default: the problem's");
  replan->add_option("-o,--output", rp.output, "the rest, from the reached state (time 0 there), as a plan file")
      ->required();
  replan->add_option("--stitched", rp.stitched,
                     "also write the whole plan: the old one up to the reached state, then the rest");
  replan->add_option("--seed", rp.seed, "random seed")->capture_default_str();
  replan->add_option("--strategy", rp.strategy, "lazy or paper")->capture_default_str();
  replan->add_option("--time-limit", rp.time_limit, "seconds for the rest (default: the problem's)")
      ->check(finiteIn(0, scene::kMaxTimeLimit, true));
  rp.robot.addOptions(replan);
  rp.timing.addOptions(replan);
  addThreadsOption(replan, rp.threads);
  addGrowTimeOption(replan, rp.grow_time);
  replan->add_flag("-q,--quiet", rp.quiet, "no progress lines");
  addSetOption(replan, rp.sets, manipulation::manipulationSettingsTable(), "plan");
  replan->callback([] { runReplan(rp); });

  auto* validate = app.add_subcommand(
      "validate", "Check a plan independently: collisions, limits, continuity, holding, start and goal");
  validate->add_option("PROBLEM", v.problem, "problem file, or a bundled problem's name")->required();
  validate->add_option("PLAN", v.plan, "plan file")->required();
  validate->add_option("--scene", v.scene, "the scene the plan was made in, if not the problem's");
  validate->add_option("--resolution", v.resolution, "largest robot point travel between checked states [m]")
      ->capture_default_str()
      ->check(finiteIn(1e-4, 0.05));
  validate->add_flag("--json", v.json, "print the report as JSON");
  validate
      ->add_option(
          "--threads", v.threads,
          "threads that replay the plan's states at once (0: one per core); the report is the same for any number")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{0}, std::size_t{256}));
  v.robot.addOptions(validate);
  validate->callback([] { runValidate(v); });
}

}  // namespace tangle::app
