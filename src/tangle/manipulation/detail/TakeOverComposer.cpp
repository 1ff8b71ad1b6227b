// HandoverSpace's take-overs, holds and let-go checks, composed only of the steps of
// TakeOverSteps.h on the one HeldObject; each returns the failure of the step that failed.
#include <cmath>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/detail/HandoverSpace.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation::detail {

using util::format;

namespace {

// A step's failure as one of the take-over's: which arm it was, in what role.
Failure as(Failure f, Role role, std::optional<Action> action = {}) {
  f.role = role;
  if (action) f.action = *action;
  return f;
}

}  // namespace

void HandoverSpace::TakeOver::add(StepResult& step) {
  for (auto& s : step.segments) segments.push_back(std::move(s));
}

TakeOverResult HandoverSpace::failedTakeOver(const Candidate& c, bool put_down, Failure why) {
  const auto& info = arms_[static_cast<std::size_t>(c.arm)];
  const Grasp& grasp = grasps_.grasps[c.grasp];
  if (why.arm.empty()) why.arm = info.group;
  if (why.grasp.empty() && why.role == Role::Taker) why.grasp = grasp.name;
  if (!why.state) why.state = c.at;
  why.put_down = why.put_down || put_down;
  report(format("  %s %s at state %zu%s: %s", info.group.c_str(), grasp.name.c_str(), c.at,
                put_down ? " (put down)" : "", describe(why).c_str()));
  auto& known = failed_take_overs_[c.at];
  ++known.first;
  known.second = why;
  return TakeOverResult::failed(std::move(why));
}

TakeOverResult HandoverSpace::takeOver(const SearchNode& from, const Candidate& c) {
  const FollowResult& f = *follows_.find({from.id, c.arm, c.grasp, c.at});
  (void)motions_->takeUnchecked();  // left by a take-over that failed
  TakeOver t;
  t.root = from.arm < 0;
  t.put_down = !t.root && restsAt(c.at);
  // A put-down at the state after the holding arm's reach: that arm carries the object there.
  t.carry = !t.root && c.at > lastHeld(from);
  t.q = stateAt(from, t.carry ? lastHeld(from) : c.at);
  if (!t.root) t.old_hold.push_back({arms_[static_cast<std::size_t>(from.arm)].group, grasps_.grasps[from.grasp].name});
  object_->place(t.old_hold, path_[c.at]);
  if (t.put_down)
    if (auto why = putDown(from, c, t)) return failedTakeOver(c, t.put_down, std::move(*why));
  if (auto why = openHands(c, t)) return failedTakeOver(c, t.put_down, std::move(*why));
  if (auto why = approachAndClose(c, f, t)) return failedTakeOver(c, t.put_down, std::move(*why));
  if (!t.root && !t.put_down)
    if (auto why = oldArmAway(from, c, f, t)) return failedTakeOver(c, t.put_down, std::move(*why));

  Node node;
  node.q = t.q;
  node.segments = std::move(t.segments);
  node.follow = &f;
  node.arm = c.arm;
  node.grasp = c.grasp;
  node.at = c.at;
  const std::size_t id = pushNode(std::move(node));
  if (!farthest_ || c.reach > farthest_->reach) farthest_ = c;
  report(format("%s %s takes the object at state %zu and can carry it to state %zu of %zu",
                arms_[static_cast<std::size_t>(c.arm)].group.c_str(), grasps_.grasps[c.grasp].name.c_str(), c.at,
                c.reach - 1, path_.size() - 1));
  return TakeOverResult::to(id);
}

