// The Python module (`import tangle`): load a problem, its robot, grasps and roadmap; query the
// object level; plan both levels (the GIL released); validate; read a plan's states as numpy
// arrays; write plan files. Errors in files or arguments are tangle.InputError (a ValueError)
// with the command line's message.
#include <ompl/util/Console.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/ManipulationSettings.h"
#include "tangle/manipulation/Replan.h"
#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/validation/PlanValidator.h"

namespace py = pybind11;
using namespace tangle;

namespace {

// A pose as [x, y, z, qw, qx, qy, qz] (the order of the command line's poses).
Eigen::Matrix<double, 7, 1> poseRow(const geometry::Pose& p) {
  const Eigen::Quaterniond q(p.linear());
  Eigen::Matrix<double, 7, 1> r;
  r << p.translation(), q.w(), q.x(), q.y(), q.z();
  return r;
}

Eigen::MatrixXd poseRows(const std::vector<geometry::Pose>& poses) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(poses.size()), 7);
  for (std::size_t i = 0; i < poses.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = poseRow(poses[i]).transpose();
  return m;
}

// Everything a plan needs, loaded once: the problem, its robot, grasps and roadmap.
struct Task {
  scene::Problem problem;
  std::shared_ptr<const robot::RobotModel> robot;
  manipulation::GraspSet grasps;
  std::shared_ptr<const object_planning::Roadmap> roadmap;
};

std::filesystem::path problemFile(const std::string& name_or_file) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(name_or_file, ec)) return name_or_file;
  std::vector<scene::SceneError> unreadable;  // a broken class stops no other's problem
  return scene::resolveProblemFile(name_or_file, scene::problemClassesOnPath({}, &unreadable));
}

Task loadTask(const std::string& problem, const std::string& scene, const std::string& robot, const std::string& urdf,
              const std::string& srdf, const std::string& joint_limits) {
  if (!joint_limits.empty() && urdf.empty())
    throw scene::SceneError(joint_limits, 0, "",
                            "joint_limits goes with urdf and srdf (a bundled robot brings its own)");
  if (urdf.empty() != srdf.empty())
    throw scene::SceneError(urdf.empty() ? srdf : urdf, 0, "", "urdf and srdf go together");
  if (!urdf.empty() && !robot.empty())
    throw scene::SceneError(urdf, 0, "", "give a robot name or urdf and srdf, not both");
  Task t;
  t.problem = scene::loadProblem(problemFile(problem), scene);
  const auto files = urdf.empty() ? scene::robotFor(t.problem, robot) : scene::RobotFiles{urdf, srdf, joint_limits};
  t.robot = robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
  robot::requireGrippingArms(*t.robot, t.problem.rest_state);
  t.grasps = manipulation::loadGraspSetFor(*t.problem.scene);
  auto fitted = object_planning::loadRoadmapFor(t.problem.scene->roadmap_file, *t.problem.scene);
  if (fitted.revalidated)  // a fixture changed: said once, as a Python warning
    if (PyErr_WarnEx(PyExc_UserWarning, fitted.note(t.problem.scene->roadmap_file.filename().string()).c_str(), 1))
      throw py::error_already_set();
  t.roadmap = std::move(fitted.roadmap);
  return t;
}

// The plan's waypoints, all segments in order.
struct Flat {
  Eigen::VectorXd times;
  Eigen::MatrixXd q, qd, qdd;  // qd, qdd: zero rows where the plan gives none
  Eigen::MatrixXd object;
  Eigen::VectorXi segment;
};

Flat flatten(const plan::Plan& plan) {
  const auto n = static_cast<Eigen::Index>(plan.waypointCount());
  const auto dims = static_cast<Eigen::Index>(plan.variables.size());
  Flat f{
      Eigen::VectorXd(n),    Eigen::MatrixXd(n, dims), Eigen::MatrixXd::Zero(n, dims), Eigen::MatrixXd::Zero(n, dims),
      Eigen::MatrixXd(n, 7), Eigen::VectorXi(n)};
  Eigen::Index k = 0;
  for (std::size_t s = 0; s < plan.segments.size(); ++s)
    for (const auto& w : plan.segments[s].waypoints) {
      f.times[k] = w.time;
      f.q.row(k) = w.q.transpose();
      if (w.qd.size() == dims) f.qd.row(k) = w.qd.transpose(), f.qdd.row(k) = w.qdd.transpose();
      f.object.row(k) = poseRow(w.object).transpose();
      f.segment[k] = static_cast<int>(s);
      ++k;
    }
  return f;
}

