// `tangle demo`: what the project does today on the bundled problems, printed honestly.
#include <ompl/util/Console.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <random>

#include "commands.h"
#include "tangle/collision/MotionCheck.h"
#include "tangle/arm_planning/ArmPlanner.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/manipulation/ManipulationPlanner.h"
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

void runDemo(const std::string& folder) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::printf("tangle demo: the bundled ring-and-card scene and its four problems, the collision layer, level 1\n"
              "(object paths from the stored roadmap), the robot, and level 2: the two arms carry the ring along\n"
              "the object path, handing it over, and the independent validator checks every plan.\n\n");
  const std::filesystem::path dir(folder);
  const auto scene = scene::loadScene(dir / "scene.yaml");
  std::printf("scene %s: ", scene->name.c_str());
  for (const auto& o : scene->obstacles) std::printf("%s (%s%s) ", o.name.c_str(), o.shape.type.c_str(), o.fixture ? ", fixture" : "");
  const auto& ring = *scene->object.shape.ring;
  std::printf("\nobject %s: ring R = %.1f mm, r = %.1f mm, missing arc %.1f deg\n", scene->object.name.c_str(),
              ring.major_radius * 1e3, ring.minor_radius * 1e3, ring.gap_angle * 180 / 3.14159265358979);

  auto ow = scene::buildObjectWorld(*scene);
  std::printf("\nproblems (start and goal checked collision-free on load):\n");
  for (const char* name : kBundledProblems) {
    const auto p = scene::loadProblem(dir / (std::string(name) + ".yaml"));
    std::printf("  %-14s %-12s -> %-20s time limit %.0f s\n", p.name.c_str(), p.start_label.c_str(),
                p.goal_label.c_str(), p.time_limit);
  }

  std::printf("\nthe hooks are real (every straight 15 cm move out of a hooked pose collides):\n");
  for (const char* pose : {"hooked_a", "hooked_b", "center_hook"}) {
    const geometry::Pose start = scene->worldPose(pose);
    int blocked = 0, total = 0;
    for (const auto& d : directions()) {
      const geometry::Pose out = geometry::makePose(start.translation() + 0.15 * d, geometry::orientationOf(start));
      blocked += !collision::checkMotion(*ow.world, ow.object, start, out).valid;
      ++total;
    }
    std::printf("  %-12s %d of %d straight moves collide\n", pose, blocked, total);
  }

  // Throughput of the object-level inner loop, on this machine, now.
  auto fixtures = scene::buildObjectWorld(*scene, scene::ObstacleSet::FixturesOnly);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const geometry::Pose card = scene->referencePose();
  constexpr int kChecks = 20000;
  std::vector<geometry::Pose> poses;
  for (int i = 0; i < kChecks; ++i)
    poses.push_back(card * geometry::makePose(Eigen::Vector3d(0.08 * u(rng), 0.05 * u(rng), 0.04 * u(rng)),
                                              Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())));
  int hits = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& p : poses) {
    fixtures.world->setPose(fixtures.object, p);
    hits += fixtures.world->firstContact(fixtures.object).has_value();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\nring-vs-card collision checks, random poses near the card: %d in %.3f s = %.0f per second "
              "(%.0f %% in collision)\n", kChecks, s, kChecks / s, 100.0 * hits / kChecks);
  std::printf("(the benchmark proper: build/bench/tangle_bench, see README)\n");

  // Level 1: the object's path for each problem from the stored roadmap, each path
  // re-checked independently (FCL meshes only, 0.5 mm).
  auto roadmap = std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(scene->roadmap_file));
  const std::size_t components = roadmap->componentSizes().size();
  std::printf("\nlevel 1: object paths from the stored roadmap %s (%zu vertices, %zu connected component%s)\n",
              scene->roadmap_file.filename().c_str(), roadmap->vertices().size(), components, components == 1 ? "" : "s");
  int failures = 0;
  for (const char* name : kBundledProblems) {
    const auto p = scene::loadProblem(dir / (std::string(name) + ".yaml"));
    object_planning::RoadmapQuery query(roadmap, *p.scene);
    const geometry::Pose frame = query.fullSpace().frame(), to_frame = frame.inverse(Eigen::Isometry);
    const auto r = query.query(to_frame * p.start, to_frame * p.goal);
    if (!r.success()) {
      std::printf("  %-14s FAILED: %s\n", name, r.reason.c_str());
      ++failures;
      continue;
    }
    std::vector<geometry::Pose> world;
    for (const auto& w : r.waypoints) world.push_back(frame * w);
    const auto check = object_planning::checkObjectPath(*p.scene, world);
    failures += !check.valid;
    std::printf("  %-14s %6.2f ms  %2zu waypoints, %4zu dense states, %.3f m of travel, independent check: %s\n", name,
                r.time_s * 1e3, r.waypoints.size(), r.dense.size(), r.length, check.valid ? "valid" : check.reason.c_str());
  }

  // The robot: named states against the scene with the ring at TakeOut's start, and one
  // planned arm motion.
  const auto model = robot::RobotModel::load(bundledUrdf(), bundledSrdf());
  const auto takeout = scene::loadProblem(dir / "takeout.yaml");
  robot::RobotCollision rc(model, *takeout.scene, takeout.start);
  std::printf("\nrobot %s: %zu joint variables, groups", model->name().c_str(), model->variables().size());
  for (const auto& g : model->groups()) std::printf(" %s", g.name.c_str());
  std::printf("\n");
  for (const char* state : {"home", "tucked"}) {
    rc.setPositions(model->withState(state, model->neutral()));
    const auto c = rc.firstContact();
    std::printf("  state %-7s %s\n", state, c ? ("IN COLLISION: " + c->a + " with " + c->b).c_str() : "collision-free beside the hooked ring");
    failures += c.has_value();
  }
  const Eigen::VectorXd tucked = model->withState("tucked", model->neutral());
  arm_planning::ArmPlanner planner(rc, "right_arm", tucked);
  const auto& arm = planner.group();
  const auto r = planner.plan(robot::groupValues(arm, tucked), robot::groupValues(arm, model->withState("home", model->neutral())));
  if (r.success())
    std::printf("  right arm tucked -> home: planned in %.1f ms, %zu waypoints, checked at 2 mm of arm travel\n", r.time_s * 1e3,
                r.path.size());
  else
    std::printf("  right arm tucked -> home: FAILED (%s)\n", r.reason.c_str());
  failures += !r.success();

  // Level 2: each problem planned (seed 1, strategy lazy), written, and validated independently.
  std::printf("\nlevel 2: manipulation plans (seed 1, strategy lazy), each checked by the independent validator\n");
  std::printf("  %-14s %8s %7s %9s %10s %6s %9s  %s\n", "problem", "time s", "grasps", "switches", "arm calls", "motion", "paper s",
              "validator");
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "tangle_demo";
  std::filesystem::create_directories(out);
  const auto grasps = manipulation::loadGraspSet(scene->object.grasps_file);
  const std::map<std::string, double> paper{{"takeout", 85.6}, {"flip_reinsert", 91.2}, {"change_hole", 65.8}, {"center_hook", 182.0}};
  for (const char* name : kBundledProblems) {
    const auto p = scene::loadProblem(dir / (std::string(name) + ".yaml"));
    const manipulation::ManipulationSettings settings;
    const auto planned = manipulation::planManipulation(p, model, grasps, roadmap, settings);
    if (!planned.success()) {
      std::printf("  %-14s FAILED: %s\n", name, planned.reason.c_str());
      ++failures;
      continue;
    }
    const auto file = out / (std::string(name) + ".plan.json");
    plan::savePlan(planned.plan, file);
    const auto report = validation::validatePlan(plan::loadPlan(file), p, model);
    viewer::writePlanReport(out / (std::string(name) + ".html"), planned.plan, p, *model, roadmap.get());
    failures += !report.valid();
    const auto& st = planned.plan.stats;
    std::printf("  %-14s %8.2f %7zu %9zu %10zu %5.0fs %9.1f  %s\n", name, st.total_time_s, st.grasps, st.grasp_switches,
                st.arm_planner_calls, planned.plan.duration(), paper.at(name),
                report.valid() ? ("valid (" + std::to_string(report.states_checked) + " states)").c_str()
                               : ("INVALID: " + report.violations.front().kind + ": " + report.violations.front().message).c_str());
  }
  std::printf("  plans written to %s (tangle validate PROBLEM PLAN re-checks one);\n"
              "  open %s/PROBLEM.html in a browser to watch one (no server needed), or run tangle serve\n", out.c_str(), out.c_str());
  if (failures) setExitCode(1);
}

}  // namespace

void addDemoCommand(CLI::App& app) {
  auto* demo = app.add_subcommand("demo", "Show what tangle does on the bundled problems");
  static std::string folder = bundledProblemDir().string();
  demo->add_option("--problems", folder, "folder with scene.yaml and the four problem files")->capture_default_str();
  demo->callback([] { runDemo(folder); });
}

}  // namespace tangle::app