// Where the object rests, the holding hand puts it down (it stays where the hand leaves it),
// lets go and backs off; it tucks away unless it takes the object again itself.
std::optional<Failure> HandoverSpace::putDown(const SearchNode& from, const Candidate& c, TakeOver& t) {
  if (t.carry)
    if (auto why = carryTo(from, c.at, t.q, t.old_hold, t.segments)) return as(std::move(*why), Role::Holder);
  object_->place({}, object_->poseAt(t.q, t.old_hold));
  t.old_hold.clear();
  if (auto r = steps_->release(from.arm, t.q, {}); r.ok())
    t.add(r);
  else
    return as(std::move(r.failure), Role::Holder);
  if (auto r = steps_->retreat(from.arm, t.q, {}); r.ok())
    t.add(r);
  else
    return as(std::move(r.failure), Role::Holder);
  if (c.arm != from.arm) {
    if (auto r = steps_->transit(from.arm, t.q, tucked_, {}); r.ok())
      t.add(r);
    else
      return as(std::move(r.failure), Role::Holder, Action::Tuck);
  }
  return std::nullopt;
}

// At the start the other arms tuck away and every gripper opens; else the new arm's opens.
std::optional<Failure> HandoverSpace::openHands(const Candidate& c, TakeOver& t) {
  if (!t.root) {
    if (auto r = steps_->open(c.arm, t.q, t.old_hold); r.ok())
      t.add(r);
    else
      return as(std::move(r.failure), Role::Taker);
    return std::nullopt;
  }
  for (int other = 0; other < arms(); ++other) {
    if (other == c.arm) continue;
    if (auto r = steps_->tuck(other, t.q, {}); r.ok())
      t.add(r);
    else
      return as(std::move(r.failure), Role::Other, Action::Tuck);
  }
  for (int a = 0; a < arms(); ++a) {
    if (auto r = steps_->open(a, t.q, {}); r.ok())
      t.add(r);
    else
      return as(std::move(r.failure), a == c.arm ? Role::Taker : Role::Other);
  }
  return std::nullopt;
}

// The approach, found backwards (a straight retreat from the grasp along the tool's axis),
// and the transit to where it starts; the fingers close.
std::optional<Failure> HandoverSpace::approachAndClose(const Candidate& c, const FollowResult& f, TakeOver& t) {
  if (auto r = steps_->approach(c.arm, t.q, f.arm.front(), t.old_hold); r.ok())
    t.add(r);
  else
    return as(std::move(r.failure), Role::Taker);
  if (auto r = steps_->close(c.arm, grasps_.grasps[c.grasp], t.q, t.old_hold); r.ok())
    t.add(r);
  else
    return as(std::move(r.failure), Role::Taker);
  return std::nullopt;
}

// The old arm lets go, backs off along its own approach axis and tucks away (or stays where
// it backed off, when the new holder's follow passes it).
std::optional<Failure> HandoverSpace::oldArmAway(const SearchNode& from, const Candidate& c, const FollowResult& f,
                                                 TakeOver& t) {
  const auto& info = arms_[static_cast<std::size_t>(c.arm)];
  const std::vector<plan::Hold> new_hold{{info.group, grasps_.grasps[c.grasp].name}};
  if (auto r = steps_->release(from.arm, t.q, new_hold); r.ok())
    t.add(r);
  else
    return as(std::move(r.failure), Role::Holder);
  if (auto r = steps_->retreat(from.arm, t.q, new_hold); r.ok())
    t.add(r);
  else
    return as(std::move(r.failure), Role::Holder);
  auto away = steps_->transit(from.arm, t.q, tucked_, new_hold);
  if (away.ok()) {
    t.add(away);
    return std::nullopt;
  }
  if (auto why = clearOfFollow(t.q, info, new_hold, c.at, f)) {
    why->arm = arms_[static_cast<std::size_t>(from.arm)].group;
    why->tuck_detail = describeCause(away.failure);
    return as(std::move(*why), Role::Holder);
  }
  report(format("  %s stays where it backed off at state %zu: it cannot tuck away (%s), and %s's follow passes it",
                arms_[static_cast<std::size_t>(from.arm)].group.c_str(), c.at, describeCause(away.failure).c_str(),
                info.group.c_str()));
  return std::nullopt;
}

