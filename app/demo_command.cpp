// `tangle demo`: what the project does today on the bundled problems, printed honestly.
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>

#include "commands.h"
#include "tangle/arm_planning/ArmPlanner.h"
#include "tangle/collision/MotionCheck.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/validation/PlanValidator.h"
#include "tangle/viewer/ViewerData.h"

namespace tangle::app {
namespace {

std::vector<Eigen::Vector3d> directions() {
  std::vector<Eigen::Vector3d> dirs;
  std::mt19937 rng(1);
  std::normal_distribution<double> n;
  for (int i = 0; i < 200; ++i) dirs.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  return dirs;
}

// One problem class: its scene, level 1 and level 2 on every problem. Returns the failures.
int demoClass(const scene::ProblemClass& c, const std::filesystem::path& out) {
  int failures = 0;
  const auto scene = scene::loadScene(c.scene_file);
  std::printf("== class %s: %s\nscene %s: ", c.name.c_str(), c.description.c_str(), scene->name.c_str());
  for (const auto& o : scene->obstacles)
    std::printf("%s (%s%s) ", o.name.c_str(), o.shape.type.c_str(), o.fixture ? ", fixture" : "");
  std::printf("\nobject %s (%s, bounding radius %.1f mm)\n", scene->object.name.c_str(),
              scene->object.shape.type.c_str(), 1e3 * collision::boundingRadius(scene->object.shape.shape));

  std::vector<scene::Problem> problems;
  std::printf("\nproblems (start and goal checked collision-free on load):\n");
  for (const auto& entry : c.problems) {
    problems.push_back(scene::loadProblem(entry.file));
    const auto& p = problems.back();
    std::printf("  %-20s %-20s -> %-20s time limit %.0f s\n", p.name.c_str(), p.start_label.c_str(),
                p.goal_label.c_str(), p.time_limit);
  }

  // Entangled starts: a straight 15 cm move out of the start in most directions collides.
  auto ow = scene::buildObjectWorld(*scene);
  std::printf("\nhow entangled the starts are (straight 15 cm moves out of the start that collide):\n");
  std::vector<std::string> shown;
  for (const auto& p : problems) {
    if (std::find(shown.begin(), shown.end(), p.start_label) != shown.end()) continue;
    shown.push_back(p.start_label);
    int blocked = 0, total = 0;
    for (const auto& d : directions()) {
      const geometry::Pose away =
          geometry::makePose(p.start.translation() + 0.15 * d, geometry::orientationOf(p.start));
      blocked += !collision::checkMotion(*ow.world, ow.object, p.start, away).valid;
      ++total;
    }
    std::printf("  %-20s %d of %d\n", p.start_label.c_str(), blocked, total);
  }

  // Throughput of the object-level inner loop, on this machine, now: random poses around the
  // reference frame, within the fixtures' reach.
  auto fixtures = scene::buildObjectWorld(*scene, scene::ObstacleSet::FixturesOnly);
  double reach = collision::boundingRadius(scene->object.shape.shape);
  for (const auto& o : scene->obstacles)
    if (o.fixture) reach = std::max(reach, collision::boundingRadius(o.shape.shape));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const geometry::Pose frame = scene->referencePose();
  constexpr int kChecks = 20000;
  std::vector<geometry::Pose> poses;
  for (int i = 0; i < kChecks; ++i)
    poses.push_back(
        frame * geometry::makePose(Eigen::Vector3d(reach * u(rng), reach * u(rng), reach * u(rng)),
                                   Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())));
  int hits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& p : poses) {
    fixtures.world->setPose(fixtures.object, p);
    hits += fixtures.world->firstContact(fixtures.object).has_value();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "\nobject-vs-fixture collision checks, random poses near the fixtures: %d in %.3f s = %.0f per second "
      "(%.0f %% in collision)\n",
      kChecks, s, kChecks / s, 100.0 * hits / kChecks);

  // Level 1: each problem's object path from the stored roadmap, re-checked independently.
  auto roadmap = roadmapFor(*scene);
  const std::size_t components = roadmap->componentSizes().size();
  std::printf("\nlevel 1: object paths from the stored roadmap %s (%zu vertices, %zu connected component%s)\n",
              scene->roadmap_file.filename().c_str(), roadmap->vertices().size(), components,
              components == 1 ? "" : "s");
  for (const auto& p : problems) {
    object_planning::RoadmapQuery query(roadmap, *p.scene);
    const geometry::Pose qframe = query.fullSpace().frame(), to_frame = qframe.inverse(Eigen::Isometry);
    const auto r = query.query(object_planning::stopsIn(to_frame, p));
    if (!r.success()) {
      std::printf("  %-20s FAILED: %s\n", p.name.c_str(), r.reason.c_str());
      ++failures;
      continue;
    }
    std::vector<geometry::Pose> world;
    for (const auto& w : r.waypoints) world.push_back(qframe * w);
    const auto check = object_planning::checkObjectPath(*p.scene, world);
    failures += !check.valid;
    std::printf("  %-20s %6.2f ms  %2zu waypoints, %4zu dense states, %.3f m of travel, independent check: %s\n",
                p.name.c_str(), r.time_s * 1e3, r.waypoints.size(), r.dense.size(), r.length,
                check.valid ? "valid" : check.reason.c_str());
  }

