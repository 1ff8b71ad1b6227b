// The object paths level 2 searches on, in the order it asks for them: the given one (a
// replan's rest), the stored roadmap's, a detour around a stretch the arms could not carry the
// object past, and a path through a stable placement where the object is put down.
#include "tangle/manipulation/PutDown.h"
#include "tangle/manipulation/detail/PlanningRun.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation::detail {

using util::format;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string grownNote(const object_planning::QueryResult& r) {
  return r.grew
             ? format(" (the roadmap grown in this scene by %zu vertices in %.1f s)", r.vertices_grown, r.grow_time_s)
             : std::string();
}

}  // namespace

object_planning::RoadmapQuery& PlanningRun::query() {
  if (!query_) {
    query_.emplace(roadmap_, *problem_.scene);
    frame_ = query_->fullSpace().frame();
    to_frame_ = frame_.inverse(Eigen::Isometry);
    query_settings_ = settings_.query;
    query_settings_.cancel = settings_.search.cancel;
  }
  return *query_;
}

// Within what is left of the planning time, growing included.
void PlanningRun::limitQuery(object_planning::QuerySettings& q) const {
  const double left = std::max(0.0, overall_ - elapsed());
  q.time_limit = std::min(settings_.query.time_limit, left);
  q.grow_time = std::min(settings_.query.grow_time, left);
}

object_planning::QueryResult PlanningRun::storedPath(std::uint32_t seed) {
  auto& q = query();
  query_settings_.seed = seed;
  limitQuery(query_settings_);
  const auto tq = Clock::now();
  auto r = q.query(object_planning::stopsIn(to_frame_, problem_), query_settings_);
  result_.plan.stats.object_planning_time_s += since(tq);
  return r;
}

bool PlanningRun::seen(const std::vector<geometry::Pose>& waypoints) const {
  return std::any_of(tried_.begin(), tried_.end(), [&](const std::vector<geometry::Pose>& w) {
    return w.size() == waypoints.size() &&
           std::equal(w.begin(), w.end(), waypoints.begin(),
                      [](const geometry::Pose& a, const geometry::Pose& b) { return a.isApprox(b, 1e-9); });
  });
}

// The stops (in the roadmap's frame) after the first `passed` vias: the vias left and the goal.
std::vector<geometry::Pose> PlanningRun::stopsAfter(std::size_t passed) const {
  std::vector<geometry::Pose> stops;
  for (std::size_t v = passed; v < problem_.via.size(); ++v) stops.push_back(to_frame_ * problem_.via[v]);
  stops.push_back(to_frame_ * problem_.goal);
  return stops;
}

ObjectPath PlanningRun::firstObjectPath() {
  query();  // made first: givenPath's lead-in is put in the roadmap's frame before it asks level 1
  ObjectPath first{givenPath().value_or(object_planning::QueryResult{}), {}};
  if (!first.query.success()) first.query = storedPath(settings_.seed);
  first_object_ = first;
  return first;
}

