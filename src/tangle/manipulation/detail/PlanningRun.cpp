#include "tangle/manipulation/detail/PlanningRun.h"

#include <algorithm>
#include <stdexcept>

#include "tangle/object_planning/Planners.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation::detail {

using util::format;

namespace {

// The problem may leave where the robot stands to the planner (its bounds over the settings').
RobotPlacementSettings placementSettings(const ManipulationSettings& settings, const scene::Problem& problem) {
  RobotPlacementSettings placing = settings.placement;
  if (const auto& spec = problem.robot_placement) {
    placing.search = placing.search || spec->search;
    if (spec->max_shift) placing.max_shift = *spec->max_shift;
    if (spec->max_turn) placing.max_turn = *spec->max_turn;
    if (!spec->joints.empty()) placing.joints = spec->joints;
  }
  if (settings.start_hold) placing.search = false;  // it holds the object: it stays where it stands
  return placing;
}

}  // namespace

PlanningRun::PlanningRun(const scene::Problem& asked, std::shared_ptr<const robot::RobotModel> model,
                         const GraspSet& grasps, std::shared_ptr<const object_planning::Roadmap> roadmap,
                         const ManipulationSettings& settings, const ProgressFn& progress)
    : ompl_seed_lock_(object_planning::omplSeedMutex()),
      asked_(asked),
      problem_(asked),
      model_(model->placedAt(asked.robotPose())),
      given_grasps_(grasps),
      settings_(settings),
      progress_(progress),
      t0_(Clock::now()),
      roadmap_(std::move(roadmap)),
      placing_(placementSettings(settings, asked)) {
  // OMPL's planners draw their seeds from its process-wide generator when they are made: reset
  // here (under ompl_seed_lock_, so no other call draws from it meanwhile), every planner of
  // this call follows the call's seed.
  object_planning::seedOmpl(settings.seed);
  auto& plan = result_.plan;
  plan.problem = problem_.name;
  plan.robot = model_->name();
  for (const auto& v : model_->variables()) plan.variables.push_back(v.name);
  plan.strategy = toString(settings.search.strategy);
  plan.seed = settings.seed;
  overall_ = std::min(settings.search.time_limit, problem_.time_limit);
  deadline_ = t0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(overall_));
  lazy_ = settings.search.strategy == Strategy::Lazy;
  max_paths_ = lazy_ ? std::max<std::size_t>(1, settings.max_object_paths) : 1;
  one_arm_ = robot::grippingArms(*model_).size() < 2;
  used_ = settings;
  used_.follow.ik.seed = settings.seed;
  grasp_rounds_ = !lazy_ || settings.more_grasps == 0 ? 0 : settings.more_grasp_rounds;
}

ManipulationResult PlanningRun::done(ManipulationStatus status, std::string reason) {
  result_.status = status;
  result_.reason = std::move(reason);
  result_.plan.stats.total_time_s = elapsed();
  return result_;
}

std::optional<std::string> PlanningRun::badStart() const {
  const auto& model = *model_;
  const auto& problem = problem_;
  try {
    const Eigen::VectorXd start = startConfiguration(model, problem);
    if (!model.withinLimits(start)) return "the robot's start configuration is outside its joint limits";
    robot::RobotCollision check(model_, *problem.scene, problem.start);
    if (const auto& hold = settings_.start_hold) {
      // Held: the object rides with the holding hand, which may touch it.
      const auto arms = robot::grippingArms(model);
      const auto arm =
          std::find_if(arms.begin(), arms.end(), [&](const robot::GripperArm& a) { return a.group == hold->arm; });
      const auto g = std::find_if(given_grasps_.grasps.begin(), given_grasps_.grasps.end(),
                                  [&](const Grasp& x) { return x.name == hold->grasp; });
      if (arm == arms.end())
        return "the arm holding the object at the start, '" + hold->arm + "', is no gripping arm of robot " +
               model.name();
      if (g == given_grasps_.grasps.end())
        return "the grasp holding the object at the start, '" + hold->grasp + "', is not in the grasp set";
      const auto& group = model.group(arm->group);
      const geometry::Pose held = robot::tipPose(model, group, start) * g->object_T_tool.inverse(Eigen::Isometry);
      const double off = (held.translation() - problem.start.translation()).norm(),
                   turned = geometry::rotationAngle(held, problem.start);
      if (off > settings_.validation.position_tolerance || turned > settings_.validation.angle_tolerance)
        return format("%s with grasp %s does not hold the object at the problem's start (%.2f mm, %.2f deg off)",
                      arm->group.c_str(), g->name.c_str(), 1e3 * off, turned * 180.0 / M_PI);
      check.attachObject(group.tip_link, g->object_T_tool.inverse(Eigen::Isometry), arm->gripper_links);
    }
    check.setPositions(start);
    if (const auto c = check.firstContact())
      return "the robot's start configuration is in collision: " + c->a + " touches " + c->b;
  } catch (const std::out_of_range& e) {
    return std::string("robot start: ") + e.what();
  }
  return std::nullopt;
}

