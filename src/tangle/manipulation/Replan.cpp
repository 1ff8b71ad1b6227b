#include "tangle/manipulation/Replan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tangle/collision/Shape.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/trajectory/TimeParameterization.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation {

using util::format;

namespace {

// Why `plan` cannot be replanned from `at` with `model`, or nothing.
std::optional<std::string> notReplannable(const plan::Plan& plan, double at, const robot::RobotModel& model) {
  if (plan.segments.empty()) return "the plan has no segments";
  if (!std::isfinite(at) || at < 0.0 || at >= plan.duration())
    return format("the time to replan from, %g s, is not within the plan's motion [0, %.3f) s", at, plan.duration());
  if (plan.robot != model.name()) return "the plan is for robot " + plan.robot + ", not " + model.name();
  if (plan.variables.size() != model.variables().size())
    return "the plan's variables are not robot " + model.name() + "'s";
  for (std::size_t v = 0; v < plan.variables.size(); ++v)
    if (plan.variables[v] != model.variables()[v].name)
      return "the plan's variable " + plan.variables[v] + " is not robot " + model.name() + "'s";
  return std::nullopt;
}

// Where the robot stops: the last waypoint at or before `at` of a transit or a transfer (the
// plan's first waypoint, at the latest), as (segment, waypoint).
std::pair<std::size_t, std::size_t> cutAt(const plan::Plan& plan, double at) {
  std::size_t cut_i = 0, cut_k = 0;
  for (std::size_t i = 0; i < plan.segments.size(); ++i) {
    const auto& s = plan.segments[i];
    const bool free_or_carried = s.kind == plan::SegmentKind::Transit || s.kind == plan::SegmentKind::Transfer;
    for (std::size_t k = 0; k < s.waypoints.size(); ++k)
      if (free_or_carried && s.held_by.size() <= 1 && s.waypoints[k].time <= at + 1e-9) cut_i = i, cut_k = k;
  }
  return {cut_i, cut_k};
}

// The object path executed up to the cut, and the one it was to follow from there (each pose
// once: the object stands still while it rests or an arm tucks).
std::pair<std::vector<geometry::Pose>, std::vector<geometry::Pose>> objectPathsAround(const plan::Plan& plan,
                                                                                      std::size_t cut_i,
                                                                                      std::size_t cut_k) {
  std::vector<geometry::Pose> before, after;
  for (std::size_t i = 0; i < plan.segments.size(); ++i)
    for (std::size_t k = 0; k < plan.segments[i].waypoints.size(); ++k) {
      const auto& o = plan.segments[i].waypoints[k].object;
      const bool upto = i < cut_i || (i == cut_i && k <= cut_k), from = i > cut_i || (i == cut_i && k >= cut_k);
      for (auto* path : {upto ? &before : nullptr, from ? &after : nullptr})
        if (path != nullptr && (path->empty() || !path->back().isApprox(o, 1e-12))) path->push_back(o);
    }
  return {before, after};
}

// The task from the cut: the object where it is, the robot as it is, the via poses not passed.
scene::Problem restOf(const scene::Problem& problem, const plan::Plan& plan, const plan::Waypoint& cut,
                      std::size_t vias_passed) {
  scene::Problem rest = problem;
  rest.start = cut.object;
  rest.start_label = "reached";
  rest.robot_start.state.clear();
  rest.robot_start.joints.clear();
  for (std::size_t v = 0; v < plan.variables.size(); ++v)
    rest.robot_start.joints[plan.variables[v]] = cut.q[static_cast<Eigen::Index>(v)];
  rest.robot_pose = plan.robot_pose ? *plan.robot_pose : problem.robotPose();
  rest.robot_placement.reset();
  auto drop = [&](auto& v) {
    v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(vias_passed, v.size())));
  };
  drop(rest.via);
  drop(rest.via_labels);
  drop(rest.via_frames);
  return rest;
}

// The grasp set with the plan's own (generated) grasps added.
GraspSet withPlanGrasps(const GraspSet& grasps, const plan::Plan& plan) {
  GraspSet all = grasps;
  for (const auto& g : plan.grasps)
    if (std::none_of(all.grasps.begin(), all.grasps.end(), [&](const Grasp& x) { return x.name == g.name; })) {
      Grasp grasp;
      grasp.name = g.name;
      grasp.object_T_tool = g.object_T_tool;
      grasp.finger_closed = g.finger_closed;
      all.grasps.push_back(grasp);
    }
  return all;
}