// The settings of tangle.plan and tangle.replan from their arguments, checked; `problem` gets
// the time limit.
manipulation::ManipulationSettings settingsFor(std::uint32_t seed, const std::string& strategy, double time_limit,
                                               double grow_time, scene::Problem& problem) {
  const auto s = manipulation::strategyFromString(strategy);
  if (!s) throw scene::SceneError("strategy", 0, "", "expected lazy or paper, got '" + strategy + "'");
  if (!(time_limit >= 0) || time_limit > scene::kMaxTimeLimit)
    throw scene::SceneError("time_limit", 0, "", "expected 0 (the problem's) or a number of seconds up to 86400");
  manipulation::ManipulationSettings settings;
  settings.seed = seed;
  settings.search.strategy = *s;
  if (time_limit > 0) problem.time_limit = time_limit;
  settings.search.time_limit = problem.time_limit;
  if (!(grow_time >= 0) || grow_time > scene::kMaxTimeLimit)
    throw scene::SceneError("grow_time", 0, "",
                            "expected 0 (never grow the roadmap) or a number of seconds up to 86400");
  settings.query.grow_time = grow_time;
  return settings;
}

// `settings` ({"follow.resolution": 0.002, ...}) written through the table, checked.
void applySettings(manipulation::ManipulationSettings& settings, const std::map<std::string, double>& values) {
  for (const auto& [name, value] : values) {
    try {
      util::setSetting(manipulation::manipulationSettingsTable(), settings, name, value);
    } catch (const std::invalid_argument& e) {
      throw scene::SceneError("settings", 0, "", e.what());
    }
  }
  try {  // the settings together
    manipulation::checkSettings(settings);
  } catch (const std::invalid_argument& e) {
    throw scene::SceneError("settings", 0, "", e.what());
  }
}