// An arm that cannot tuck away may stay where it is (where it backed off) when the new
// holder's whole follow from `at` passes it without a contact: the follow was measured with
// it tucked. Nothing when it does; else where it does not.
std::optional<Failure> HandoverSpace::clearOfFollow(const Eigen::VectorXd& q, const robot::GripperArm& holder,
                                                    const std::vector<plan::Hold>& holds, std::size_t at,
                                                    const FollowResult& f) {
  object_->place(holds, path_[at]);
  const auto& group = model_->group(holder.group);
  Eigen::VectorXd s = q;
  for (std::size_t k = 0; k < f.arm.size(); ++k) {
    robot::setGroupValues(group, f.arm[k], s);
    collision_.setPositions(s);
    if (const auto c = collision_.firstContact()) return Failure::collision(Action::Stay, c->a, c->b, at + k);
  }
  return std::nullopt;
}

// The holding arm of `from` carries the object from where it holds it (`q`, advanced) to
// path state `to` with a planned motion (the object attached; IK with the same grasp at the
// goal): a transfer segment, or why not.
std::optional<Failure> HandoverSpace::carryTo(const SearchNode& from, std::size_t to, Eigen::VectorXd& q,
                                              const std::vector<plan::Hold>& holds,
                                              std::vector<plan::Segment>& segments) {
  const auto& info = arms_[static_cast<std::size_t>(from.arm)];
  const auto& group = model_->group(info.group);
  const Grasp& grasp = grasps_.grasps[from.grasp];
  object_->place(holds, path_[to]);
  // The arm there: the first of a few IK solutions that touches nothing but the object.
  auto ik = settings_.follow.ik;
  std::optional<Eigen::VectorXd> there;
  Failure why = Failure::of(Action::Carry, Cause::Unreachable);
  for (std::uint32_t attempt = 0; attempt < settings_.carry_ik_attempts && !there; ++attempt) {
    ik.seed = settings_.seed * 7919u + static_cast<std::uint32_t>(to) * 31u + attempt;
    const auto goal =
        robot::solveIkGlobal(*model_, group, path_[to] * grasp.object_T_tool, robot::groupValues(group, q), ik, &q);
    ++stats_.ik_calls;
    if (!goal.success()) continue;
    Eigen::VectorXd at = q;
    robot::setGroupValues(group, goal.q, at);
    collision_.setPositions(at);
    if (const auto c = collision_.firstContact()) {
      why = Failure::collision(Action::Carry, c->a, c->b, to);
      continue;
    }
    there = goal.q;
  }
  if (!there) return why;
  auto r = motions_->plan(info.group, q, robot::groupValues(group, q), *there);
  if (!r.success()) return armMotionFailure(Action::Carry, info.group, r);
  // Waypoints at most carry_step apart: a transfer's steps are small.
  std::vector<Eigen::VectorXd> fine{r.path.front()};
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    const Eigen::VectorXd step = r.path[i] - r.path[i - 1];
    const auto n = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(step.cwiseAbs().maxCoeff() / settings_.carry_step)));
    for (std::size_t k = 1; k <= n; ++k)
      fine.push_back(r.path[i - 1] + step * (static_cast<double>(k) / static_cast<double>(n)));
  }
  segments.push_back(steps_->armSegment(plan::SegmentKind::Transfer, group, q, fine, holds));
  return std::nullopt;
}

std::optional<std::pair<std::size_t, std::size_t>> HandoverSpace::startHeld(int arm, std::size_t grasp_index) {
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
      follows_.keepHeld(followPath(collision_, info.group, info.gripper_links, grasps_.grasps[grasp_index], path_, 0,
                                   rest, now, settings_.follow, deadline_));
  stats_.following_time_s += std::chrono::duration<double>(Clock::now() - t0).count();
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
      f.failure = Failure::of(Action::Hold, Cause::JointJump);
      f.failure->state = kept;
      f.failure->arm = info.group;
    }
    f.followed = f.arm.size();
  }
  const Grasp& grasp = grasps_.grasps[grasp_index];
  const std::vector<plan::Hold> hold{{info.group, grasp.name}};
  (void)motions_->takeUnchecked();
  Eigen::VectorXd q = start_;
  std::vector<plan::Segment> segments;
  object_->place(hold, path_[0]);
  // The other arms open their hands and tuck away, as the follow was measured with them.
  for (int other = 0; other < arms(); ++other) {
    if (other == arm) continue;
    auto open = steps_->open(other, q, hold);
    auto tucked = open.ok() ? steps_->tuck(other, q, hold) : StepResult{};
    if (!open.ok() || !tucked.ok()) {
      report("  while " + info.group + " holds the object: " +
             describe(
                 as(open.ok() ? tucked.failure : open.failure, Role::Other, open.ok() ? Action::Tuck : Action::Open)));
      return std::nullopt;
    }
    for (auto* step : {&open, &tucked})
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
  const std::size_t id = pushNode(std::move(node));
  report(format("%s %s holds the object where it starts and can carry it to state %zu of %zu", info.group.c_str(),
                grasp.name.c_str(), f.followed > 0 ? f.followed - 1 : 0, path_.size() - 1));
  return std::make_pair(id, f.followed);
}