// The path given to try first, as it is where the scene leaves it free, else up to a few
// states before where it is blocked and level 1's path on from there.
std::optional<object_planning::QueryResult> PlanningRun::givenPath() {
  const auto& given = settings_.first_object_path;
  if (given.size() < 2) return std::nullopt;
  const auto tc = Clock::now();
  const auto check = object_planning::checkObjectPath(*problem_.scene, given);
  result_.plan.stats.object_planning_time_s += since(tc);
  object_planning::QueryResult r;
  r.status = object_planning::QueryStatus::Success;
  std::vector<geometry::Pose> lead = given;
  if (!check.valid) {
    // The lead-in kept before level 1 takes over: up to lead_in_back, times lead_in_growth, ...
    // states before the block (10, 30, 90, ...), and then back along the path that led to the start
    // (object_path_before, free where it was just executed) by as many (a state in a tight passage may reach no roadmap
    // vertex by a straight motion).
    std::vector<std::vector<geometry::Pose>> leads;
    const std::size_t first = std::max<std::size_t>(1, settings_.lead_in_back);
    const std::size_t growth = std::max<std::size_t>(2, settings_.lead_in_growth);
    for (std::size_t back = first;; back *= growth) {
      const std::size_t keep = check.segment > back ? check.segment - back : 0;
      leads.emplace_back(given.begin(), given.begin() + static_cast<std::ptrdiff_t>(keep + 1));
      if (keep == 0) break;
    }
    const auto& before = settings_.object_path_before;
    for (std::size_t back = first; before.size() > 1; back *= growth) {
      const std::size_t j = std::min(back, before.size() - 1);
      leads.emplace_back(before.rbegin(), before.rbegin() + static_cast<std::ptrdiff_t>(j + 1));
      if (j == before.size() - 1) break;
    }
    std::string why;
    bool found = false;
    for (const auto& candidate : leads) {
      if (Clock::now() > deadline_) break;
      if (candidate.size() > 1 && !object_planning::checkObjectPath(*problem_.scene, candidate).valid) continue;
      std::vector<geometry::Pose> stops = stopsAfter(viasPassed(candidate, problem_.via, settings_.validation));
      stops.insert(stops.begin(), to_frame_ * candidate.back());
      query_settings_.seed = settings_.seed;
      limitQuery(query_settings_);
      const auto tq = Clock::now();
      r = query().query(stops, query_settings_);
      result_.plan.stats.object_planning_time_s += since(tq);
      if ((found = r.success())) {
        lead = candidate;
        break;
      }
      why += (why.empty() ? "" : "; ") + format("from %zu states in: %s", candidate.size() - 1, r.reason.c_str());
    }
    report(format(
        "the given object path is blocked at state %zu (%s)%s", check.segment, check.reason.c_str(),
        found ? (format(": level 1 plans on after a lead-in of %zu states", lead.size() - 1) + grownNote(r)).c_str()
              : ("; level 1: " + why).c_str()));
    if (!found) return std::nullopt;
    r.dense.erase(r.dense.begin());  // the lead-in's last state again
  }
  std::vector<geometry::Pose> dense;
  for (const auto& p : lead) dense.push_back(to_frame_ * p);
  for (std::size_t i = 1; i < dense.size(); ++i) r.length += query().fullSpace().distance(dense[i - 1], dense[i]);
  dense.insert(dense.end(), r.dense.begin(), r.dense.end());
  r.dense = std::move(dense);
  r.waypoints.insert(r.waypoints.begin(), r.dense.front());
  if (check.valid) r.waypoints.push_back(r.dense.back());
  return r;
}

// Level 1 asked again: a path that routes around the stretch from `stuck` on (added to those
// routed around before); nothing when it has no other.
std::optional<ObjectPath> PlanningRun::detour(std::size_t stuck) {
  const std::size_t avoided = query_settings_.avoid.size();
  for (std::size_t k = stuck; k < path_.size() && k < stuck + settings_.avoid_states; k += settings_.avoid_step)
    query_settings_.avoid.push_back(to_frame_ * path_[k]);
  auto r = storedPath(settings_.seed + static_cast<std::uint32_t>(tried_.size()));
  if (r.success() && !seen(r.waypoints)) return ObjectPath{std::move(r), {}};
  query_settings_.avoid.resize(avoided);
  alsoTried(r.success() ? "level 1 has no other object path around it" : "no other object path (" + r.reason + ")");
  return std::nullopt;
}