template <class Settings>
py::list settingsList(const std::vector<util::SettingField<Settings>>& table) {
  const Settings defaults;
  py::list out;
  for (const auto& f : table) {
    py::dict d;
    d["name"] = f.name;
    d["default"] = f.get(defaults);
    d["lower"] = f.lower;
    d["upper"] = f.upper;
    d["integer"] = f.integer;
    d["unit"] = f.unit;
    d["doc"] = f.doc;
    out.append(d);
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_tangle, m) {
  m.doc() = "tangle: manipulation planning for (dis)entangling tasks (both levels, the validator)";
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  py::register_exception<scene::SceneError>(m, "InputError", PyExc_ValueError);

  // Level 2's attempts and failures as data: what was tried, and the cause and action of a failure.
  py::enum_<manipulation::AttemptKind>(m, "AttemptKind", "what level 2's search tried")
      .value("follow", manipulation::AttemptKind::Follow)
      .value("let_go", manipulation::AttemptKind::LetGo)
      .value("take_over", manipulation::AttemptKind::TakeOver)
      .value("confirm", manipulation::AttemptKind::Confirm)
      .value("finish", manipulation::AttemptKind::Finish);
  py::enum_<manipulation::Cause>(m, "Cause", "why a step, a follow or a stage of level 2 failed")
      .value("unreachable", manipulation::Cause::Unreachable)
      .value("joint_jump", manipulation::Cause::JointJump)
      .value("collision", manipulation::Cause::Collision)
      .value("no_motion", manipulation::Cause::NoMotion)
      .value("fingers_blocked", manipulation::Cause::FingersBlocked)
      .value("grazes", manipulation::Cause::Grazes)
      .value("out_of_time", manipulation::Cause::OutOfTime);
  py::enum_<manipulation::Action> action(m, "Action", "what was being done when level 2 failed");
  for (auto v : {manipulation::Action::Follow, manipulation::Action::Room, manipulation::Action::Tuck,
                 manipulation::Action::Transit, manipulation::Action::Open, manipulation::Action::Close,
                 manipulation::Action::Approach, manipulation::Action::Release, manipulation::Action::Retreat,
                 manipulation::Action::Carry, manipulation::Action::Stay, manipulation::Action::LetGo,
                 manipulation::Action::Certify, manipulation::Action::Hold})
    action.value(manipulation::toString(v), v);

  py::class_<Task>(m, "Task", "A problem with its robot, grasp set and stored roadmap (tangle.load)")
      .def_property_readonly("name", [](const Task& t) { return t.problem.name; })
      .def_property_readonly("problem_file", [](const Task& t) { return t.problem.file; })
      .def_property_readonly("scene_file", [](const Task& t) { return t.problem.scene->file; })
      .def_property_readonly("robot", [](const Task& t) { return t.robot->name(); })
      .def_property_readonly("variables",
                             [](const Task& t) {
                               std::vector<std::string> v;
                               for (const auto& x : t.robot->variables()) v.push_back(x.name);
                               return v;
                             })
      .def_property_readonly(
          "start", [](const Task& t) { return poseRow(t.problem.start); }, "object start [x y z qw qx qy qz], world")
      .def_property_readonly("goal", [](const Task& t) { return poseRow(t.problem.goal); })
      .def_property_readonly("grasp_count", [](const Task& t) { return t.grasps.grasps.size(); })
      .def_property_readonly("roadmap_vertices", [](const Task& t) { return t.roadmap->vertices().size(); })
      .def_property_readonly("time_limit", [](const Task& t) { return t.problem.time_limit; })
      .def("__repr__", [](const Task& t) {
        return "<tangle.Task " + t.problem.name + ": robot " + t.robot->name() + ", " +
               std::to_string(t.grasps.grasps.size()) + " grasps, " + std::to_string(t.roadmap->vertices().size()) +
               " roadmap vertices>";
      });

  m.def("load", &loadTask, py::arg("problem"), py::kw_only(), py::arg("scene") = "", py::arg("robot") = "",
        py::arg("urdf") = "", py::arg("srdf") = "", py::arg("joint_limits") = "",
        "Loads a problem (a bundled name such as 'takeout' or 'ring_card/takeout', or a problem file), optionally in "
        "another scene, "
        "with its robot (the problem's; or a bundled robot's name; or urdf and srdf, and optionally a MoveIt "
        "joint_limits.yaml), "
        "grasps and roadmap.");

  py::class_<plan::Plan>(m, "Plan", "A plan: segments of waypoints (docs/plan-format.md)")
      .def_readonly("problem", &plan::Plan::problem)
      .def_readonly("robot", &plan::Plan::robot)
      .def_readonly("variables", &plan::Plan::variables)
      .def_readonly("strategy", &plan::Plan::strategy)
      .def_readonly("seed", &plan::Plan::seed)
      .def_property_readonly("duration", &plan::Plan::duration, "[s] of motion")
      .def_property_readonly("waypoint_count", &plan::Plan::waypointCount)
      .def_property_readonly(
          "times", [](const plan::Plan& p) { return flatten(p).times; }, "every waypoint's time [s], shape (n,)")
      .def_property_readonly(
          "q", [](const plan::Plan& p) { return flatten(p).q; }, "joint values, shape (n, variables)")
      .def_property_readonly(
          "qd", [](const plan::Plan& p) { return flatten(p).qd; },
          "joint velocities, shape (n, variables) (zero where the plan gives none)")
      .def_property_readonly(
          "qdd", [](const plan::Plan& p) { return flatten(p).qdd; }, "joint accelerations, shape (n, variables)")
      .def_property_readonly(
          "object", [](const plan::Plan& p) { return flatten(p).object; },
          "object poses [x y z qw qx qy qz], shape (n, 7)")
      .def_property_readonly(
          "segment_of", [](const plan::Plan& p) { return flatten(p).segment; },
          "each waypoint's segment index, shape (n,)")
      .def_property_readonly("segment_kinds",
                             [](const plan::Plan& p) {
                               std::vector<std::string> k;
                               for (const auto& s : p.segments) k.emplace_back(plan::toString(s.kind));
                               return k;
                             })
      .def_property_readonly("robot_pose",
                             [](const plan::Plan& p) -> py::object {
                               if (!p.robot_pose) return py::none();
                               return py::cast(poseRow(*p.robot_pose));
                             })
      .def_property_readonly("stats",
                             [](const plan::Plan& p) {
                               return py::module_::import("json").attr("loads")(plan::toJson(p).at("stats").dump());
                             })
      .def(
          "to_json", [](const plan::Plan& p) { return plan::toJson(p).dump(); }, "the plan file's text")
      .def(
          "save",
          [](const plan::Plan& p, const std::filesystem::path& file) {
            // It knows no inputs: what it may replace is an older plan file, nothing else (a
            // problem, scene or robot file named by mistake is kept).
            std::error_code ec;
            if (std::filesystem::exists(file, ec)) {
              try {
                (void)plan::loadPlan(file);
              } catch (const scene::SceneError&) {
                throw scene::SceneError(file, 0, "",
                                        "exists and is not a tangle plan file: not overwritten (remove it first)");
              }
            }
            plan::savePlan(p, file);
          },
          py::arg("file"), "writes the plan file (atomically); an existing file that is not a plan is refused")
      .def(
          "joint_trajectory",
          [](const plan::Plan& p, const std::vector<std::string>& joints) {
            return plan::jointTrajectory(p, joints).dump();
          },
          py::arg("joints"), "the named joints as a ROS JointTrajectory-shaped JSON text");
  m.def(
      "load_plan", [](const std::filesystem::path& file) { return plan::loadPlan(file); }, py::arg("file"));

  py::class_<manipulation::ManipulationResult>(m, "PlanResult")
      .def_property_readonly("success", &manipulation::ManipulationResult::success)
      .def_property_readonly(
          "status",
          [](const manipulation::ManipulationResult& r) { return std::string(manipulation::toString(r.status)); })
      .def_readonly("reason", &manipulation::ManipulationResult::reason)
      .def_readonly("plan", &manipulation::ManipulationResult::plan)
      .def_property_readonly(
          "valid", [](const manipulation::ManipulationResult& r) { return r.success() && r.validation.valid(); })
      .def_property_readonly(
          "attempts",
          [](const manipulation::ManipulationResult& r) {
            py::list out;
            for (const auto& a : r.attempts) {
              py::dict d(py::arg("object_path") = a.object_path, py::arg("kind") = a.kind, py::arg("arm") = a.arm,
                         py::arg("grasp") = a.grasp, py::arg("at") = a.at, py::arg("reach") = a.reach,
                         py::arg("ok") = a.ok, py::arg("cause") = py::none(), py::arg("action") = py::none(),
                         py::arg("state") = py::none(), py::arg("bodies") = py::none(), py::arg("reason") = "");
              if (const auto& f = a.failure) {
                d["cause"] = f->cause;
                d["action"] = f->action;
                if (f->state) d["state"] = *f->state;
                if (f->cause == manipulation::Cause::Collision) d["bodies"] = py::make_tuple(f->body, f->other);
                d["reason"] = manipulation::describe(*f);
              }
              out.append(d);
            }
            return out;
          },
          "what level 2 tried, in order: dicts of object_path, kind (tangle.AttemptKind), arm, grasp, at, reach, ok, "
          "and why it stopped or failed: cause (tangle.Cause), action (tangle.Action), state, bodies (the two in "
          "contact), reason (the same as text); None and '' when it followed to the end")
      .def(
          "explain",
          [](const manipulation::ManipulationResult& r) { return manipulation::explainAttempts(r.attempts); },
          "the attempts as text (tangle plan --explain)")
      .def("__bool__", &manipulation::ManipulationResult::success)
      .def("__repr__", [](const manipulation::ManipulationResult& r) {
        return std::string("<tangle.PlanResult ") + manipulation::toString(r.status) +
               (r.reason.empty() ? "" : ": " + r.reason) + ">";
      });

  m.def(
      "plan",
      [](const Task& t, std::uint32_t seed, const std::string& strategy, double time_limit, bool place_robot,
         int put_downs, int more_grasps, int more_grasp_rounds, const std::string& timing, double velocity_scale,
         double acceleration_scale, int threads, double grow_time, const std::map<std::string, double>& values) {
        scene::Problem problem = t.problem;
        auto settings = settingsFor(seed, strategy, time_limit, grow_time, problem);
        settings.placement.search = place_robot;
        if (put_downs < 0 || put_downs > 16)
          throw scene::SceneError("put_downs", 0, "", "expected 0 to 16 object paths through a placement");
        settings.put_down.max_paths = static_cast<std::size_t>(put_downs);
        if (more_grasps < 0 || more_grasps > 1024)
          throw scene::SceneError("more_grasps", 0, "", "expected 0 to 1024 generated grasps a batch");
        if (more_grasp_rounds < 0 || more_grasp_rounds > 16)
          throw scene::SceneError("more_grasp_rounds", 0, "", "expected 0 to 16 batches");
        settings.more_grasps = static_cast<std::size_t>(more_grasps);
        settings.more_grasp_rounds = static_cast<std::size_t>(more_grasp_rounds);
        if (timing != "time_optimal" && timing != "velocity_only")
          throw scene::SceneError("timing", 0, "", "expected time_optimal or velocity_only, got '" + timing + "'");
        settings.timing.timing =
            timing == "time_optimal" ? trajectory::Timing::TimeOptimal : trajectory::Timing::VelocityOnly;
        if (!(velocity_scale > 0 && velocity_scale <= 1))
          throw scene::SceneError("velocity_scale", 0, "", "expected a number in (0, 1]");
        if (!(acceleration_scale > 0 && acceleration_scale <= 1))
          throw scene::SceneError("acceleration_scale", 0, "", "expected a number in (0, 1]");
        settings.timing.velocity_scale = velocity_scale;
        settings.timing.acceleration_scale = acceleration_scale;
        if (threads < 0 || threads > 256) throw scene::SceneError("threads", 0, "", "expected 0 (one per core) to 256");
        settings.threads = static_cast<std::size_t>(threads);
        applySettings(settings, values);
        py::gil_scoped_release release;
        return manipulation::planManipulation(problem, t.robot, t.grasps, t.roadmap, settings);
      },
      py::arg("task"), py::kw_only(), py::arg("seed") = 1, py::arg("strategy") = "lazy", py::arg("time_limit") = 0.0,
      py::arg("place_robot") = false,
      py::arg("put_downs") = static_cast<int>(manipulation::PutDownSettings{}.max_paths),
      py::arg("more_grasps") = static_cast<int>(manipulation::ManipulationSettings{}.more_grasps),
      py::arg("more_grasp_rounds") = static_cast<int>(manipulation::ManipulationSettings{}.more_grasp_rounds),
      py::arg("timing") = "time_optimal", py::arg("velocity_scale") = trajectory::TimingSettings{}.velocity_scale,
      py::arg("acceleration_scale") = trajectory::TimingSettings{}.acceleration_scale, py::arg("threads") = 0,
      py::arg("grow_time") = object_planning::QuerySettings{}.grow_time,
      py::arg("settings") = std::map<std::string, double>{},
      "Plans both levels (the GIL is released meanwhile); the plan is checked by the validator before it counts as a "
      "success. "
      "The same seed gives the same plan.");

  py::class_<manipulation::ReplanResult>(m, "ReplanResult",
                                         "The rest of a plan planned again from a reached state (tangle.replan)")
      .def_property_readonly("success", &manipulation::ReplanResult::success)
      .def_property_readonly(
          "status", [](const manipulation::ReplanResult& r) { return std::string(manipulation::toString(r.status)); })
      .def_readonly("reason", &manipulation::ReplanResult::reason)
      .def_readonly("cut_time", &manipulation::ReplanResult::cut_time, "[s] in the old plan: where the rest begins")
      .def_property_readonly("held_by",
                             [](const manipulation::ReplanResult& r) -> py::object {
                               if (!r.hold) return py::none();
                               return py::str(r.hold->arm);
                             })
      .def_readonly("rest", &manipulation::ReplanResult::rest, "from the reached state (time 0) to the goal")
      .def_readonly("stitched", &manipulation::ReplanResult::stitched,
                    "the old plan up to the reached state, then the rest")
      .def_readonly("planning_time", &manipulation::ReplanResult::planning_time_s)
      .def("__bool__", &manipulation::ReplanResult::success)
      .def("__repr__", [](const manipulation::ReplanResult& r) {
        return std::string("<tangle.ReplanResult ") + manipulation::toString(r.status) +
               (r.reason.empty() ? "" : ": " + r.reason) + ">";
      });
  m.def(
      "settings_table",
      [](const std::string& which) {
        if (which == "plan") return settingsList(manipulation::manipulationSettingsTable());
        if (which == "build") return settingsList(object_planning::autoBuildSettingsTable());
        throw scene::SceneError("which", 0, "", "expected plan or build, got '" + which + "'");
      },
      py::arg("which") = "plan",
      "The tunables plan(settings=...) and replan(settings=...) take ('plan'), or the automatic builder's ('build'): "
      "dicts of name, default, lower, upper, integer, unit, doc (tangle settings on the command line)");
  m.def(
      "replan",
      [](const Task& t, const plan::Plan& p, double at, std::uint32_t seed, const std::string& strategy,
         double time_limit, double grow_time, const std::map<std::string, double>& values) {
        if (!std::isfinite(at)) throw scene::SceneError("at", 0, "", "expected a number of seconds along the plan");
        scene::Problem problem = t.problem;
        auto settings = settingsFor(seed, strategy, time_limit, grow_time, problem);
        applySettings(settings, values);
        manipulation::ReplanResult r;
        {
          py::gil_scoped_release release;
          r = manipulation::replanFrom(p, at, problem, t.robot, t.grasps, t.roadmap, settings);
        }
        if (r.status == manipulation::ManipulationStatus::BadInput) throw scene::SceneError("plan", 0, "", r.reason);
        return r;
      },
      py::arg("task"), py::arg("plan"), py::kw_only(), py::arg("at"), py::arg("seed") = 1, py::arg("strategy") = "lazy",
      py::arg("time_limit") = 0.0, py::arg("grow_time") = object_planning::QuerySettings{}.grow_time,
      py::arg("settings") = std::map<std::string, double>{},
      "Plans the rest of `plan` from the robot's state `at` seconds along it, in the task's scene (load the task with "
      "scene= the "
      "changed scene); the stitched plan is validated there. The GIL is released meanwhile.");

  // The independent validator, on a plan in memory or on a plan file (read by the validator's
  // own reader, not load_plan's).
  auto validate = [](const Task& t, const auto& plan, double resolution) {
    if (!(resolution > 1e-5) || resolution > 1.0)
      throw scene::SceneError("resolution", 0, "", "expected a number of metres in (1e-5, 1]");
    validation::ValidationSettings s;
    s.resolution = resolution;
    validation::ValidationReport r;
    {
      py::gil_scoped_release release;
      r = validation::validatePlan(plan, t.problem, t.robot, s);
    }
    py::list violations;
    for (const auto& v : r.violations)
      violations.append(py::dict(py::arg("time") = v.time, py::arg("kind") = v.kind, py::arg("message") = v.message));
    return py::dict(py::arg("valid") = r.valid(), py::arg("violation_count") = r.violation_count,
                    py::arg("states_checked") = r.states_checked, py::arg("max_velocity_ratio") = r.max_velocity_ratio,
                    py::arg("max_acceleration_ratio") = r.max_acceleration_ratio, py::arg("violations") = violations);
  };
  m.def(
      "validate",
      [validate](const Task& t, const plan::Plan& p, double resolution) { return validate(t, p, resolution); },
      py::arg("task"), py::arg("plan"), py::kw_only(), py::arg("resolution") = 0.003,
      "The independent validator: {'valid', 'violation_count', 'states_checked', 'max_velocity_ratio', "
      "'max_acceleration_ratio', "
      "'violations': [{'time', 'kind', 'message'}]}.");
  m.def(
      "validate",
      [validate](const Task& t, const std::filesystem::path& file, double resolution) {
        const auto record = validation::loadPlanRecord(file);
        return validate(t, record, resolution);
      },
      py::arg("task"), py::arg("plan"), py::kw_only(), py::arg("resolution") = 0.003,
      "The independent validator on a plan file, read by the validator itself.");

  m.def(
      "object_path",
      [](const Task& t, std::uint32_t seed) {
        object_planning::RoadmapQuery query(t.roadmap, *t.problem.scene);
        object_planning::QuerySettings s;
        s.seed = seed;
        object_planning::QueryResult r;
        {
          py::gil_scoped_release release;
          r = query.queryInWorld(t.problem, s);
        }
        if (!r.success()) throw std::runtime_error("no object path: " + r.reason);
        return poseRows(r.dense);
      },
      py::arg("task"), py::kw_only(), py::arg("seed") = 1,
      "Level 1 alone: the object path from the stored roadmap, dense, as world poses (n, 7); RuntimeError when there "
      "is none.");
}
