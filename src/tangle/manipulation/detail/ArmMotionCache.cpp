#include "tangle/manipulation/detail/ArmMotionCache.h"

#include <algorithm>
#include <utility>

namespace tangle::manipulation::detail {

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

arm_planning::ArmPlanResult outOfTime() {
  arm_planning::ArmPlanResult r;
  r.status = arm_planning::ArmPlanStatus::Timeout;
  r.reason = "the search's time is up";
  return r;
}

}  // namespace

ArmMotionCache::ArmMotionCache(robot::RobotCollision& collision, HeldObject& object,
                               const arm_planning::ArmPlanningSettings& settings, bool defer_certification,
                               plan::PlanStats& stats)
    : collision_(collision),
      object_(object),
      settings_(settings),
      defer_certification_(defer_certification),
      stats_(stats) {}

std::optional<arm_planning::ArmPlanningSettings> ArmMotionCache::settingsNow() const {
  const double left = std::chrono::duration<double>(deadline_ - Clock::now()).count();
  if (left <= 0) return std::nullopt;
  auto s = settings_;
  s.time_limit = std::min(s.time_limit, left);
  return s;
}

bool ArmMotionCache::same(const Call& a, const std::string& group, const Eigen::VectorXd& rest,
                          const Eigen::VectorXd& from, const Eigen::VectorXd& to) const {
  const auto& holds = object_.holds();
  return a.group == group && a.rest == rest && a.from == from && a.to == to && a.object == object_.pose().matrix() &&
         a.holds.size() == holds.size() &&
         std::equal(a.holds.begin(), a.holds.end(), holds.begin(),
                    [](const plan::Hold& x, const plan::Hold& y) { return x.arm == y.arm && x.grasp == y.grasp; });
}

arm_planning::ArmPlanResult ArmMotionCache::plan(const std::string& group, const Eigen::VectorXd& rest,
                                                 const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  const auto arm_settings = settingsNow();
  if (!arm_settings) return outOfTime();
  const geometry::Pose object = object_.pose();
  const auto& holds = object_.holds();
  // A call asked before in the same world (the other arm tucking at the start, before every
  // first grasp) is answered with the path found then: planned again, it costs as much and
  // finds a path no better.
  for (const auto& [call, path] : calls_)
    if (same(call, group, rest, from, to)) {
      arm_planning::ArmPlanResult r;
      r.status = arm_planning::ArmPlanStatus::Success;
      r.path = path;
      if (defer_certification_) unchecked_.push_back({group, rest, r.path, holds, object});
      return r;
    }
  const auto t0 = Clock::now();
  auto s = *arm_settings;
  if (defer_certification_) s.certify_resolution = 0;
  arm_planning::ArmPlanner planner(collision_, group, rest, s);
  auto r = planner.plan(from, to);
  if (defer_certification_ && r.success()) unchecked_.push_back({group, rest, r.path, holds, object});
  if (r.success()) calls_.push_back({{group, rest, from, to, holds, object.matrix()}, r.path});
  ++stats_.arm_planner_calls;
  stats_.arm_planning_time_s += since(t0);
  return r;
}

arm_planning::ArmPlanResult ArmMotionCache::straight(const std::string& group, const Eigen::VectorXd& rest,
                                                     const Eigen::VectorXd& from, double distance) {
  const auto arm_settings = settingsNow();
  if (!arm_settings) return outOfTime();
  const auto t0 = Clock::now();
  arm_planning::ArmPlanner planner(collision_, group, rest, *arm_settings);
  auto r = planner.straight(from, distance);
  ++stats_.arm_planner_calls;
  stats_.ik_calls += r.path.size();
  stats_.arm_planning_time_s += since(t0);
  return r;
}

std::vector<UncheckedPath> ArmMotionCache::takeUnchecked() { return std::exchange(unchecked_, {}); }

std::optional<Failure> ArmMotionCache::certify(const std::vector<UncheckedPath>& paths) {
  const auto t0 = Clock::now();
  std::optional<Failure> failed;
  for (const auto& job : paths) {
    object_.place(job.holds, job.resting);
    arm_planning::ArmPlanner planner(collision_, job.group, job.rest, settings_);
    bool ok = true;
    for (std::size_t i = 1; i < job.path.size() && ok; ++i)
      ok = planner.checkMotion(job.path[i - 1], job.path[i], settings_.certify_resolution);
    if (!ok) {
      failed = Failure::of(Action::Certify, Cause::Grazes);
      failed->arm = job.group;
      failed->value = settings_.certify_resolution;
      break;
    }
  }
  stats_.arm_planning_time_s += since(t0);
  return failed;
}

}  // namespace tangle::manipulation::detail