std::optional<Failure> HandoverSpace::finish(const SearchNode& node) {
  const auto& info = arms_[static_cast<std::size_t>(node.arm)];
  Eigen::VectorXd q = stateAt(node, path_.size() - 1);
  // The object rests where the hand leaves it (the goal, within the IK tolerance).
  object_->place({}, object_->poseAt(q, {{info.group, grasps_.grasps[node.grasp].name}}));
  auto release = steps_->release(node.arm, q, {});
  auto retreat = release.ok() ? steps_->retreat(node.arm, q, {}) : StepResult{};
  if (!release.ok() || !retreat.ok()) {
    Failure why = as(release.ok() ? retreat.failure : release.failure, Role::Holder);
    why.state = path_.size() - 1;
    report("  at the goal: " + describe(why));
    return why;
  }
  std::vector<plan::Segment> segments = std::move(release.segments);
  for (auto& s : retreat.segments) segments.push_back(std::move(s));
  finish_[node.id] = std::move(segments);
  return std::nullopt;
}

std::optional<Failure> HandoverSpace::confirm(const SearchNode& node) {
  auto why = motions_->certify(std::exchange(nodes_[node.id].unchecked, {}));
  if (why) {
    why->grasp = grasps_.grasps[node.grasp].name;
    why->state = node.at;
    report(format("  %s at state %zu: %s", why->grasp.c_str(), node.at, describe(*why).c_str()));
  }
  return why;
}

std::optional<Failure> HandoverSpace::checkLetGo(const SearchNode& node, std::size_t at) {
  if (at > lastHeld(node)) return std::nullopt;  // carried there first: the take-over finds out
  const auto key = std::make_pair(node.id, at);
  if (const auto it = let_go_.find(key); it != let_go_.end()) return it->second;
  // The object stays where it is (the new hand will hold it there); the old hand opens to one
  // of its openings and backs off with the other arms tucked. The new hand, once there, only
  // adds obstacles, so when this fails every take-over at `at` fails.
  const auto& info = arms_[static_cast<std::size_t>(node.arm)];
  const auto& group = model_->group(info.group);
  std::optional<Failure> why = Failure::of(Action::LetGo, Cause::FingersBlocked);
  // Widest first: a fixture near the object may leave room for a narrow one only.
  for (double opening : grasps_.finger_openings) {
    Eigen::VectorXd q = stateAt(node, at);
    object_->place({}, path_[at]);
    if (!steps_->fingers(plan::SegmentKind::Release, info, q, {opening}, {})) continue;
    const auto back = steps_->backOff(info.group, q, robot::groupValues(group, q));
    if (back.success()) {
      why.reset();
      break;
    }
    why = armMotionFailure(Action::LetGo, info.group, back);
  }
  if (why) {
    why->role = Role::Holder;
    why->arm = info.group;
    why->grasp = grasps_.grasps[node.grasp].name;
    why->state = at;
    report(format("  %s cannot let go and back off at state %zu: no handover there", info.group.c_str(), at));
  }
  let_go_.emplace(key, why);
  return why;
}

}  // namespace tangle::manipulation::detail