// A path through a stable placement near where the grasps got stuck (at `stuck`): the path as
// it is up to the state before, from which the holding arm carries the object to the placement
// with a planned motion (a carry) and puts it down, then level 1's path from the placement
// through the stops not passed yet. Placements the holding hand reaches and some arm takes
// again, nearest first.
std::optional<ObjectPath> PlanningRun::throughPlacement(std::size_t stuck) {
  if (!lazy_ || put_down_paths_ >= settings_.put_down.max_paths || tried_.size() >= max_paths_ || path_.empty())
    return std::nullopt;
  ++put_down_paths_;
  const std::size_t k = std::min(stuck > 0 ? stuck - 1 : 0, path_.size() - 1);
  std::size_t from = 0, passed = 0;  // the vias the path passes by state k
  for (const auto& v : problem_.via) {
    while (from < path_.size() && !(path_[from].translation().isApprox(v.translation(), 1e-9) &&
                                    geometry::rotationAngle(path_[from], v) < 1e-6))
      ++from;
    if (from > k) break;
    ++passed;
  }
  const std::vector<geometry::Pose> stops = stopsAfter(passed);
  const auto t_place = Clock::now();
  const auto places = stablePlacements(*problem_.scene, path_[k], settings_.put_down);
  GraspReach reach(*model_, all_, settings_.put_down.reach_grasps, settings_.put_down.reach_ik_restarts,
                   settings_.seed);
  robot::RobotCollision collision(model_, *problem_.scene, path_[k]);
  Eigen::VectorXd rest = startConfiguration(*model_, problem_);
  if (!one_arm_) rest = model_->withState(problem_.rest_state, rest);
  robot::RobotData data;
  robot::forwardKinematics(*model_, rest, data);
  object_planning::QuerySettings qs = query_settings_;
  qs.grow_time = 0.0;  // one of many candidate placements: the next may be served as it is
  qs.avoid.clear();    // the stretch the old grasps could not pass: a new grasp carries it on
  std::size_t asked_of_level_1 = 0;
  std::string why;
  result_.plan.stats.object_planning_time_s += since(t_place);
  for (const auto& place : places) {
    if (asked_of_level_1 >= settings_.put_down.tried || Clock::now() > deadline_) break;
    if (std::any_of(put_down_places_.begin(), put_down_places_.end(), [&](const geometry::Pose& p) {
          return (p.translation() - place.pose.translation()).norm() < settings_.put_down.same_place_distance &&
                 geometry::rotationAngle(p, place.pose) < settings_.put_down.same_place_angle;
        }))
      continue;
    // The hand that carried the object farthest puts it down there, and an arm takes it again.
    const auto& holder = space_ ? space_->farthestHold() : std::nullopt;
    if (holder && !reach.reachesWith(*model_, collision, data, static_cast<std::size_t>(holder->arm), place.pose, rest,
                                     holder->grasp, /*opens=*/true))
      continue;
    bool reached = false;
    for (std::size_t a = 0; a < reach.arms().size() && !reached; ++a)
      reached = reach.reaches(*model_, collision, data, a, place.pose, rest);
    if (!reached) continue;
    put_down_places_.push_back(place.pose);
    ++asked_of_level_1;
    std::vector<geometry::Pose> legs = stops;
    legs.insert(legs.begin(), to_frame_ * place.pose);
    qs.seed = settings_.seed + static_cast<std::uint32_t>(tried_.size());
    qs.time_limit = std::min(settings_.query.time_limit, std::max(0.0, overall_ - elapsed()));
    const auto tq = Clock::now();
    auto r = query().query(legs, qs);
    result_.plan.stats.object_planning_time_s += since(tq);
    if (!r.success()) {
      why = "level 1 found no path through the placement (" + r.reason + ")";
      continue;
    }
    ObjectPath combined{r, {}};
    combined.query.dense.clear();
    for (std::size_t i = 0; i <= k; ++i) combined.query.dense.push_back(to_frame_ * path_[i]);
    combined.query.dense.insert(combined.query.dense.end(), r.dense.begin(), r.dense.end());
    combined.query.waypoints.insert(combined.query.waypoints.begin(), to_frame_ * path_.front());
    for (std::size_t i = 0; i < k; ++i)
      combined.query.length += query().fullSpace().distance(to_frame_ * path_[i], to_frame_ * path_[i + 1]);
    for (std::size_t c : carries_)
      if (c <= k) combined.carries.push_back(c);
    combined.carries.push_back(k + 1);
    alsoTried(
        format("a path that puts the object down %s (carried there from state %zu)", place.describe().c_str(), k));
    return combined;
  }
  if (why.empty())
    why = places.empty() ? format("no stable placement on a support face within %.2f m of state %zu",
                                  settings_.put_down.max_distance, k)
                         : format("none of %zu stable placements near state %zu that an arm reaches with a grasp",
                                  places.size(), k);
  alsoTried("no put-down: " + why);
  return std::nullopt;
}

}  // namespace tangle::manipulation::detail