// The old plan up to the cut, its last segment timed again to stop there (it was timed to go
// on; `stop_at_each`: stopping at each waypoint), then `rest`.
plan::Plan stitched(const plan::Plan& plan, std::size_t cut_i, std::size_t cut_k, const plan::Plan& rest,
                    const robot::RobotModel& model, const trajectory::TimingSettings& timing, bool stop_at_each) {
  plan::Plan st = plan;
  st.segments.resize(cut_i + 1);
  auto& ws = st.segments[cut_i].waypoints;
  ws.resize(cut_k + 1);
  if (ws.back().qd.size() > 0) {  // a timed plan
    const auto limits = trajectory::jointLimits(model, timing);
    if (ws.size() < 2) {
      ws.back().qd.setZero();
      ws.back().qdd.setZero();
    } else {
      trajectory::timeSegment(ws, ws.front().time, limits, timing, stop_at_each);
    }
  }
  const double end = ws.back().time;
  for (auto seg : rest.segments) {
    for (auto& w : seg.waypoints) w.time += end;
    st.segments.push_back(std::move(seg));
  }
  for (const auto& g : rest.grasps)
    if (std::none_of(st.grasps.begin(), st.grasps.end(), [&](const plan::PlanGrasp& x) { return x.name == g.name; }))
      st.grasps.push_back(g);
  st.stats = rest.stats;
  return st;
}

}  // namespace

ReplanResult replanFrom(const plan::Plan& plan, double at, const scene::Problem& problem,
                        std::shared_ptr<const robot::RobotModel> model, const GraspSet& grasps,
                        std::shared_ptr<const object_planning::Roadmap> roadmap, const ManipulationSettings& settings,
                        const ProgressFn& progress) {
  ReplanResult r;
  if (const auto why = notReplannable(plan, at, *model)) {
    r.status = ManipulationStatus::BadInput;
    r.reason = *why;
    return r;
  }
  const auto [cut_i, cut_k] = cutAt(plan, at);
  const auto& cut = plan.segments[cut_i].waypoints[cut_k];
  r.cut_time = cut.time;
  r.cut_segment = cut_i;
  if (!plan.segments[cut_i].held_by.empty() && !(cut_i == 0 && cut_k == 0))
    r.hold = plan.segments[cut_i].held_by.front();
  if (progress)
    progress(format("replanning from t = %.3f s (segment %zu, %s; the object %s)", cut.time, cut_i,
                    plan::toString(plan.segments[cut_i].kind),
                    r.hold ? ("held by " + r.hold->arm + " with " + r.hold->grasp).c_str() : "resting"));
  auto [before, after] = objectPathsAround(plan, cut_i, cut_k);
  r.rest_problem = restOf(problem, plan, cut, viasPassed(before, problem.via, settings.validation));

  ManipulationSettings s = settings;
  s.start_hold = r.hold;
  s.placement.search = false;
  // The object path the plan was carrying the object along, from the reached state on: tried
  // first (where the changed scene blocks it, level 1 plans on from before the block, or back
  // along the path just executed).
  s.first_object_path = std::move(after);
  s.object_path_before = std::move(before);
  auto planned = planManipulation(r.rest_problem, model, withPlanGrasps(grasps, plan), std::move(roadmap), s, progress);
  r.planning_time_s = planned.plan.stats.total_time_s;
  r.rest = planned.plan;
  if (!planned.success()) {
    r.status = planned.status;
    r.reason = planned.reason;
    return r;
  }
  r.stitched = stitched(plan, cut_i, cut_k, planned.plan, *model, settings.timing, false);
  r.validation = validation::validatePlan(r.stitched, problem, model, settings.validation);
  if (!r.validation.valid() && cut.qd.size() > 0) {
    const double from = r.stitched.segments[cut_i].waypoints.front().time,
                 to = r.stitched.segments[cut_i].waypoints.back().time;
    if (std::any_of(r.validation.violations.begin(), r.validation.violations.end(),
                    [&](const auto& v) { return v.time >= from - 1e-9 && v.time <= to + 1e-9; })) {
      r.stitched = stitched(plan, cut_i, cut_k, planned.plan, *model, settings.timing, true);
      r.validation = validation::validatePlan(r.stitched, problem, model, settings.validation);
    }
  }
  if (r.validation.valid()) {
    r.status = ManipulationStatus::Success;
  } else {
    const auto& v = r.validation.violations.front();
    r.status = ManipulationStatus::InvalidPlan;
    r.reason =
        format("the stitched plan fails the independent validator: %zu violations, the first at t = %.3f s: %s: %s",
               r.validation.violation_count, v.time, v.kind.c_str(), v.message.c_str());
  }
  return r;
}

