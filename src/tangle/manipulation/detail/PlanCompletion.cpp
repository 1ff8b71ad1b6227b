// The plan along the chain of grasps found: its segments, the grasps it uses, its stats; timed
// for a controller and checked by the independent validator before it is called a success.
#include <set>

#include "tangle/manipulation/detail/PlanningRun.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation::detail {

using util::format;

ManipulationResult PlanningRun::complete() {
  auto& plan = result_.plan;
  const auto& chain = found_.chain;
  const auto arms = robot::grippingArms(*model_);
  plan.robot_pose = problem_.robotPose();
  plan.segments = space_->assemble(chain);
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const std::size_t g = chain[i].grasp;
    if (g < own_grasps_ && !(g < stopped_.size() && stopped_[g])) continue;  // the grasp file's, as it is
    const auto& grasp = all_.grasps[g];
    if (std::none_of(plan.grasps.begin(), plan.grasps.end(),
                     [&](const plan::PlanGrasp& x) { return x.name == grasp.name; }))
      plan.grasps.push_back({grasp.name, grasp.object_T_tool, all_.closedFor(grasp)});
  }
  plan.stats.grasps = chain.size() - 1;
  plan.stats.grasp_switches = plan.stats.grasps - 1;
  for (std::size_t i = 2; i < chain.size(); ++i) plan.stats.put_downs += space_->restsAt(chain[i].at);
  for (std::size_t i = 1; i < chain.size(); ++i)
    plan.stats.grasp_sequence.push_back(arms[static_cast<std::size_t>(chain[i].arm)].group + ":" +
                                        all_.grasps[chain[i].grasp].name + "@" + std::to_string(chain[i].at));
  const plan::Plan untimed = plan;
  std::set<std::size_t> exact = trajectory::timePlan(plan, *model_, settings_.timing);
  auto result = done(ManipulationStatus::Success, "");
  if (!settings_.validate) return result;
  // A success is a plan the independent validator accepts; one it rejects is a planner bug,
  // reported as such with what the validator found, never as a success. The smooth curves of
  // the timing leave the straight moves the search checked: a segment where the validator
  // finds anything stops at each waypoint instead (exactly those moves), until none is left.
  const auto tv = Clock::now();
  auto checks = settings_.validation;
  if (checks.threads == 0) checks.threads = settings_.threads;  // as many as the planning's
  for (;;) {
    result.validation = validation::validatePlan(result.plan, asked_, model_, checks);
    if (result.validation.valid() || settings_.timing.timing != trajectory::Timing::TimeOptimal) break;
    const std::size_t before = exact.size();
    for (const auto& v : result.validation.violations)
      for (std::size_t i = 0; i < result.plan.segments.size(); ++i) {
        const auto& ws = result.plan.segments[i].waypoints;
        if (!ws.empty() && v.time >= ws.front().time - 1e-9 && v.time <= ws.back().time + 1e-9) exact.insert(i);
      }
    if (exact.size() == before) break;
    report(
        format("timing: %zu segments stop at each waypoint instead of the smooth curve, where the validator found "
               "%zu violations (the first at t = %.3f s: %s)",
               exact.size(), result.validation.violation_count, result.validation.violations.front().time,
               result.validation.violations.front().message.c_str()));
    const auto stats = result.plan.stats;
    result.plan = untimed;
    result.plan.stats = stats;
    exact = trajectory::timePlan(result.plan, *model_, settings_.timing, exact);
  }
  result.plan.stats.validation_time_s = std::chrono::duration<double>(Clock::now() - tv).count();
  result.plan.stats.stopping_segments = exact.size();
  if (const auto& verdict = result.validation; !verdict.valid()) {
    const auto& v = verdict.violations.front();
    result.status = ManipulationStatus::InvalidPlan;
    result.reason = format(
        "the planned plan fails the independent validator (a planner bug): %zu violations, the first at t = %.3f s: "
        "%s: %s",
        verdict.violation_count, v.time, v.kind.c_str(), v.message.c_str());
  }
  return result;
}

}  // namespace tangle::manipulation::detail