  // The robot of the first problem: its rest state and start beside the object, one arm motion.
  const auto robot_files = scene::robotFor(problems.front());
  const auto model = robot::RobotModel::load(robot_files.urdf, robot_files.srdf, robot_files.joint_limits);
  const auto& first = problems.front();
  robot::requireGrippingArms(*model, first.rest_state);
  robot::RobotCollision rc(model, *first.scene, first.start);
  std::printf("\nrobot %s (%s): %zu joint variables, groups", model->name().c_str(), robot_files.urdf.c_str(),
              model->variables().size());
  for (const auto& g : model->groups()) std::printf(" %s", g.name.c_str());
  std::printf("\n");
  const Eigen::VectorXd start = manipulation::startConfiguration(*model, first);
  const Eigen::VectorXd rest = model->withState(first.rest_state, start);
  for (const auto& [label, q] :
       {std::pair{std::string("start"), start}, std::pair{"rest (" + first.rest_state + ")", rest}}) {
    rc.setPositions(q);
    const auto contact = rc.firstContact();
    std::printf("  %-16s %s\n", label.c_str(),
                contact ? ("IN COLLISION: " + contact->a + " with " + contact->b).c_str()
                        : "collision-free beside the object at the start");
    failures += contact.has_value();
  }
  const auto arm_name = robot::grippingArms(*model).front().group;
  arm_planning::ArmPlanner planner(rc, arm_name, rest);
  const auto& arm = planner.group();
  const auto r = planner.plan(robot::groupValues(arm, rest), robot::groupValues(arm, start));
  if (r.success())
    std::printf("  %s rest -> start: planned in %.1f ms, %zu waypoints\n", arm_name.c_str(), r.time_s * 1e3,
                r.path.size());
  else
    std::printf("  %s rest -> start: FAILED (%s)\n", arm_name.c_str(), r.reason.c_str());
  failures += !r.success();

  // Level 2: each problem planned (seed 1, strategy lazy), validated, written.
  std::printf("\nlevel 2: manipulation plans (seed 1, strategy lazy), each checked by the independent validator\n");
  std::printf("  %-20s %8s %7s %9s %10s %6s %10s  %s\n", "problem", "time s", "grasps", "switches", "arm calls",
              "motion", "reference s", "validator");
  const auto grasps = manipulation::loadGraspSetFor(*scene);
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
    const auto& entry = c.problems[i];
    const auto files = scene::robotFor(p);
    const auto m =
        files.urdf == robot_files.urdf ? model : robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
    const manipulation::ManipulationSettings settings;
    const auto planned = manipulation::planManipulation(p, m, grasps, roadmap, settings);
    if (!planned.success()) {
      std::printf("  %-20s FAILED: %s: %s\n", p.name.c_str(), manipulation::toString(planned.status),
                  planned.reason.c_str());
      ++failures;
      continue;
    }
    const auto file = out / (c.name + "_" + p.name + ".plan.json");
    plan::savePlan(planned.plan, file);
    viewer::writePlanReport(out / (c.name + "_" + p.name + ".html"), planned.plan, p, *m, roadmap.get());
    const auto& st = planned.plan.stats;
    const std::string reference = entry.reference ? std::to_string(entry.reference->time_mean_s).substr(0, 5) : "-";
    std::printf("  %-20s %8.2f %7zu %9zu %10zu %5.0fs %10s  valid (checked in %.2f s)\n", p.name.c_str(),
                st.total_time_s, st.grasps, st.grasp_switches, st.arm_planner_calls, planned.plan.duration(),
                reference.c_str(), st.validation_time_s);
  }
  std::printf("\n");
  return failures;
}

void runDemo(const std::string& only, const std::string& out_dir) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::printf(
      "tangle demo: every problem class (tangle problems lists them): the scene, level 1 (object\n"
      "paths from the stored roadmap), the robot, and level 2: the arms carry the object along the object\n"
      "path, handing it over, and the independent validator checks every plan.\n\n");
  const std::filesystem::path out =
      out_dir.empty() ? std::filesystem::temp_directory_path() / "tangle_demo" : std::filesystem::path(out_dir);
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
    throw scene::SceneError("--out", 0, "", out.string() + " is a file, not a folder");
  std::filesystem::create_directories(out, ec);
  if (ec) throw scene::SceneError("--out", 0, "", "cannot make folder " + out.string() + ": " + ec.message());
  int failures = 0, shown = 0;
  for (const auto& c : problemClasses()) {
    if (!only.empty() && c.name != only) continue;
    failures += demoClass(c, out);
    ++shown;
  }
  if (shown == 0)
    throw scene::SceneError("--class", 0, "",
                            only.empty() ? "no problem class found" : "no class named '" + only + "'");
  std::printf(
      "plans written to %s (tangle validate PROBLEM PLAN re-checks one);\n"
      "open %s/CLASS_PROBLEM.html in a browser to watch one (no server needed), or run tangle serve\n",
      out.c_str(), out.c_str());
  if (failures) setExitCode(1);
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto* demo = app.add_subcommand("demo", "Show what tangle does on the bundled problems");
  static std::string only, out;
  demo->add_option("--class", only, "only this problem class (default: every class)");
  demo->add_option("--out", out, "folder the plans and their HTML pages are written to (default: TMP/tangle_demo)");
  demo->callback([] { runDemo(only, out); });
}

}  // namespace tangle::app