std::optional<std::shared_ptr<const scene::Scene>> sceneWithObstacleAhead(
    const plan::Plan& plan, double at, const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
    double radius, std::size_t tries) {
  const auto mesh = collision::surfaceMesh(problem.scene->object.shape.shape);
  if (!mesh || mesh->vertices.empty() || tries == 0) return std::nullopt;
  std::vector<geometry::Pose> ahead, before;  // where the object moves after `at` + 0.5 s; where it was up to `at`
  for (const auto& s : plan.segments)
    for (const auto& w : s.waypoints) {
      auto& path = w.time > at + 0.5 ? ahead : before;
      if (w.time <= at + 0.5 && w.time > at) continue;
      if (path.empty() || !path.back().isApprox(w.object, 1e-9)) path.push_back(w.object);
    }
  if (ahead.empty()) return std::nullopt;
  // The object's surface point farthest along `dir` at `pose`.
  auto extreme = [&](const geometry::Pose& pose, const Eigen::Vector3d& dir) {
    Eigen::Vector3d best = pose * mesh->vertices.front();
    for (const auto& v : mesh->vertices)
      if ((pose * v).dot(dir) > best.dot(dir)) best = pose * v;
    return best;
  };
  double reach = 0.0;  // of the object's surface from its frame
  for (const auto& v : mesh->vertices) reach = std::max(reach, v.norm());
  std::size_t validations = 0;
  // A sphere twice the obstacle's size as the object: the obstacle then appears in free space,
  // at least its radius from everything there (not stuck in an opening of the fixture, where no
  // way past it may exist).
  auto clearance = std::make_shared<scene::Scene>(*problem.scene);
  clearance->object.shape.type = "sphere";
  clearance->object.shape.shape = collision::Sphere{2 * radius};
  auto tryAt = [&](const Eigen::Vector3d& centre) -> std::optional<std::shared_ptr<const scene::Scene>> {
    geometry::Pose at_centre = geometry::Pose::Identity();
    at_centre.translation() = centre;
    if (!object_planning::checkObjectPath(*clearance, {at_centre, at_centre}).valid) return std::nullopt;
    auto changed = std::make_shared<scene::Scene>(*problem.scene);
    scene::Obstacle o;
    o.name = "appeared";
    o.shape.type = "sphere";
    o.shape.shape = collision::Sphere{radius};
    o.pose = geometry::Pose::Identity();
    o.pose.translation() = centre;
    changed->obstacles.push_back(o);
    if (!object_planning::checkObjectPath(*changed, {problem.start, problem.start}).valid) return std::nullopt;
    if (!object_planning::checkObjectPath(*changed, {problem.goal, problem.goal}).valid) return std::nullopt;
    // The object alone first (cheap): it must not have touched the sphere on its way so far
    // (only the moves that come near it are checked).
    for (std::size_t k = 1; k < before.size(); ++k) {
      const double near = reach + radius + 1e-3;
      if ((before[k - 1].translation() - centre).norm() >
              near + (before[k].translation() - before[k - 1].translation()).norm() &&
          (before[k].translation() - centre).norm() > near)
        continue;
      if (!object_planning::checkObjectPath(*changed, {before[k - 1], before[k]}).valid) return std::nullopt;
    }
    if (validations++ >= 3 * tries) return std::nullopt;
    scene::Problem p = problem;
    p.scene = changed;
    const auto report = validation::validatePlan(plan, p, model);
    const auto first = std::find_if(report.violations.begin(), report.violations.end(),
                                    [](const validation::Violation& v) { return v.kind == "collision"; });
    if (first == report.violations.end() || first->time <= at ||
        std::find(first->bodies.begin(), first->bodies.end(), o.name) == first->bodies.end())
      return std::nullopt;
    return changed;
  };
  // First the object's highest point at `tries` poses evenly spread; then, at twice as many,
  // the point leading the object's motion and those farthest sideways and below (a plan that
  // comes back the way it went passes above its own path, not beside it).
  const std::size_t n = std::min(tries, ahead.size());
  for (std::size_t i = 0; i < n; ++i)
    if (auto found = tryAt(extreme(ahead[i * ahead.size() / n], Eigen::Vector3d::UnitZ()))) return found;
  const std::size_t m = std::min(2 * tries, ahead.size());
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = i * ahead.size() / m;
    std::vector<Eigen::Vector3d> dirs;
    const std::size_t next = std::min(j + 1, ahead.size() - 1), prev = j > 0 ? j - 1 : 0;
    const Eigen::Vector3d motion = ahead[next].translation() - ahead[prev].translation();
    if (motion.norm() > 1e-6) dirs.push_back(motion.normalized());
    for (const auto& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
                          Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, -1)})
      dirs.push_back(d);
    for (const auto& d : dirs)
      if (auto found = tryAt(extreme(ahead[j], d))) return found;
  }
  return std::nullopt;
}

}  // namespace tangle::manipulation