std::optional<std::string> PlanningRun::placeRobot(const ObjectPath& object) {
  auto& plan = result_.plan;
  std::vector<geometry::Pose> dense;
  for (const auto& p : object.query.dense) dense.push_back(frame_ * p);
  try {
    placement_ = searchRobotPlacement(problem_, *model_, given_grasps_, dense, placing_, settings_.seed);
  } catch (const std::invalid_argument& e) {
    return std::string("robot placement: ") + e.what();
  }
  plan.stats.ik_calls += placement_.ik_calls;
  plan.stats.placement = placement_.summary();
  report(plan.stats.placement);
  if (placement_.moved()) {
    problem_ = placedProblem(problem_, placement_.chosen);
    model_ = model_->placedAt(problem_.robotPose());
  }
  if (const auto bad = badStart()) return *bad + " (" + plan.stats.placement + ")";
  return std::nullopt;
}

bool PlanningRun::moveToNextPlacement() {
  if (!placement_.moved() || placement_used_ + 1 >= placement_.ranked.size()) return false;
  const auto& other = placement_.ranked[++placement_used_];
  problem_ = placedProblem(asked_, other);
  model_ = model_->placedAt(problem_.robotPose());
  if (badStart()) return false;
  note("the robot moved to placement " + std::to_string(placement_used_ + 1) + " of " +
       std::to_string(placement_.ranked.size()) + ": " + other.describe());
  result_.plan.stats.placement = placement_.summary() + "; level 2 dead-ended there, so it stands at placement " +
                                 std::to_string(placement_used_ + 1) + ": " + other.describe();
  report(result_.plan.stats.placement);
  tried_.clear();
  query_settings_.avoid.clear();
  next_.reset();
  again_ = false;
  return true;
}

bool PlanningRun::searchOn(const ObjectPath& object) {
  auto& plan = result_.plan;
  if (!again_) {
    tried_.push_back(object.query.waypoints);
    plan.stats.object_paths = tried_.size();
    path_.clear();
    for (const auto& p : object.query.dense) path_.push_back(frame_ * p);
    carries_ = object.carries;
    report(format("object path %zu: %zu states, %.3f m", tried_.size(), path_.size(), object.query.length) +
           (object.query.grew ? format(" (the roadmap grown in this scene by %zu vertices in %.1f s)",
                                       object.query.vertices_grown, object.query.grow_time_s)
                              : std::string()));
  }
  again_ = false;
  // Level 2: grasps along it. A stall asks for what to try next (more grasps, a path around
  // the stretch); the search ends for it only when there is something.
  SearchSettings search = settings_.search;
  search.initial_hold = initial_hold_;
  space_ = std::make_unique<HandoverSpace>(model_, problem_, all_, path_, used_, progress_, plan.stats, carries_);
  search.time_limit = std::max(0.0, overall_ - elapsed());
  std::size_t idle = 0;  // stalls in a row with nothing left to try
  if (lazy_) {
    search.stall_take_overs = settings_.stall_take_overs;
    search.on_stall = [&](std::size_t farthest) {
      if (prepareNext(std::min(farthest + 1, path_.size() - 1))) return true;
      return settings_.idle_stalls > 0 && ++idle >= settings_.idle_stalls;
    };
  }
  // A hair after the search's own deadline, so that the search, not an arm motion cut short,
  // is what notices the time is up (and says Timeout rather than "no sequence").
  space_->setDeadline(deadline_ + std::chrono::milliseconds(2));
  searched_grasps_ = all_.grasps.size();
  found_ = searchGrasps(*space_, search);
  const auto arms = robot::grippingArms(*model_);
  for (const auto& a : found_.attempts)
    result_.attempts.push_back({tried_.size(), a.kind, arms[static_cast<std::size_t>(a.arm)].group,
                                all_.grasps[a.grasp].name, a.at, a.reach, a.ok, a.failure});
  plan.stats.backtracks += found_.backtracks;
  report(format("grasp search on path %zu: %zu take-overs, at most %zu in a row without progress", tried_.size(),
                found_.take_overs, found_.longest_stall));
  return found_.success();
}

