#include "tangle/manipulation/ManipulationPlanner.h"

#include <array>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <deque>
#include <exception>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>
#include <tuple>
#include <utility>

#include "tangle/manipulation/PutDown.h"
#include "tangle/manipulation/TakeOverSteps.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/scene/SceneError.h"
#include "tangle/util/Format.h"
#include "tangle/validation/PlanValidator.h"

namespace tangle::manipulation {

const char* toString(ManipulationStatus status) {
  switch (status) {
    case ManipulationStatus::Success:
      return "success";
    case ManipulationStatus::BadInput:
      return "bad_input";
    case ManipulationStatus::NoObjectPath:
      return "no_object_path";
    case ManipulationStatus::NoGraspSequence:
      return "no_grasp_sequence";
    case ManipulationStatus::Timeout:
      return "timeout";
    case ManipulationStatus::InvalidPlan:
      return "invalid_plan";
  }
  return "unknown";
}

std::size_t viasPassed(const std::vector<geometry::Pose>& poses, const std::vector<geometry::Pose>& via,
                       const validation::ValidationSettings& tolerances) {
  std::size_t passed = 0, w = 0;
  while (passed < via.size()) {
    while (w < poses.size() &&
           !((poses[w].translation() - via[passed].translation()).norm() <= tolerances.position_tolerance &&
             geometry::rotationAngle(poses[w], via[passed]) <= tolerances.angle_tolerance))
      ++w;
    if (w == poses.size()) break;
    ++passed;
  }
  return passed;
}

Eigen::VectorXd startConfiguration(const robot::RobotModel& model, const scene::Problem& problem) {
  Eigen::VectorXd q = model.neutral();
  if (!problem.robot_start.state.empty()) q = model.withState(problem.robot_start.state, q);
  return model.withValues(problem.robot_start.joints, q);
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using util::format;

// What level 1 grew for a path, for the progress line.
std::string grownNote(const object_planning::QueryResult& r) {
  return r.grew
             ? format(" (the roadmap grown in this scene by %zu vertices in %.1f s)", r.vertices_grown, r.grow_time_s)
             : std::string();
}

// The geometry behind the search: the robot, the scene and the object path.
class HandoverSpace final : public SearchSpace {
 public:
  // `carries`: path states the object gets to from the state before by the holding arm's
  // planned motion, not along the path: where level 1's path through a placement begins (the
  // object is put down there, PutDown.h).
  HandoverSpace(std::shared_ptr<const robot::RobotModel> model, const scene::Problem& problem, const GraspSet& grasps,
                std::vector<geometry::Pose> path, const ManipulationSettings& settings, const ProgressFn& progress,
                plan::PlanStats& stats, std::vector<std::size_t> carries = {})
      : model_(model->placedAt(problem.robotPose())),  // where the problem says the robot stands
        problem_(problem),
        grasps_(grasps),
        path_(std::move(path)),
        settings_(settings),
        progress_(progress),
        stats_(stats),
        arms_(robot::grippingArms(*model_)),
        collision_(model_, *problem.scene, path_.front()),
        rests_(restingStates(*problem.scene, path_, settings.put_down)) {
    if (arms_.empty())
      throw std::invalid_argument("manipulation planning needs an arm with a gripper; robot " + model_->name() +
                                  " has none");
    for (std::size_t j : carries) {
      if (j == 0 || j >= path_.size())
        throw std::invalid_argument("a carried put-down at path state " + std::to_string(j) + " of " +
                                    std::to_string(path_.size()));
      rests_[j] = true;  // a placement: stable by construction
      pieces_.emplace(j, std::vector<geometry::Pose>(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(j)));
    }
    // The paper strategy plans the take-over of every grasp that holds; the arm paths of those
    // it follows are certified when it does (confirm), not all of them as they are planned.
    defer_certification_ = settings_.search.strategy == Strategy::Paper && settings_.arm.certify_resolution > 0;
    start_ = startConfiguration(*model_, problem_);
    tucked_ = model_->withState(problem_.rest_state, start_);
    object_.emplace(*model_, arms_, grasps_, collision_);
    steps_.emplace(model_, arms_, grasps_, collision_, *object_, motions_, tucked_);
    for (const auto& arm : arms_) {
      moved_by_arm_.push_back(robot::linksMovedBy(*model_, model_->group(arm.group)));
      fixed_to_tool_.push_back(robot::linksFixedToTip(*model_, model_->group(arm.group)));
    }
    threads_ = settings_.threads > 0 ? settings_.threads : std::max(1u, std::thread::hardware_concurrency());
    stats_.threads = threads_;
    nodes_.push_back(Node{});  // the root: the robot at its start, the object resting at the path's start
    nodes_.back().q = start_;
  }

  /// Arm motions planned after this get no more time than is left until it.
  void setDeadline(Clock::time_point deadline) { deadline_ = deadline; }

  [[nodiscard]] std::size_t pathStates() const override { return path_.size(); }
  [[nodiscard]] int arms() const override { return static_cast<int>(arms_.size()); }
  [[nodiscard]] std::size_t grasps() const override { return grasps_.grasps.size(); }
  [[nodiscard]] bool restsAt(std::size_t state) const override { return state < rests_.size() && rests_[state]; }
  /// The take-over planned so far whose grasp carries the object farthest.
  [[nodiscard]] const std::optional<Candidate>& farthestHold() const { return farthest_; }

  std::size_t followLength(const SearchNode& from, int arm, std::size_t grasp, std::size_t at) override {
    const auto key = std::make_tuple(from.id, arm, grasp, at);
    if (const auto it = follows_.find(key); it != follows_.end()) return it->second.followed;
    const auto t0 = Clock::now();
    FollowResult f = measureFollow(collision_, from, arm, grasp, at,
                                   [&](std::size_t attempt, const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) {
                                     auto& known = raw_follows_[std::make_tuple(arm, grasp, at, attempt)];
                                     if (const FollowResult* hit = knownFollow(known, rest)) {
                                       FollowResult copy = *hit;
                                       copy.ik_calls = 0;  // counted when it was computed
                                       return copy;
                                     }
                                     auto g = followFrom(collision_, arm, grasp, at, rest, seed);
                                     known.emplace_back(rest, g);
                                     return g;
                                   });
    stats_.following_time_s += since(t0);
    stats_.ik_calls += f.ik_calls;
    ++stats_.follow_calls;
    const std::size_t n = f.followed;
    follows_.emplace(key, std::move(f));
    return n;
  }

  // The follows the search is about to ask for, computed at once on every core: each on a
  // collision model of its own, none writing anything shared; the follows found are then
  // stored in the order asked, so followLength() answers as if it had computed them itself.
  void prepareFollows(const SearchNode& from, std::size_t at,
                      const std::vector<std::pair<int, std::size_t>>& asked) override {
    std::vector<std::pair<int, std::size_t>> todo;
    for (const auto& [arm, grasp] : asked)
      if (!follows_.count(std::make_tuple(from.id, arm, grasp, at))) todo.emplace_back(arm, grasp);
    const std::size_t threads = std::min(todo.size(), threads_);
    if (threads < 2) return;
    const auto t0 = Clock::now();
    struct Fresh {
      std::size_t attempt;
      Eigen::VectorXd rest;
      FollowResult follow;
    };
    struct Job {
      std::vector<Fresh> fresh;
      std::exception_ptr error;
    };
    std::vector<Job> jobs(todo.size());
    while (workers_.size() < threads)
      workers_.push_back(std::make_unique<robot::RobotCollision>(model_, *problem_.scene, path_.front()));
    std::atomic<std::size_t> next{0};
    auto work = [&](robot::RobotCollision& collision) {
      for (std::size_t i; (i = next.fetch_add(1)) < todo.size();) {
        const int arm = todo[i].first;  // plain names: a lambda below uses them
        const std::size_t grasp = todo[i].second;
        Job& job = jobs[i];
        try {
          (void)measureFollow(collision, from, arm, grasp, at,
                              [&](std::size_t attempt, const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) {
                                if (const auto it = raw_follows_.find(std::make_tuple(arm, grasp, at, attempt));
                                    it != raw_follows_.end())
                                  if (const FollowResult* hit = knownFollow(it->second, rest)) return *hit;
                                job.fresh.push_back({attempt, rest, followFrom(collision, arm, grasp, at, rest, seed)});
                                return job.fresh.back().follow;
                              });
        } catch (...) {
          job.error = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(*workers_[t]));
    work(*workers_[0]);
    for (auto& t : pool) t.join();
    for (std::size_t i = 0; i < todo.size(); ++i) {
      if (jobs[i].error) std::rethrow_exception(jobs[i].error);
      for (auto& x : jobs[i].fresh) {
        stats_.ik_calls += x.follow.ik_calls;
        x.follow.ik_calls = 0;  // counted here: followLength() finds it known
        raw_follows_[std::make_tuple(todo[i].first, todo[i].second, at, x.attempt)].emplace_back(std::move(x.rest),
                                                                                                 std::move(x.follow));
      }
    }
    stats_.following_time_s += since(t0);
  }

  std::optional<std::size_t> takeOver(const SearchNode& from, const Candidate& c) override {
    const auto& f = follows_.at(std::make_tuple(from.id, c.arm, c.grasp, c.at));
    const auto& info = arms_[static_cast<std::size_t>(c.arm)];
    const Grasp& grasp = grasps_.grasps[c.grasp];
    pending_.clear();
    const bool root = from.arm < 0;
    const bool put_down = !root && restsAt(c.at);
    std::vector<plan::Segment> segments;
    // A put-down at the state after the holding arm's reach: that arm carries the object there.
    const bool carry = !root && c.at > lastHeld(from);
    Eigen::VectorXd q = stateAt(from, carry ? lastHeld(from) : c.at);
    std::vector<plan::Hold> old_hold;
    if (!root) old_hold.push_back({arms_[static_cast<std::size_t>(from.arm)].group, grasps_.grasps[from.grasp].name});
    auto fail = [&](const std::string& why) -> std::optional<std::size_t> {
      report(format("  %s %s at state %zu%s: %s", info.group.c_str(), grasp.name.c_str(), c.at,
                    put_down ? " (put down)" : "", why.c_str()));
      last_failure_ = why;
      auto& known = failed_take_overs_[c.at];
      ++known.first;
      known.second = why;
      return std::nullopt;
    };
    auto add = [&](StepResult& step) {
      for (auto& s : step.segments) segments.push_back(std::move(s));
    };
    object_->place(old_hold, path_[c.at]);

    // Where the object rests, the holding hand puts it down (it stays where the hand leaves
    // it), lets go and backs off; it tucks away unless it takes the object again itself.
    if (put_down) {
      if (carry) {
        auto moved = carryTo(from, c.at, q, old_hold);
        if (!moved) return fail(last_carry_failure_);
        segments.push_back(std::move(*moved));
      }
      object_->place({}, object_->poseAt(q, old_hold));
      old_hold.clear();
      if (auto r = steps_->release(from.arm, q, {}); r.ok())
        add(r);
      else
        return fail("its fingers cannot open where it puts the object down without touching something");
      if (auto r = steps_->retreat(from.arm, q, {}); r.ok())
        add(r);
      else
        return fail("the hand cannot back off from the object it put down: " + r.reason);
      if (c.arm != from.arm) {
        if (auto r = steps_->transit(from.arm, q, tucked_, {}); r.ok())
          add(r);
        else
          return fail("the arm that put it down cannot tuck away: " + r.reason);
      }
    }

    // At the start: the other arms tuck away and every gripper opens.
    if (root) {
      for (int other = 0; other < arms(); ++other) {
        if (other == c.arm) continue;
        if (auto r = steps_->tuck(other, q, {}); r.ok())
          add(r);
        else
          return fail("tucking " + arms_[static_cast<std::size_t>(other)].group + ": " + r.reason);
      }
      for (int a = 0; a < arms(); ++a) {
        if (auto r = steps_->open(a, q, {}); r.ok())
          add(r);
        else
          return fail("the gripper of " + arms_[static_cast<std::size_t>(a)].group + " cannot open where it starts");
      }
    } else if (auto r = steps_->open(c.arm, q, old_hold); r.ok()) {
      add(r);
    } else {
      return fail("its gripper cannot open where it waits");
    }

    // The approach, found backwards (a straight retreat from the grasp along the tool's axis),
    // and the transit to where it starts; the fingers close.
    if (auto r = steps_->approach(c.arm, q, f.arm.front(), old_hold); r.ok())
      add(r);
    else
      return fail(r.reason);
    if (auto r = steps_->close(c.arm, grasp, q, old_hold); r.ok())
      add(r);
    else
      return fail("its fingers cannot close on the object without touching something else");
    const std::vector<plan::Hold> new_hold{{info.group, grasp.name}};

    // The old arm lets go, backs off along its own approach axis and tucks away.
    if (!root && !put_down) {
      const auto& old_info = arms_[static_cast<std::size_t>(from.arm)];
      if (auto r = steps_->release(from.arm, q, new_hold); r.ok())
        add(r);
      else
        return fail("the old arm's fingers cannot open without touching something");
      if (auto r = steps_->retreat(from.arm, q, new_hold); r.ok())
        add(r);
      else
        return fail("the old arm cannot back off: " + r.reason);
      if (auto away = steps_->transit(from.arm, q, tucked_, new_hold); away.ok()) {
        add(away);
      } else if (const auto why = clearOfFollow(q, info, new_hold, c.at, f); !why.empty()) {
        return fail("the old arm cannot tuck away: " + away.reason + "; nor stay where it backed off: " + why);
      } else {
        report(
            format("  %s stays where it backed off at state %zu: it cannot tuck away (%s), and %s's follow passes it",
                   old_info.group.c_str(), c.at, away.reason.c_str(), info.group.c_str()));
      }
    }

    Node node;
    node.q = q;
    node.segments = std::move(segments);
    node.follow = &f;
    node.arm = c.arm;
    node.grasp = c.grasp;
    node.at = c.at;
    node.unchecked = std::move(pending_);
    pending_.clear();
    nodes_.push_back(std::move(node));
    if (!farthest_ || c.reach > farthest_->reach) farthest_ = c;
    report(format("%s %s takes the object at state %zu and can carry it to state %zu of %zu", info.group.c_str(),
                  grasp.name.c_str(), c.at, c.reach - 1, path_.size() - 1));
    return nodes_.size() - 1;
  }

  std::optional<std::pair<std::size_t, std::size_t>> startHeld(int arm, std::size_t grasp_index) override {
    const auto& info = arms_[static_cast<std::size_t>(arm)];
    const auto& g = model_->group(info.group);
    // The follow from where the arm is, the other arms tucked and open as they will be. Its
    // first state is the arm's own values: IK there may have come out elsewhere (whole turns of
    // a continuous joint, another branch of a redundant arm), and the follow is kept only as
    // far as it goes on from the arm's values without a jump.
    Eigen::VectorXd rest = start_;
    for (int other = 0; other < arms(); ++other) {
      if (other == arm) continue;
      tuck(rest, other);
      rest[arms_[static_cast<std::size_t>(other)].finger] = grasps_.finger_open;
    }
    const Eigen::VectorXd now = robot::groupValues(g, start_);
    const auto t0 = Clock::now();
    collision_.detachObject();
    FollowResult& f =
        held_follows_.emplace_back(followPath(collision_, info.group, info.gripper_links, grasps_.grasps[grasp_index],
                                              path_, 0, rest, now, settings_.follow, deadline_));
    stats_.following_time_s += since(t0);
    stats_.ik_calls += f.ik_calls;
    ++stats_.follow_calls;
    if (!f.arm.empty()) {
      for (std::size_t i = 0; i < g.variables.size(); ++i) {
        if (!model_->variables()[static_cast<std::size_t>(g.variables[i])].continuous) continue;
        const auto e = static_cast<Eigen::Index>(i);
        const double turns = std::round((now[e] - f.arm.front()[e]) / (2.0 * M_PI));
        if (turns != 0.0)
          for (auto& x : f.arm) x[e] += turns * 2.0 * M_PI;
      }
      f.arm.front() = now;
      std::size_t kept = 1;
      while (kept < f.arm.size() &&
             (f.arm[kept] - f.arm[kept - 1]).cwiseAbs().maxCoeff() <= settings_.follow.max_joint_jump)
        ++kept;
      if (kept < f.arm.size()) {
        f.arm.resize(kept);
        f.complete = false;
        f.reason = "state " + std::to_string(kept) + ": the follow from where the arm is jumps";
      }
      f.followed = f.arm.size();
    }
    const Grasp& grasp = grasps_.grasps[grasp_index];
    const std::vector<plan::Hold> hold{{info.group, grasp.name}};
    pending_.clear();
    Eigen::VectorXd q = start_;
    std::vector<plan::Segment> segments;
    object_->place(hold, path_[0]);
    // The other arms open their hands and tuck away, as the follow was measured with them.
    for (int other = 0; other < arms(); ++other) {
      if (other == arm) continue;
      const auto& oa = arms_[static_cast<std::size_t>(other)];
      auto open = steps_->open(other, q, hold);
      if (!open.ok()) {
        report("  the gripper of " + oa.group + " cannot open where it is");
        return std::nullopt;
      }
      auto tuck = steps_->tuck(other, q, hold);
      if (!tuck.ok()) {
        report("  tucking " + oa.group + " while " + info.group + " holds the object: " + tuck.reason);
        return std::nullopt;
      }
      for (auto* step : {&open, &tuck})
        for (auto& s : step->segments) segments.push_back(std::move(s));
    }
    Node node;
    node.q = q;
    node.segments = std::move(segments);
    node.follow = &f;
    node.arm = arm;
    node.grasp = grasp_index;
    node.at = 0;
    node.held_at_start = true;
    node.unchecked = std::move(pending_);
    pending_.clear();
    nodes_.push_back(std::move(node));
    report(format("%s %s holds the object where it starts and can carry it to state %zu of %zu", info.group.c_str(),
                  grasp.name.c_str(), f.followed > 0 ? f.followed - 1 : 0, path_.size() - 1));
    return std::make_pair(nodes_.size() - 1, f.followed);
  }

  bool finish(const SearchNode& node) override {
    const auto& info = arms_[static_cast<std::size_t>(node.arm)];
    Eigen::VectorXd q = stateAt(node, path_.size() - 1);
    // The object rests where the hand leaves it (the goal, within the IK tolerance).
    object_->place({}, object_->poseAt(q, {{info.group, grasps_.grasps[node.grasp].name}}));
    auto release = steps_->release(node.arm, q, {});
    if (!release.ok()) {
      last_failure_ = "at the goal the fingers of " + info.group + " cannot open without touching something";
      report("  " + last_failure_);
      return false;
    }
    auto retreat = steps_->retreat(node.arm, q, {});
    if (!retreat.ok()) {
      last_failure_ = "at the goal " + info.group + " cannot back off: " + retreat.reason;
      report("  " + last_failure_);
      return false;
    }
    std::vector<plan::Segment> segments = std::move(release.segments);
    for (auto& s : retreat.segments) segments.push_back(std::move(s));
    finish_[node.id] = std::move(segments);
    return true;
  }

  bool confirm(const SearchNode& node) override {
    auto jobs = std::move(nodes_[node.id].unchecked);
    nodes_[node.id].unchecked.clear();
    const auto t0 = Clock::now();
    bool ok = true;
    for (const auto& job : jobs) {
      object_->place(job.holds, job.resting);
      arm_planning::ArmPlanner planner(collision_, job.group, job.rest, settings_.arm);
      for (std::size_t i = 1; i < job.path.size() && ok; ++i)
        ok = planner.checkMotion(job.path[i - 1], job.path[i], settings_.arm.certify_resolution);
      if (!ok) {
        last_failure_ =
            format("an arm path of its take-over grazes an obstacle between its checked states (certified at %.1f mm)",
                   settings_.arm.certify_resolution * 1e3);
        report(
            format("  %s at state %zu: %s", grasps_.grasps[node.grasp].name.c_str(), node.at, last_failure_.c_str()));
        break;
      }
    }
    stats_.arm_planning_time_s += since(t0);
    return ok;
  }

  bool canLetGo(const SearchNode& node, std::size_t at) override {
    if (at > lastHeld(node)) return true;  // carried there first: the take-over finds out
    const auto key = std::make_pair(node.id, at);
    if (const auto it = let_go_.find(key); it != let_go_.end()) {
      last_failure_ = it->second;
      return it->second.empty();
    }
    // The object stays where it is (the new hand will hold it there); the old hand opens to one
    // of its openings and backs off with the other arms tucked. The new hand, once there, only
    // adds obstacles, so when this fails every take-over at `at` fails.
    const auto& info = arms_[static_cast<std::size_t>(node.arm)];
    const auto& group = model_->group(info.group);
    bool can = false;
    std::string why = "its fingers cannot open without touching something";
    for (double opening :
         grasps_.finger_openings) {  // widest first: a fixture near the object may leave room for a narrow one only
      Eigen::VectorXd q = stateAt(node, at);
      object_->place({}, path_[at]);
      if (!steps_->fingers(plan::SegmentKind::Release, info, q, {opening}, {})) continue;
      const auto back = steps_->backOff(info.group, q, robot::groupValues(group, q));
      if ((can = back.success())) break;
      why = "the hand cannot back off: " + back.reason;
    }
    last_failure_ = can ? std::string() : why;
    if (!can) report(format("  %s cannot let go and back off at state %zu: no handover there", info.group.c_str(), at));
    let_go_.emplace(key, last_failure_);
    return can;
  }

  void noCandidates(const SearchNode& node, std::size_t at, std::size_t best) override {
    report(format("  no grasp takes the object at state %zu and carries it past state %zu (farthest: %s)", at,
                  node.reach - (node.reach > 0), best > 0 ? std::to_string(best - 1).c_str() : "none holds it there"));
  }

  std::string lastFailure() const override { return last_failure_; }
  std::string followReason(const SearchNode& from, int arm, std::size_t grasp, std::size_t at) const override {
    const auto it = follows_.find(std::make_tuple(from.id, arm, grasp, at));
    return it == follows_.end() ? std::string() : it->second.reason;
  }

  std::string blockedAt(std::size_t state) const override {
    // Every follow that got the object to `state - 1` and failed at `state`, by cause.
    std::map<std::string, std::size_t> causes;
    std::size_t n = 0;
    for (const auto& [key, f] : follows_) {
      if (f.complete || f.stop == FollowStop::OutOfTime || f.followed == 0 || std::get<3>(key) + f.followed != state)
        continue;
      ++n;
      std::string cause = f.stop == FollowStop::Unreachable ? "out of the arm's reach"
                          : f.stop == FollowStop::Jump      ? "a joint jump"
                                                            : "a collision";
      if (f.stop == FollowStop::Collision) {
        const auto colon = f.reason.rfind(": ");
        if (colon != std::string::npos) cause = f.reason.substr(colon + 2);
      }
      ++causes[cause];
    }
    if (n == 0) {
      // No grasp stopped there: the take-overs there failed (a put-down carried there, say).
      const auto it = failed_take_overs_.find(state);
      if (it == failed_take_overs_.end()) return {};
      return format("%zu take-over%s there failed, the last: %s", it->second.first, it->second.first == 1 ? "" : "s",
                    it->second.second.c_str());
    }
    std::vector<std::pair<std::size_t, std::string>> sorted;
    for (const auto& [cause, count] : causes) sorted.emplace_back(count, cause);
    std::sort(sorted.rbegin(), sorted.rend());
    std::string out = format("%zu grasp%s stopped at state %zu: ", n, n == 1 ? "" : "s", state);
    for (std::size_t i = 0; i < sorted.size() && i < 4; ++i)
      out += (i ? ", " : "") + sorted[i].second + format(" (%zu)", sorted[i].first);
    if (sorted.size() > 4) out += ", ...";
    return out;
  }

  // The plan along a chain of the search (root first).
  std::vector<plan::Segment> assemble(const std::vector<SearchNode>& chain) const {
    std::vector<plan::Segment> out;
    for (std::size_t i = 1; i < chain.size(); ++i) {
      const Node& n = nodes_[chain[i].id];
      out.insert(out.end(), n.segments.begin(), n.segments.end());
      const std::size_t end =
          std::min(i + 1 < chain.size() ? chain[i + 1].at : chain[i].reach - 1, n.at + n.follow->arm.size() - 1);
      plan::Segment transfer;
      transfer.kind = plan::SegmentKind::Transfer;
      const auto& info = arms_[static_cast<std::size_t>(n.arm)];
      transfer.arm = info.group;
      transfer.held_by = {{info.group, grasps_.grasps[n.grasp].name}};
      Eigen::VectorXd q = n.q;
      const auto& group = model_->group(info.group);
      for (std::size_t k = n.at; k <= end; ++k) {
        // A hold the object starts in begins exactly where the robot is (the follow's first
        // state is IK there, within its tolerance).
        if (!(n.held_at_start && k == n.at)) robot::setGroupValues(group, n.follow->arm[k - n.at], q);
        transfer.waypoints.push_back({0.0, q, object_->poseAt(q, transfer.held_by), {}, {}});
      }
      out.push_back(std::move(transfer));
    }
    const auto it = finish_.find(chain.back().id);
    if (it != finish_.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    return out;
  }

 private:
  // The follow of `arm` with `grasp` taking the object at path state `at`, the robot as node
  // `from` leaves it (every other arm tucked, its fingers open), on `collision` (the planner's
  // own, or a worker's: nothing else is written). IK branches in order, `follow(attempt,
  // rest, seed)` giving each one's follow; the longest wins.
  template <class FollowFn>
  FollowResult measureFollow(robot::RobotCollision& collision, const SearchNode& from, int arm, std::size_t grasp,
                             std::size_t at, FollowFn&& follow) const {
    Eigen::VectorXd rest = stateAt(from, std::min(at, lastHeld(from)));
    for (int other = 0; other < arms(); ++other) {
      if (other == arm) continue;
      tuck(rest, other);
      rest[arms_[static_cast<std::size_t>(other)].finger] = grasps_.finger_open;
    }
    const auto& info = arms_[static_cast<std::size_t>(arm)];
    rest[info.finger] = grasps_.closedFor(grasps_.grasps[grasp]);
    const auto& group = model_->group(info.group);
    FollowResult f;
    std::mt19937 rng(settings_.seed * 7919u +
                     static_cast<unsigned>(grasp * 131 + at * 17 + static_cast<std::size_t>(arm)));
    for (std::size_t attempt = 0; attempt < std::max<std::size_t>(1, settings_.first_state_attempts); ++attempt) {
      if (attempt > 0 && Clock::now() > deadline_) break;  // the search is out of time: no more IK branches
      // The arm's own values first, then random ones within the limits: other IK branches.
      Eigen::VectorXd seed = robot::groupValues(group, rest);
      if (attempt > 0)
        for (Eigen::Index i = 0; i < seed.size(); ++i) {
          const auto& v = model_->variables()[static_cast<std::size_t>(group.variables[static_cast<std::size_t>(i)])];
          seed[i] = std::uniform_real_distribution<double>(v.continuous ? -M_PI : v.lower,
                                                           v.continuous ? M_PI : v.upper)(rng);
        }
      FollowResult g = follow(attempt, rest, seed);
      f.ik_calls += g.ik_calls;
      // A handover needs room for both hands: the new grasp, fingers open, beside the old arm
      // where it holds the object now (the follow above had it tucked). Where the object
      // rests, the old hand puts it down and leaves first.
      if (from.arm >= 0 && g.followed > 0 && !restsAt(at)) {
        Eigen::VectorXd both = stateAt(from, at);
        robot::setGroupValues(group, g.arm.front(), both);
        both[info.finger] = grasps_.finger_open;
        const auto& holder = arms_[static_cast<std::size_t>(from.arm)];
        collision.detachObject();
        collision.attachObject(model_->group(holder.group).tip_link,
                               grasps_.grasps[from.grasp].object_T_tool.inverse(Eigen::Isometry), holder.gripper_links);
        collision.setPositions(both);
        if (const auto c = collision.firstContact()) {
          g.followed = 0;
          g.arm.clear();
          g.stop = FollowStop::Collision;
          g.reason =
              "state " + std::to_string(at) + ": no room beside the holding arm (" + c->a + " touches " + c->b + ")";
          // The new gripper where the grasp puts it, against the holding arm or the object?
          collision.setMovingLinks(moved_by_arm_[static_cast<std::size_t>(arm)]);
          g.every_branch = collision.firstContactOf(fixed_to_tool_[static_cast<std::size_t>(arm)]).has_value();
          collision.setMovingLinks({});
        }
      }
      const bool every_branch = g.every_branch;
      const bool better = attempt == 0 || g.followed > f.followed;
      if (better) {
        const std::size_t calls = f.ik_calls;
        f = std::move(g);
        f.ik_calls = calls;
      }
      // Out of reach is out of reach on every branch (the global IK restarted already); where
      // the gripper or the object touches the scene, every branch stops there too.
      if (f.complete || (f.followed == 0 && f.stop == FollowStop::Unreachable)) break;
      if (every_branch) break;
      if (f.followed > 0 && f.stop != FollowStop::Collision) break;
    }
    return f;
  }

  // Following depends only on the robot's rest state (the other arms tucked: the same at every
  // node but the root), the hold, the state and the IK seed: measured once, whatever node asks.
  static const FollowResult* knownFollow(const std::vector<std::pair<Eigen::VectorXd, FollowResult>>& known,
                                         const Eigen::VectorXd& rest) {
    for (const auto& [r, f] : known)
      if (r == rest) return &f;
    return nullptr;
  }

  FollowResult followFrom(robot::RobotCollision& collision, int arm, std::size_t grasp, std::size_t at,
                          const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) const {
    const auto& info = arms_[static_cast<std::size_t>(arm)];
    collision.detachObject();
    // A follow ends before a carried put-down: level 1 certified no motion into it.
    const auto piece = pieces_.upper_bound(at);
    const auto& along = piece == pieces_.end() ? path_ : piece->second;
    return followPath(collision, info.group, info.gripper_links, grasps_.grasps[grasp], along, at, rest, seed,
                      settings_.follow, deadline_);
  }

  // An arm path planned without its certifying check, and the world it was planned in.
  struct UncheckedPath {
    std::string group;
    Eigen::VectorXd rest;
    std::vector<Eigen::VectorXd> path;
    std::vector<plan::Hold> holds;
    geometry::Pose resting;
  };
  struct Node {
    Eigen::VectorXd q;                    // after the take-over: the new arm at its grasp
    std::vector<plan::Segment> segments;  // the take-over
    const FollowResult* follow = nullptr;
    int arm = -1;
    std::size_t grasp = 0;
    std::size_t at = 0;
    std::vector<UncheckedPath> unchecked;  // arm paths to certify before it is followed (confirm)
    bool held_at_start = false;            // the hold the object starts in (startHeld), not a take-over
  };
  std::deque<FollowResult> held_follows_;  // the follows of holds the object starts in (startHeld)

  void report(const std::string& message) const {
    if (progress_) progress_(message);
  }

  // An arm that cannot tuck away may stay where it is (where it backed off) when the new
  // holder's whole follow from `at` passes it without a contact: the follow was measured with
  // it tucked. Empty when it does; else where it does not.
  std::string clearOfFollow(const Eigen::VectorXd& q, const robot::GripperArm& holder,
                            const std::vector<plan::Hold>& holds, std::size_t at, const FollowResult& f) {
    object_->place(holds, path_[at]);
    const auto& group = model_->group(holder.group);
    Eigen::VectorXd s = q;
    for (std::size_t k = 0; k < f.arm.size(); ++k) {
      robot::setGroupValues(group, f.arm[k], s);
      collision_.setPositions(s);
      if (const auto c = collision_.firstContact())
        return format("at state %zu %s touches %s", at + k, c->a.c_str(), c->b.c_str());
    }
    return {};
  }

  void tuck(Eigen::VectorXd& q, int arm) const {
    const auto& g = model_->group(arms_[static_cast<std::size_t>(arm)].group);
    robot::setGroupValues(g, robot::groupValues(g, tucked_), q);
  }

  // The last path state node `n`'s arm holds the object at.
  std::size_t lastHeld(const SearchNode& n) const {
    if (n.arm < 0) return 0;
    const Node& node = nodes_[n.id];
    return node.at + node.follow->arm.size() - 1;
  }

  // The holding arm of `from` carries the object from where it holds it (`q`, advanced) to
  // path state `to` with a planned motion (the object attached; IK with the same grasp at the
  // goal): a transfer segment, or nothing (last_carry_failure_ says why).
  std::optional<plan::Segment> carryTo(const SearchNode& from, std::size_t to, Eigen::VectorXd& q,
                                       const std::vector<plan::Hold>& holds) {
    const auto& info = arms_[static_cast<std::size_t>(from.arm)];
    const auto& group = model_->group(info.group);
    const Grasp& grasp = grasps_.grasps[from.grasp];
    object_->place(holds, path_[to]);
    // The arm there: the first of a few IK solutions that touches nothing but the object.
    auto ik = settings_.follow.ik;
    std::optional<Eigen::VectorXd> there;
    last_carry_failure_ = "the holding arm cannot reach where the object is put down";
    for (std::uint32_t attempt = 0; attempt < 4 && !there; ++attempt) {
      ik.seed = settings_.seed * 7919u + static_cast<std::uint32_t>(to) * 31u + attempt;
      const auto goal =
          robot::solveIkGlobal(*model_, group, path_[to] * grasp.object_T_tool, robot::groupValues(group, q), ik, &q);
      ++stats_.ik_calls;
      if (!goal.success()) continue;
      Eigen::VectorXd at = q;
      robot::setGroupValues(group, goal.q, at);
      collision_.setPositions(at);
      if (const auto c = collision_.firstContact()) {
        last_carry_failure_ =
            "where the object is put down the holding arm touches something (" + c->a + " touches " + c->b + ")";
        continue;
      }
      there = goal.q;
    }
    if (!there) return std::nullopt;
    auto r = planArm(info.group, q, robot::groupValues(group, q), *there);
    if (!r.success()) {
      last_carry_failure_ = "no motion carries the object to where it is put down: " + r.reason;
      return std::nullopt;
    }
    // Waypoints at most a twentieth of a radian apart: a transfer's steps are small.
    std::vector<Eigen::VectorXd> fine{r.path.front()};
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      const Eigen::VectorXd step = r.path[i] - r.path[i - 1];
      const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(step.cwiseAbs().maxCoeff() / 0.05)));
      for (std::size_t k = 1; k <= n; ++k)
        fine.push_back(r.path[i - 1] + step * (static_cast<double>(k) / static_cast<double>(n)));
    }
    return steps_->armSegment(plan::SegmentKind::Transfer, group, q, fine, holds);
  }

  // The robot when node `n`'s arm has carried the object to path state `k`.
  Eigen::VectorXd stateAt(const SearchNode& n, std::size_t k) const {
    const Node& node = nodes_[n.id];
    Eigen::VectorXd q = node.q;
    if (n.arm >= 0)
      robot::setGroupValues(model_->group(arms_[static_cast<std::size_t>(n.arm)].group), node.follow->arm[k - node.at],
                            q);
    return q;
  }

  // The arm planner's settings with no more time than the search has left.
  std::optional<arm_planning::ArmPlanningSettings> armSettingsNow() const {
    const double left = std::chrono::duration<double>(deadline_ - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    auto s = settings_.arm;
    s.time_limit = std::min(s.time_limit, left);
    return s;
  }

  static arm_planning::ArmPlanResult outOfTime() {
    arm_planning::ArmPlanResult r;
    r.status = arm_planning::ArmPlanStatus::Timeout;
    r.reason = "the search's time is up";
    return r;
  }

  arm_planning::ArmPlanResult planArm(const std::string& group, const Eigen::VectorXd& rest,
                                      const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
    const auto arm_settings = armSettingsNow();
    if (!arm_settings) return outOfTime();
    const geometry::Pose object = object_->pose();
    const auto& holds = object_->holds();
    // A call asked before in the same world (the other arm tucking at the start, before every
    // first grasp) is answered with the path found then: planned again, it costs as much and
    // finds a path no better.
    auto same = [&](const ArmCall& a) {
      return a.group == group && a.rest == rest && a.from == from && a.to == to && a.object == object.matrix() &&
             a.holds.size() == holds.size() &&
             std::equal(a.holds.begin(), a.holds.end(), holds.begin(),
                        [](const plan::Hold& x, const plan::Hold& y) { return x.arm == y.arm && x.grasp == y.grasp; });
    };
    for (const auto& [call, path] : arm_calls_)
      if (same(call)) {
        arm_planning::ArmPlanResult r;
        r.status = arm_planning::ArmPlanStatus::Success;
        r.path = path;
        if (defer_certification_) pending_.push_back({group, rest, r.path, holds, object});
        return r;
      }
    const auto t0 = Clock::now();
    auto s = *arm_settings;
    if (defer_certification_) s.certify_resolution = 0;
    arm_planning::ArmPlanner planner(collision_, group, rest, s);
    auto r = planner.plan(from, to);
    if (defer_certification_ && r.success()) pending_.push_back({group, rest, r.path, holds, object});
    if (r.success()) arm_calls_.push_back({{group, rest, from, to, holds, object.matrix()}, r.path});
    ++stats_.arm_planner_calls;
    stats_.arm_planning_time_s += since(t0);
    return r;
  }

  arm_planning::ArmPlanResult straightArm(const std::string& group, const Eigen::VectorXd& rest,
                                          const Eigen::VectorXd& from, double distance) {
    const auto arm_settings = armSettingsNow();
    if (!arm_settings) return outOfTime();
    const auto t0 = Clock::now();
    arm_planning::ArmPlanner planner(collision_, group, rest, *arm_settings);
    auto r = planner.straight(from, distance);
    ++stats_.arm_planner_calls;
    stats_.ik_calls += r.path.size();
    stats_.arm_planning_time_s += since(t0);
    return r;
  }

  std::shared_ptr<const robot::RobotModel> model_;
  const scene::Problem& problem_;
  const GraspSet& grasps_;
  std::vector<geometry::Pose> path_;
  const ManipulationSettings& settings_;
  const ProgressFn& progress_;
  plan::PlanStats& stats_;
  std::vector<robot::GripperArm> arms_;
  std::vector<std::vector<int>> moved_by_arm_, fixed_to_tool_;  // per arm: linksMovedBy, linksFixedToTip of its group
  robot::RobotCollision collision_;
  // The take-over's steps ask for arm motions through the planner's own (reused answers, the
  // search's time, deferred certification), in collision_, where object_ keeps the object.
  struct Motions final : ArmMotions {
    HandoverSpace& space;
    explicit Motions(HandoverSpace& s) : space(s) {}
    arm_planning::ArmPlanResult plan(const std::string& group, const Eigen::VectorXd& rest, const Eigen::VectorXd& from,
                                     const Eigen::VectorXd& to) override {
      return space.planArm(group, rest, from, to);
    }
    arm_planning::ArmPlanResult straight(const std::string& group, const Eigen::VectorXd& rest,
                                         const Eigen::VectorXd& from, double distance) override {
      return space.straightArm(group, rest, from, distance);
    }
  } motions_{*this};
  std::optional<HeldObject> object_;
  std::optional<TakeOverSteps> steps_;
  std::size_t threads_ = 1;                                      // following in parallel (prepareFollows)
  std::vector<std::unique_ptr<robot::RobotCollision>> workers_;  // one per thread that follows
  Eigen::VectorXd start_, tucked_;
  std::vector<Node> nodes_;
  std::map<std::tuple<std::size_t, int, std::size_t, std::size_t>, FollowResult> follows_;
  std::map<std::size_t, std::vector<plan::Segment>> finish_;
  struct ArmCall {
    std::string group;
    Eigen::VectorXd rest, from, to;
    std::vector<plan::Hold> holds;
    Eigen::Matrix4d object;
  };
  std::vector<std::pair<ArmCall, std::vector<Eigen::VectorXd>>> arm_calls_;  // planArm's successes, and the paths found
  std::map<std::pair<std::size_t, std::size_t>, std::string>
      let_go_;                // (node, state) -> why it cannot let go (empty: it can)
  std::string last_failure_;  // why the last take-over, let-go check, confirmation or finish failed
  std::map<std::tuple<int, std::size_t, std::size_t, std::size_t>,
           std::vector<std::pair<Eigen::VectorXd, FollowResult>>>
      raw_follows_;  // (arm, grasp, state, attempt) -> (rest, follow)
  Clock::time_point deadline_ = Clock::time_point::max();
  std::vector<bool> rests_;  // per path state: the object rests there stably (PutDown.h)
  std::optional<Candidate> farthest_;
  std::map<std::size_t, std::vector<geometry::Pose>> pieces_;  // carried put-down state -> the path before it
  bool defer_certification_ = false;
  std::map<std::size_t, std::pair<std::size_t, std::string>> failed_take_overs_;  // state -> (count, the last reason)
  std::vector<UncheckedPath> pending_;                                            // of the take-over being planned
  std::string last_carry_failure_;
};

}  // namespace

std::unique_ptr<SearchSpace> makeHandoverSpace(std::shared_ptr<const robot::RobotModel> model,
                                               const scene::Problem& problem, const GraspSet& grasps,
                                               std::vector<geometry::Pose> path, const ManipulationSettings& settings,
                                               plan::PlanStats& stats) {
  static const ProgressFn quiet;
  return std::make_unique<HandoverSpace>(std::move(model), problem, grasps, std::move(path), settings, quiet, stats);
}

namespace {

// A follow's stop without its state number, so that grasps stopped alike count together.
std::string stopCause(const std::string& reason) {
  std::string cause = reason;
  if (cause.rfind("state ", 0) == 0) {  // "state 12: ..." or "state 12 is ..."
    std::size_t k = 6;
    while (k < cause.size() && std::isdigit(static_cast<unsigned char>(cause[k]))) ++k;
    if (k > 6 && k < cause.size() && cause[k] == ':') ++k;
    if (k > 6 && k < cause.size() && cause[k] == ' ') cause = cause.substr(k + 1);
  }
  if (cause.rfind("is out of reach", 0) == 0) return "out of reach";
  if (cause.rfind("needs a joint jump", 0) == 0) return "a joint jump";
  return cause.empty() ? "no reason given" : cause;
}

}  // namespace

namespace {

// Whether two hands are the same to a depth table: the same shapes, posed alike in the tool frame
// (to rounding) fully open and at each finger value in `fingers`, and the same finger range.
bool sameHand(const HandModel& a, const HandModel& b, const std::vector<double>& fingers) {
  if (a.lowestFinger() != b.lowestFinger() || a.highestFinger() != b.highestFinger()) return false;
  auto sameShape = [](const collision::Shape& x, const collision::Shape& y) {
    if (x.index() != y.index()) return false;
    if (const auto* bx = std::get_if<collision::Box>(&x)) return bx->size == std::get<collision::Box>(y).size;
    if (const auto* sx = std::get_if<collision::Sphere>(&x)) return sx->radius == std::get<collision::Sphere>(y).radius;
    if (const auto* cx = std::get_if<collision::Cylinder>(&x))
      return cx->radius == std::get<collision::Cylinder>(y).radius &&
             cx->length == std::get<collision::Cylinder>(y).length;
    if (const auto* px = std::get_if<collision::Capsule>(&x))
      return px->radius == std::get<collision::Capsule>(y).radius &&
             px->length == std::get<collision::Capsule>(y).length;
    return collision::meshOf(x) != nullptr && collision::meshOf(x) == collision::meshOf(y);  // a mesh: the same one
  };
  std::vector<double> values = fingers;
  values.push_back(a.highestFinger());
  for (double f : values) {
    const auto ba = a.bodies(f), bb = b.bodies(f);
    if (ba.size() != bb.size()) return false;
    for (std::size_t i = 0; i < ba.size(); ++i)
      if (!sameShape(ba[i].first, bb[i].first) || !ba[i].second.isApprox(bb[i].second, 1e-12)) return false;
  }
  return true;
}

}  // namespace

std::string explainAttempts(const std::vector<SearchAttempt>& attempts) {
  std::string out;
  std::size_t path = 0;
  for (std::size_t i = 0; i < attempts.size();) {
    const auto& a = attempts[i];
    if (a.object_path != path) {
      path = a.object_path;
      out += format("object path %zu:\n", path);
    }
    if (a.kind != "follow") {
      std::string what;
      if (a.kind == "take_over")
        what = format("%s %s takes over (to carry it to state %zu)", a.arm.c_str(), a.grasp.c_str(),
                      a.reach - (a.reach > 0));
      else if (a.kind == "confirm")
        what = format("%s %s: its take-over's arm paths certified", a.arm.c_str(), a.grasp.c_str());
      else if (a.kind == "let_go")
        what = format("%s, holding with %s, lets go and backs off", a.arm.c_str(), a.grasp.c_str());
      else
        what = format("%s lets go at the goal and backs off", a.arm.c_str());
      out +=
          format("  at state %zu: %s: %s\n", a.at, what.c_str(),
                 a.ok ? "ok" : ("FAILED: " + (a.reason.empty() ? std::string("no reason given") : a.reason)).c_str());
      ++i;
      continue;
    }
    // The follows of one arm at one take-over state, together.
    std::size_t n = 0, hold = 0, on = 0;
    const SearchAttempt* farthest = nullptr;
    std::map<std::string, std::size_t> causes;
    std::size_t j = i;
    for (; j < attempts.size() && attempts[j].kind == "follow" && attempts[j].object_path == a.object_path &&
           attempts[j].at == a.at && attempts[j].arm == a.arm;
         ++j) {
      const auto& f = attempts[j];
      ++n;
      if (f.reach > f.at)
        ++hold;
      else
        ++causes[stopCause(f.reason)];
      if (f.ok) ++on;
      if (f.reach > f.at && (farthest == nullptr || f.reach > farthest->reach)) farthest = &f;
    }
    out += format("  at state %zu: %s follows %zu grasps: %zu hold the object, %zu carry it past the holding grasp",
                  a.at, a.arm.c_str(), n, hold, on);
    if (farthest != nullptr)
      out += format(" (the farthest: %s to state %zu; then %s)", farthest->grasp.c_str(), farthest->reach - 1,
                    stopCause(farthest->reason).c_str());
    if (!causes.empty()) {
      std::vector<std::pair<std::size_t, std::string>> ranked;
      for (const auto& [cause, count] : causes) ranked.emplace_back(count, cause);
      std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
      out += format("; %zu cannot hold it:", n - hold);
      std::size_t shown = 0;
      for (std::size_t k = 0; k < ranked.size() && k < 3; ++k, ++shown)
        out += format("%s %zu %s", k ? "," : "", ranked[k].first, ranked[k].second.c_str());
      std::size_t rest = 0;
      for (std::size_t k = shown; k < ranked.size(); ++k) rest += ranked[k].first;
      if (rest > 0) out += format(", %zu for other reasons", rest);
    }
    out += "\n";
    i = j;
  }
  return out;
}

ManipulationResult planManipulation(const scene::Problem& asked, std::shared_ptr<const robot::RobotModel> model,
                                    const GraspSet& grasps, std::shared_ptr<const object_planning::Roadmap> roadmap,
                                    const ManipulationSettings& settings, const ProgressFn& progress) {
  robot::requireGrippingArms(*model, asked.rest_state);
  requireGraspsFit(grasps, asked.scene->object);
  settings.timing.check();
  // The problem as planned: where the robot stands (and its torso) may be chosen below.
  scene::Problem problem = asked;
  model = model->placedAt(problem.robotPose());
  const auto t0 = Clock::now();
  // OMPL's planners draw their seeds from its process-wide generator when they are made: reset
  // here, every planner of this call follows the call's seed (concurrent calls would share it).
  object_planning::seedOmpl(settings.seed);
  ManipulationResult result;
  auto& plan = result.plan;
  plan.problem = problem.name;
  plan.robot = model->name();
  for (const auto& v : model->variables()) plan.variables.push_back(v.name);
  plan.strategy = toString(settings.search.strategy);
  plan.seed = settings.seed;
  auto done = [&](ManipulationStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    plan.stats.total_time_s = since(t0);
    return result;
  };
  auto report = [&](const std::string& m) {
    if (progress) progress(m);
  };

  // The robot's start is checked once, before any path (where it stands, when that is searched).
  auto badStart = [&]() -> std::optional<std::string> {
    try {
      const Eigen::VectorXd start = startConfiguration(*model, problem);
      if (!model->withinLimits(start)) return "the robot's start configuration is outside its joint limits";
      robot::RobotCollision check(model, *problem.scene, problem.start);
      if (settings.start_hold) {
        // Held: the object rides with the holding hand, which may touch it.
        const auto arms = robot::grippingArms(*model);
        const auto arm = std::find_if(arms.begin(), arms.end(),
                                      [&](const robot::GripperArm& a) { return a.group == settings.start_hold->arm; });
        const auto g = std::find_if(grasps.grasps.begin(), grasps.grasps.end(),
                                    [&](const Grasp& x) { return x.name == settings.start_hold->grasp; });
        if (arm == arms.end())
          return "the arm holding the object at the start, '" + settings.start_hold->arm +
                 "', is no gripping arm of robot " + model->name();
        if (g == grasps.grasps.end())
          return "the grasp holding the object at the start, '" + settings.start_hold->grasp +
                 "', is not in the grasp set";
        const auto& group = model->group(arm->group);
        const geometry::Pose held = robot::tipPose(*model, group, start) * g->object_T_tool.inverse(Eigen::Isometry);
        const double off = (held.translation() - problem.start.translation()).norm(),
                     turned = geometry::rotationAngle(held, problem.start);
        if (off > settings.validation.position_tolerance || turned > settings.validation.angle_tolerance)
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
  };
  // The problem may leave where the robot stands to the planner (its bounds over the settings').
  RobotPlacementSettings placing = settings.placement;
  if (const auto& spec = problem.robot_placement) {
    placing.search = placing.search || spec->search;
    if (spec->max_shift) placing.max_shift = *spec->max_shift;
    if (spec->max_turn) placing.max_turn = *spec->max_turn;
    if (!spec->joints.empty()) placing.joints = spec->joints;
  }
  if (settings.start_hold) placing.search = false;  // it holds the object: it stays where it stands
  if (!placing.search)
    if (const auto bad = badStart()) return done(ManipulationStatus::BadInput, *bad);

  const double overall = std::min(settings.search.time_limit, problem.time_limit);
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(overall));
  const std::size_t max_paths =
      settings.search.strategy == Strategy::Paper ? 1 : std::max<std::size_t>(1, settings.max_object_paths);
  ManipulationSettings used = settings;
  used.follow.ik.seed = settings.seed;

  object_planning::RoadmapQuery query(std::move(roadmap), *problem.scene);
  const geometry::Pose frame = query.fullSpace().frame(), to_frame = frame.inverse(Eigen::Isometry);
  object_planning::QuerySettings query_settings = settings.query;
  query_settings.cancel = settings.search.cancel;
  // Within what is left of the planning time, growing included.
  auto limitQuery = [&](object_planning::QuerySettings& q) {
    const double left = std::max(0.0, overall - since(t0));
    q.time_limit = std::min(settings.query.time_limit, left);
    q.grow_time = std::min(settings.query.grow_time, left);
  };
  std::vector<std::vector<geometry::Pose>> tried;  // the waypoints of each object path
  std::string history;  // per path: how far the arms carried the object, and what stopped them
  std::string last_note;
  auto note = [&](const std::string& text) {
    if (text == last_note) return;  // asked again at a later stall, answered the same
    history += (history.empty() ? "" : "; ") + text;
    last_note = text;
  };
  auto objectPath = [&](std::uint32_t seed) {
    query_settings.seed = seed;
    limitQuery(query_settings);
    const auto tq = Clock::now();
    auto r = query.query(object_planning::stopsIn(to_frame, problem), query_settings);
    plan.stats.object_planning_time_s += since(tq);
    return r;
  };
  auto seen = [&](const std::vector<geometry::Pose>& waypoints) {
    return std::any_of(tried.begin(), tried.end(), [&](const std::vector<geometry::Pose>& w) {
      return w.size() == waypoints.size() &&
             std::equal(w.begin(), w.end(), waypoints.begin(),
                        [](const geometry::Pose& a, const geometry::Pose& b) { return a.isApprox(b, 1e-9); });
    });
  };
  std::string then;  // what was tried during or after a path's search, noted after that path's entry
  auto alsoTried = [&](const std::string& text) {
    if (then.find(text) == std::string::npos) then += (then.empty() ? "" : "; ") + text;
  };
  // Level 1 asked again: a path that routes around the stretch from `stuck` on (added to
  // those routed around before); nothing when it has no other.
  std::vector<geometry::Pose> path;
  std::vector<std::size_t> carries,
      next_carries;  // carried put-downs (HandoverSpace) of the current path, and of `next`
  auto alternative = [&](std::size_t stuck) -> std::optional<object_planning::QueryResult> {
    const std::size_t avoided = query_settings.avoid.size();
    for (std::size_t k = stuck; k < path.size() && k < stuck + settings.avoid_states; k += 4)
      query_settings.avoid.push_back(to_frame * path[k]);
    auto r = objectPath(settings.seed + static_cast<std::uint32_t>(tried.size()));
    next_carries.clear();
    if (r.success() && !seen(r.waypoints)) return r;
    query_settings.avoid.resize(avoided);
    alsoTried(r.success() ? "level 1 has no other object path around it" : "no other object path (" + r.reason + ")");
    return std::nullopt;
  };

  // The grasps: the set's own, then generated ones when those do not do (a first batch early,
  // further ones, each with its own seed, when nothing else is left).
  GraspSet all = grasps;
  // A given grasp whose closed hand presses deeper into the object than the validator allows
  // (less a margin: the two measure differently), for any arm's hand (a file written for
  // another hand), is left out: the validator would reject a plan that used it.
  {
    std::vector<HandModel> hands;
    std::vector<HandDepth> depths;
    hands.reserve(robot::grippingArms(*model).size());
    depths.reserve(hands.capacity());
    // One depth table per different hand: the arms of a two-armed robot mostly carry the same
    // one, and a table samples the object's whole surface.
    std::vector<double> fingers;
    for (const auto& g : all.grasps) fingers.push_back(g.finger_closed.value_or(all.finger_closed));
    try {
      for (const auto& arm : robot::grippingArms(*model)) {
        const HandModel& hand = hands.emplace_back(*model, arm);
        const bool known =
            std::any_of(hands.begin(), hands.end() - 1, [&](const HandModel& h) { return sameHand(h, hand, fingers); });
        if (!known) depths.emplace_back(hand, problem.scene->object);
      }
    } catch (const std::invalid_argument& e) {
      return done(ManipulationStatus::BadInput, std::string("the robot's hand: ") + e.what());
    }
    const double limit = settings.validation.max_squeeze - 0.2e-3;
    const std::size_t before = all.grasps.size();
    std::erase_if(all.grasps, [&](const Grasp& g) {
      const double closed = g.finger_closed.value_or(all.finger_closed);
      return std::any_of(depths.begin(), depths.end(),
                         [&](const HandDepth& d) { return d(g.object_T_tool, closed) > limit; });
    });
    if (all.grasps.size() < before) {
      alsoTried(
          format("%zu of the %zu given grasps left out: the closed hand of %s presses more than %.1f mm into the "
                 "object there (tangle grasps check shows each)",
                 before - all.grasps.size(), before, model->name().c_str(), 1e3 * limit));
      report(then);
    }
    if (all.grasps.empty())
      return done(ManipulationStatus::BadInput,
                  format("no given grasp fits the hand of robot %s: the closed hand presses more than %.1f mm into the "
                         "object at each "
                         "(tangle grasps check shows each; tangle grasps generate writes a set for this hand)",
                         model->name().c_str(), 1e3 * limit));
  }
  // The hold the object starts in, as arm and grasp indices (the grasps generated later are
  // appended: the index stays). badStart checked the arm and that the grasp holds the object.
  std::optional<std::pair<int, std::size_t>> initial_hold;
  if (settings.start_hold) {
    const auto arms = robot::grippingArms(*model);
    const auto arm = std::find_if(arms.begin(), arms.end(),
                                  [&](const robot::GripperArm& a) { return a.group == settings.start_hold->arm; });
    const auto g = std::find_if(all.grasps.begin(), all.grasps.end(),
                                [&](const Grasp& x) { return x.name == settings.start_hold->grasp; });
    if (g == all.grasps.end())
      return done(ManipulationStatus::BadInput,
                  "the grasp holding the object at the start, '" + settings.start_hold->grasp +
                      "', presses deeper into the object than the validator allows for this hand");
    initial_hold =
        std::make_pair(static_cast<int>(arm - arms.begin()), static_cast<std::size_t>(g - all.grasps.begin()));
  }
  const std::size_t own_grasps = all.grasps.size();
  const std::size_t grasp_rounds =
      settings.search.strategy == Strategy::Paper || settings.more_grasps == 0 ? 0 : settings.more_grasp_rounds;
  std::size_t rounds_done = 0;
  auto addGeneratedGrasps = [&] {
    const std::size_t round = rounds_done++;
    GraspGenerationSettings gs = settings.grasp_generation;
    gs.max_grasps = settings.more_grasps;
    gs.seed = settings.seed + 7919u * static_cast<std::uint32_t>(round);
    try {
      const auto more = generateGrasps(problem.scene->object, *model, robot::grippingArms(*model).front(), gs);
      for (auto g : more.grasps) {
        g.name = (round == 0 ? std::string("generated_") : "generated_r" + std::to_string(round + 1) + "_") + g.name;
        while (std::any_of(all.grasps.begin(), all.grasps.end(), [&](const Grasp& x) { return x.name == g.name; }))
          g.name += "_";
        if (!g.finger_closed) g.finger_closed = more.finger_closed;
        all.grasps.push_back(std::move(g));
      }
      alsoTried(format("%zu more grasps generated from the object's shape%s", more.grasps.size(),
                       round == 0 ? "" : format(" (round %zu)", round + 1).c_str()));
      return true;
    } catch (const scene::SceneError& e) {
      alsoTried(std::string("no more grasps: ") + e.what());
      return false;
    }
  };

  // The path given to try first, as it is where the scene leaves it free, else up to a few
  // states before where it is blocked and level 1's path on from there.
  auto givenPath = [&]() -> std::optional<object_planning::QueryResult> {
    const auto& given = settings.first_object_path;
    if (given.size() < 2) return std::nullopt;
    const auto tc = Clock::now();
    const auto check = object_planning::checkObjectPath(*problem.scene, given);
    plan.stats.object_planning_time_s += since(tc);
    object_planning::QueryResult r;
    r.status = object_planning::QueryStatus::Success;
    // The lead-in kept before level 1 takes over: the given path as far as it is free; where it
    // is blocked, up to 10, 30, 90, ... states before the block, and then back along the path
    // that led to the start (object_path_before, free where it was just executed) by as many
    // (a state in a tight passage may reach no roadmap vertex by a straight motion).
    std::vector<geometry::Pose> lead = given;
    if (!check.valid) {
      std::vector<std::vector<geometry::Pose>> leads;
      for (std::size_t back = 10;; back *= 3) {
        const std::size_t keep = check.segment > back ? check.segment - back : 0;
        leads.emplace_back(given.begin(), given.begin() + static_cast<std::ptrdiff_t>(keep + 1));
        if (keep == 0) break;
      }
      const auto& before = settings.object_path_before;
      for (std::size_t back = 10; before.size() > 1; back *= 3) {
        const std::size_t j = std::min(back, before.size() - 1);
        leads.emplace_back(before.rbegin(), before.rbegin() + static_cast<std::ptrdiff_t>(j + 1));
        if (j == before.size() - 1) break;
      }
      std::string why;
      bool found = false;
      for (const auto& candidate : leads) {
        if (Clock::now() > deadline) break;
        if (candidate.size() > 1 && !object_planning::checkObjectPath(*problem.scene, candidate).valid) continue;
        std::vector<geometry::Pose> stops{to_frame * candidate.back()};
        for (std::size_t v = viasPassed(candidate, problem.via, settings.validation); v < problem.via.size(); ++v)
          stops.push_back(to_frame * problem.via[v]);
        stops.push_back(to_frame * problem.goal);
        query_settings.seed = settings.seed;
        limitQuery(query_settings);
        const auto tq = Clock::now();
        r = query.query(stops, query_settings);
        plan.stats.object_planning_time_s += since(tq);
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
    for (const auto& p : lead) dense.push_back(to_frame * p);
    for (std::size_t i = 1; i < dense.size(); ++i) r.length += query.fullSpace().distance(dense[i - 1], dense[i]);
    dense.insert(dense.end(), r.dense.begin(), r.dense.end());
    r.dense = std::move(dense);
    r.waypoints.insert(r.waypoints.begin(), r.dense.front());
    if (check.valid) r.waypoints.push_back(r.dense.back());
    return r;
  };
  auto object = givenPath().value_or(object_planning::QueryResult{});
  if (!object.success()) object = objectPath(settings.seed);
  if (!object.success())
    return done(object.status == object_planning::QueryStatus::Timeout ? ManipulationStatus::Timeout
                                                                       : ManipulationStatus::NoObjectPath,
                "object path: " + object.reason);
  RobotPlacementResult placement;  // ranked: where else the robot may stand if level 2 dead-ends
  if (placing.search) {
    std::vector<geometry::Pose> dense;
    for (const auto& p : object.dense) dense.push_back(frame * p);
    try {
      placement = searchRobotPlacement(problem, *model, grasps, dense, placing, settings.seed);
    } catch (const std::invalid_argument& e) {
      return done(ManipulationStatus::BadInput, std::string("robot placement: ") + e.what());
    }
    plan.stats.ik_calls += placement.ik_calls;
    plan.stats.placement = placement.summary();
    report(plan.stats.placement);
    if (placement.moved()) {
      problem = placedProblem(problem, placement.chosen);
      model = model->placedAt(problem.robotPose());
    }
    if (const auto bad = badStart())
      return done(ManipulationStatus::BadInput, *bad + " (" + plan.stats.placement + ")");
  }
  // A path through a stable placement near where the grasps got stuck (at `stuck`): the path
  // as it is up to the state before, from which the holding arm carries the object to the
  // placement with a planned motion (a carry) and puts it down, then level 1's path from the
  // placement through the stops not passed yet. Placements the holding hand reaches and some
  // arm takes again, nearest first.
  std::size_t put_down_paths = 0;
  std::vector<geometry::Pose> put_down_places;  // asked for already
  const bool lazy = settings.search.strategy == Strategy::Lazy;
  std::unique_ptr<HandoverSpace> space;
  auto putDownPath = [&](std::size_t stuck) -> std::optional<object_planning::QueryResult> {
    if (!lazy || put_down_paths >= settings.put_down.max_paths || tried.size() >= max_paths || path.empty())
      return std::nullopt;
    ++put_down_paths;
    const std::size_t k = std::min(stuck > 0 ? stuck - 1 : 0, path.size() - 1);
    std::vector<geometry::Pose> stops;
    std::size_t from = 0, passed = 0;  // the vias the path passes by state k
    for (const auto& v : problem.via) {
      while (from < path.size() && !(path[from].translation().isApprox(v.translation(), 1e-9) &&
                                     geometry::rotationAngle(path[from], v) < 1e-6))
        ++from;
      if (from > k) break;
      ++passed;
    }
    for (std::size_t v = passed; v < problem.via.size(); ++v) stops.push_back(to_frame * problem.via[v]);
    stops.push_back(to_frame * problem.goal);
    const auto t_place = Clock::now();
    const auto places = stablePlacements(*problem.scene, path[k], settings.put_down);
    GraspReach reach(*model, all, 12, 3, settings.seed);
    robot::RobotCollision collision(model, *problem.scene, path[k]);
    Eigen::VectorXd rest = startConfiguration(*model, problem);
    if (robot::grippingArms(*model).size() > 1) rest = model->withState(problem.rest_state, rest);
    robot::RobotData data;
    robot::forwardKinematics(*model, rest, data);
    object_planning::QuerySettings qs = query_settings;
    qs.grow_time = 0.0;  // one of many candidate placements: the next may be served as it is
    qs.avoid.clear();    // the stretch the old grasps could not pass: a new grasp carries it on
    std::size_t asked_of_level_1 = 0, reachable = 0;
    std::string why;
    plan.stats.object_planning_time_s += since(t_place);
    for (const auto& place : places) {
      if (asked_of_level_1 >= settings.put_down.tried || Clock::now() > deadline) break;
      if (std::any_of(put_down_places.begin(), put_down_places.end(), [&](const geometry::Pose& p) {
            return (p.translation() - place.pose.translation()).norm() < 0.01 &&
                   geometry::rotationAngle(p, place.pose) < 0.1;
          }))
        continue;
      // The hand that carried the object farthest puts it down there, and an arm takes it again.
      const auto& holder = space ? space->farthestHold() : std::nullopt;
      if (holder && !reach.reachesWith(*model, collision, data, static_cast<std::size_t>(holder->arm), place.pose, rest,
                                       holder->grasp, /*opens=*/true))
        continue;
      bool reached = false;
      for (std::size_t a = 0; a < reach.arms().size() && !reached; ++a)
        reached = reach.reaches(*model, collision, data, a, place.pose, rest);
      if (!reached) continue;
      put_down_places.push_back(place.pose);
      ++reachable;
      ++asked_of_level_1;
      std::vector<geometry::Pose> legs = stops;
      legs.insert(legs.begin(), to_frame * place.pose);
      qs.seed = settings.seed + static_cast<std::uint32_t>(tried.size());
      qs.time_limit = std::min(settings.query.time_limit, std::max(0.0, overall - since(t0)));
      const auto tq = Clock::now();
      auto r = query.query(legs, qs);
      plan.stats.object_planning_time_s += since(tq);
      if (!r.success()) {
        why = "level 1 found no path through the placement (" + r.reason + ")";
        continue;
      }
      object_planning::QueryResult combined = r;
      combined.dense.clear();
      for (std::size_t i = 0; i <= k; ++i) combined.dense.push_back(to_frame * path[i]);
      combined.dense.insert(combined.dense.end(), r.dense.begin(), r.dense.end());
      combined.waypoints.insert(combined.waypoints.begin(), to_frame * path.front());
      for (std::size_t i = 0; i < k; ++i)
        combined.length += query.fullSpace().distance(to_frame * path[i], to_frame * path[i + 1]);
      next_carries.clear();
      for (std::size_t c : carries)
        if (c <= k) next_carries.push_back(c);
      next_carries.push_back(k + 1);
      alsoTried(
          format("a path that puts the object down %s (carried there from state %zu)", place.describe().c_str(), k));
      return combined;
    }
    if (why.empty())
      why = places.empty() ? format("no stable placement on a support face within %.2f m of state %zu",
                                    settings.put_down.max_distance, k)
                           : format("none of %zu stable placements near state %zu that an arm reaches with a grasp",
                                    places.size(), k);
    alsoTried("no put-down: " + why);
    return std::nullopt;
  };

  SearchResult found;
  std::optional<object_planning::QueryResult> next;  // the path to try next, when level 1 gave another
  bool again = false;                                // try the same path again, with more grasps
  const bool one_arm = robot::grippingArms(*model).size() < 2;
  // What to try after a stall or dead end at `stuck`: more grasps first, then another path
  // (one through a placement to put the object down: first with one arm, last with two).
  auto prepareNext = [&](std::size_t stuck) {
    if (rounds_done == 0 && grasp_rounds > 0 && addGeneratedGrasps()) return again = true;
    if (one_arm || tried.size() >= max_paths)
      if ((next = putDownPath(stuck))) return true;
    if (tried.size() < max_paths && (next = alternative(stuck))) return true;
    if (!one_arm && (next = putDownPath(stuck))) return true;
    return rounds_done < grasp_rounds && addGeneratedGrasps() && (again = true);
  };
  const auto first_object = object;
  std::size_t placement_used = 0;  // index into placement.ranked (when the robot moved)
  while (true) {
    if (!again) {
      tried.push_back(object.waypoints);
      plan.stats.object_paths = tried.size();
      path.clear();
      for (const auto& p : object.dense) path.push_back(frame * p);
      report(format("object path %zu: %zu states, %.3f m", tried.size(), path.size(), object.length) +
             grownNote(object));
    }
    again = false;

    // Level 2: grasps along it. A stall asks for what to try next (more grasps, a path
    // around the stretch); the search ends for it only when there is something.
    SearchSettings search = settings.search;
    search.initial_hold = initial_hold;
    space = std::make_unique<HandoverSpace>(model, problem, all, path, used, progress, plan.stats, carries);
    search.time_limit = std::max(0.0, overall - since(t0));
    std::size_t idle = 0;  // stalls in a row with nothing left to try
    if (settings.search.strategy == Strategy::Lazy) {
      search.stall_take_overs = settings.stall_take_overs;
      search.on_stall = [&](std::size_t farthest) {
        if (prepareNext(std::min(farthest + 1, path.size() - 1))) return true;
        return settings.idle_stalls > 0 && ++idle >= settings.idle_stalls;
      };
    }
    // A hair after the search's own deadline, so that the search, not an arm motion cut short,
    // is what notices the time is up (and says Timeout rather than "no sequence").
    space->setDeadline(deadline + std::chrono::milliseconds(2));
    const std::size_t grasps_searched = all.grasps.size();
    found = searchGrasps(*space, search);
    for (const auto& a : found.attempts)
      result.attempts.push_back({tried.size(), toString(a.kind),
                                 robot::grippingArms(*model)[static_cast<std::size_t>(a.arm)].group,
                                 all.grasps[a.grasp].name, a.at, a.reach, a.ok, a.reason});
    plan.stats.backtracks += found.backtracks;
    report(format("grasp search on path %zu: %zu take-overs, at most %zu in a row without progress", tried.size(),
                  found.take_overs, found.longest_stall));
    if (found.success()) break;
    const std::size_t stuck = std::min(found.farthest + 1, path.size() - 1);
    const std::string blocked = space->blockedAt(stuck);
    const bool timeout = found.status == SearchStatus::Timeout;
    note(format("path %zu (%zu states, %zu grasps): %s at state %zu%s", tried.size(), path.size(), grasps_searched,
                found.stalled ? "stalled"
                : timeout     ? "out of time"
                              : "dead end",
                stuck, blocked.empty() ? "" : (", " + blocked).c_str()));
    const bool more = !timeout && (next || again || prepareNext(stuck));  // a timeout: the time is up (or cancelled)
    if (!then.empty()) note(then);
    then.clear();
    // Nothing left where the robot stands: the next best placement, the object paths afresh.
    if (!more && !timeout && placement.moved() && placement_used + 1 < placement.ranked.size()) {
      const auto& other = placement.ranked[++placement_used];
      problem = placedProblem(asked, other);
      model = model->placedAt(problem.robotPose());
      if (!badStart()) {
        note("the robot moved to placement " + std::to_string(placement_used + 1) + " of " +
             std::to_string(placement.ranked.size()) + ": " + other.describe());
        plan.stats.placement = placement.summary() + "; level 2 dead-ended there, so it stands at placement " +
                               std::to_string(placement_used + 1) + ": " + other.describe();
        report(plan.stats.placement);
        tried.clear();
        query_settings.avoid.clear();
        object = first_object;
        carries.clear();
        next.reset();
        again = false;
        continue;
      }
    }
    if (!more) break;
    report(format("the arms cannot carry the object past state %zu of path %zu%s: %s", stuck, tried.size(),
                  blocked.empty() ? "" : (" (" + blocked + ")").c_str(),
                  again ? "more grasps" : "level 1 routes around it"));
    if (next) {
      object = std::move(*next);
      carries = next_carries;
      next.reset();
    }
  }
  if (!found.success()) {
    if (found.status == SearchStatus::Timeout)
      return done(ManipulationStatus::Timeout,
                  (settings.search.cancel && settings.search.cancel->load()
                       ? std::string("cancelled")
                       : format("no sequence of grasps found within the time limit (%.1f s)", overall)) +
                      ": " + history);
    if (found.stalled)
      return done(
          ManipulationStatus::NoGraspSequence,
          format("no chain of grasps carried the object farther in %zu take-overs, and nothing is left to try: ",
                 settings.stall_take_overs * settings.idle_stalls) +
              history);
    return done(ManipulationStatus::NoGraspSequence, "every sequence of grasps ends in a dead end: " + history);
  }
  plan.robot_pose = problem.robotPose();
  plan.segments = space->assemble(found.chain);
  for (std::size_t i = 1; i < found.chain.size(); ++i) {
    const std::size_t g = found.chain[i].grasp;
    if (g < own_grasps) continue;
    const auto& grasp = all.grasps[g];
    if (std::none_of(plan.grasps.begin(), plan.grasps.end(),
                     [&](const plan::PlanGrasp& x) { return x.name == grasp.name; }))
      plan.grasps.push_back({grasp.name, grasp.object_T_tool, all.closedFor(grasp)});
  }
  plan.stats.grasps = found.chain.size() - 1;
  plan.stats.grasp_switches = plan.stats.grasps - 1;
  for (std::size_t i = 2; i < found.chain.size(); ++i) plan.stats.put_downs += space->restsAt(found.chain[i].at);
  for (std::size_t i = 1; i < found.chain.size(); ++i)
    plan.stats.grasp_sequence.push_back(
        robot::grippingArms(*model)[static_cast<std::size_t>(found.chain[i].arm)].group + ":" +
        all.grasps[found.chain[i].grasp].name + "@" + std::to_string(found.chain[i].at));
  const plan::Plan untimed = plan;
  std::set<std::size_t> exact = trajectory::timePlan(plan, *model, settings.timing);
  auto result_ok = done(ManipulationStatus::Success, "");
  if (!settings.validate) return result_ok;
  // A success is a plan the independent validator accepts; one it rejects is a planner bug,
  // reported as such with what the validator found, never as a success. The smooth curves of
  // the timing leave the straight moves the search checked: a segment where the validator
  // finds anything stops at each waypoint instead (exactly those moves), until none is left.
  const auto tv = Clock::now();
  auto checks = settings.validation;
  if (checks.threads == 0) checks.threads = settings.threads;  // as many as the planning's
  for (;;) {
    result_ok.validation = validation::validatePlan(result_ok.plan, asked, model, checks);
    if (result_ok.validation.valid() || settings.timing.timing != trajectory::Timing::TimeOptimal) break;
    const std::size_t before = exact.size();
    for (const auto& v : result_ok.validation.violations)
      for (std::size_t i = 0; i < result_ok.plan.segments.size(); ++i) {
        const auto& ws = result_ok.plan.segments[i].waypoints;
        if (!ws.empty() && v.time >= ws.front().time - 1e-9 && v.time <= ws.back().time + 1e-9) exact.insert(i);
      }
    if (exact.size() == before) break;
    const auto& first = result_ok.validation.violations.front();
    report(format(
        "timing: the validator finds %zu violations on the smooth curves (the first at t = %.3f s: %s: %s); %zu "
        "segments stop at each waypoint instead",
        result_ok.validation.violation_count, first.time, first.kind.c_str(), first.message.c_str(), exact.size()));
    const auto stats = result_ok.plan.stats;
    result_ok.plan = untimed;
    result_ok.plan.stats = stats;
    exact = trajectory::timePlan(result_ok.plan, *model, settings.timing, exact);
  }
  result_ok.plan.stats.validation_time_s = since(tv);
  result_ok.plan.stats.stopping_segments = exact.size();
  if (const auto& verdict = result_ok.validation; !verdict.valid()) {
    const auto& v = verdict.violations.front();
    result_ok.status = ManipulationStatus::InvalidPlan;
    result_ok.reason = format(
        "the planned plan fails the independent validator (a planner bug): %zu violations, the first at t = %.3f s: "
        "%s: %s",
        verdict.violation_count, v.time, v.kind.c_str(), v.message.c_str());
  }
  return result_ok;
}

}  // namespace tangle::manipulation