// What to try after a stall or dead end at `stuck`: more grasps first, then another path
// (one through a placement to put the object down: first with one arm, last with two).
bool PlanningRun::prepareNext(std::size_t stuck) {
  if (rounds_done_ == 0 && grasp_rounds_ > 0 && addGeneratedGrasps()) return again_ = true;
  if (one_arm_ || tried_.size() >= max_paths_)
    if ((next_ = throughPlacement(stuck))) return true;
  if (tried_.size() < max_paths_ && (next_ = detour(stuck))) return true;
  if (!one_arm_ && (next_ = throughPlacement(stuck))) return true;
  return rounds_done_ < grasp_rounds_ && addGeneratedGrasps() && (again_ = true);
}

bool PlanningRun::tryNext(ObjectPath& object) {
  const std::size_t stuck = std::min(found_.farthest + 1, path_.size() - 1);
  const std::string blocked = space_->blockedAt(stuck);
  const bool timeout = found_.status == SearchStatus::Timeout;
  note(format("path %zu (%zu states, %zu grasps): %s at state %zu%s", tried_.size(), path_.size(), searched_grasps_,
              found_.stalled ? "stalled"
              : timeout      ? "out of time"
                             : "dead end",
              stuck, blocked.empty() ? "" : (", " + blocked).c_str()));
  const bool more = !timeout && (next_ || again_ || prepareNext(stuck));  // a timeout: the time is up (or cancelled)
  if (!then_.empty()) note(then_);
  then_.clear();
  also_tried_.clear();
  // Nothing left where the robot stands: the next best placement, the object paths afresh.
  if (!more && !timeout && moveToNextPlacement()) {
    object = *first_object_;
    return true;
  }
  if (!more) return false;
  report(format("the arms cannot carry the object past state %zu of path %zu%s: %s", stuck, tried_.size(),
                blocked.empty() ? "" : (" (" + blocked + ")").c_str(),
                again_ ? "more grasps" : "level 1 routes around it"));
  if (next_) {
    object = std::move(*next_);
    next_.reset();
  }
  return true;
}

ManipulationResult PlanningRun::failed() {
  if (found_.status == SearchStatus::Timeout)
    return done(ManipulationStatus::Timeout,
                (settings_.search.cancel && settings_.search.cancel->load()
                     ? std::string("cancelled")
                     : format("no sequence of grasps found within the time limit (%.1f s)", overall_)) +
                    ": " + history_);
  if (found_.stalled)
    return done(ManipulationStatus::NoGraspSequence,
                format("no chain of grasps carried the object farther in %zu take-overs, and nothing is left to try: ",
                       settings_.stall_take_overs * settings_.idle_stalls) +
                    history_);
  return done(ManipulationStatus::NoGraspSequence, "every sequence of grasps ends in a dead end: " + history_);
}

void PlanningRun::note(const std::string& text) {
  if (text == last_note_) return;  // asked again at a later stall, answered the same
  history_ += (history_.empty() ? "" : "; ") + text;
  last_note_ = text;
}

void PlanningRun::alsoTried(const std::string& text) {
  if (std::find(also_tried_.begin(), also_tried_.end(), text) != also_tried_.end()) return;
  also_tried_.push_back(text);
  then_ += (then_.empty() ? "" : "; ") + text;
}

}  // namespace tangle::manipulation::detail
