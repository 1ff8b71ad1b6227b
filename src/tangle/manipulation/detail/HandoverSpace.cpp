#include "tangle/manipulation/detail/HandoverSpace.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation::detail {

using util::format;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

HandoverSpace::HandoverSpace(std::shared_ptr<const robot::RobotModel> model, const scene::Problem& problem,
                             const GraspSet& grasps, std::vector<geometry::Pose> path,
                             const ManipulationSettings& settings, Report report, plan::PlanStats& stats,
                             const std::vector<std::size_t>& carries)
    : model_(model->placedAt(problem.robotPose())),  // where the problem says the robot stands
      problem_(problem),
      grasps_(grasps),
      path_(std::move(path)),
      settings_(settings),
      report_(std::move(report)),
      stats_(stats),
      arms_(robot::grippingArms(*model_)),
      collision_(model_, *problem.scene, path_.front()),
      rests_(restingStates(*problem.scene, path_, settings.put_down)),
      workers_(model_, *problem.scene, path_.front(),
               settings.threads > 0 ? settings.threads : std::max(1u, std::thread::hardware_concurrency())) {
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
  start_ = startConfiguration(*model_, problem_);
  tucked_ = model_->withState(problem_.rest_state, start_);
  object_.emplace(*model_, arms_, grasps_, collision_);
  // The paper strategy plans the take-over of every grasp that holds; the arm paths of those
  // it follows are certified when it does (confirm), not all of them as they are planned.
  const bool defer = settings_.search.strategy == Strategy::Paper && settings_.arm.certify_resolution > 0;
  motions_.emplace(collision_, *object_, settings_.arm, defer, stats_);
  steps_.emplace(model_, arms_, grasps_, collision_, *object_, *motions_, tucked_);
  for (const auto& arm : arms_) {
    moved_by_arm_.push_back(robot::linksMovedBy(*model_, model_->group(arm.group)));
    fixed_to_tool_.push_back(robot::linksFixedToTip(*model_, model_->group(arm.group)));
  }
  stats_.threads = workers_.threads();
  nodes_.push_back(Node{});  // the root: the robot at its start, the object resting at the path's start
  nodes_.back().q = start_;
}

void HandoverSpace::setDeadline(Clock::time_point deadline) {
  deadline_ = deadline;
  motions_->setDeadline(deadline);
}

// ---- follows ----

std::size_t HandoverSpace::followLength(const SearchNode& from, int arm, std::size_t grasp, std::size_t at) {
  const FollowCache::Key key{from.id, arm, grasp, at};
  if (const FollowResult* known = follows_.find(key)) return known->followed;
  const auto t0 = Clock::now();
  FollowResult f = measureFollow(collision_, from, arm, grasp, at,
                                 [&](std::size_t attempt, const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) {
                                   if (const FollowResult* hit = follows_.known(arm, grasp, at, attempt, rest)) {
                                     FollowResult copy = *hit;
                                     copy.ik_calls = 0;  // counted when it was computed
                                     return copy;
                                   }
                                   return follows_.remember(arm, grasp, at, attempt, rest,
                                                            followFrom(collision_, arm, grasp, at, rest, seed));
                                 });
  stats_.following_time_s += since(t0);
  stats_.ik_calls += f.ik_calls;
  ++stats_.follow_calls;
  return follows_.store(key, std::move(f)).followed;
}

// The follows the search is about to ask for, computed at once on every core: each on a
// collision model of its own, none writing anything shared; the follows found are then
// stored in the order asked, so followLength() answers as if it had computed them itself.
void HandoverSpace::prepareFollows(const SearchNode& from, std::size_t at,
                                   const std::vector<std::pair<int, std::size_t>>& asked) {
  std::vector<std::pair<int, std::size_t>> todo;
  for (const auto& [arm, grasp] : asked)
    if (!follows_.find({from.id, arm, grasp, at})) todo.emplace_back(arm, grasp);
  if (std::min(todo.size(), workers_.threads()) < 2) return;
  const auto t0 = Clock::now();
  struct Fresh {
    std::size_t attempt;
    Eigen::VectorXd rest;
    FollowResult follow;
  };
  std::vector<std::vector<Fresh>> fresh(todo.size());
  workers_.run(todo.size(), [&](std::size_t i, robot::RobotCollision& collision) {
    const int arm = todo[i].first;  // plain names, not a structured binding: clang 14 cannot capture those
    const std::size_t grasp = todo[i].second;
    (void)measureFollow(collision, from, arm, grasp, at,
                        [&](std::size_t attempt, const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) {
                          if (const FollowResult* hit = follows_.known(arm, grasp, at, attempt, rest)) return *hit;
                          fresh[i].push_back({attempt, rest, followFrom(collision, arm, grasp, at, rest, seed)});
                          return fresh[i].back().follow;
                        });
  });
  for (std::size_t i = 0; i < todo.size(); ++i)
    for (auto& x : fresh[i]) {
      stats_.ik_calls += x.follow.ik_calls;
      x.follow.ik_calls = 0;  // counted here: followLength() finds it known
      follows_.remember(todo[i].first, todo[i].second, at, x.attempt, std::move(x.rest), std::move(x.follow));
    }
  stats_.following_time_s += since(t0);
}

std::optional<Failure> HandoverSpace::followFailure(const SearchNode& from, int arm, std::size_t grasp,
                                                    std::size_t at) const {
  const FollowResult* f = follows_.find({from.id, arm, grasp, at});
  return f ? f->failure : std::nullopt;
}

// The robot as node `from` leaves it for `arm` to follow from `at`: every other arm tucked,
// its fingers open; the following arm's fingers closed on its grasp.
Eigen::VectorXd HandoverSpace::restFor(const SearchNode& from, int arm, std::size_t at) const {
  Eigen::VectorXd rest = stateAt(from, std::min(at, lastHeld(from)));
  for (int other = 0; other < arms(); ++other) {
    if (other == arm) continue;
    tuck(rest, other);
    rest[arms_[static_cast<std::size_t>(other)].finger] = grasps_.finger_open;
  }
  return rest;
}

// The follow of `arm` with `grasp` taking the object at path state `at`, on `collision` (the
// space's own, or a worker's: nothing else is written). IK branches in order, `follow(attempt,
// rest, seed)` giving each one's follow; the longest wins.
FollowResult HandoverSpace::measureFollow(
    robot::RobotCollision& collision, const SearchNode& from, int arm, std::size_t grasp, std::size_t at,
    const std::function<FollowResult(std::size_t, const Eigen::VectorXd&, const Eigen::VectorXd&)>& follow) const {
  Eigen::VectorXd rest = restFor(from, arm, at);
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
        seed[i] =
            std::uniform_real_distribution<double>(v.continuous ? -M_PI : v.lower, v.continuous ? M_PI : v.upper)(rng);
      }
    FollowResult g = follow(attempt, rest, seed);
    f.ik_calls += g.ik_calls;
    // A handover needs room for both hands: the new grasp, fingers open, beside the old arm
    // where it holds the object now (the follow above had it tucked). Where the object
    // rests, the old hand puts it down and leaves first.
    if (from.arm >= 0 && g.followed > 0 && !restsAt(at)) {
      bool every_branch = false;
      if (auto why = roomBesideHolder(collision, from, arm, at, g.arm.front(), every_branch)) {
        g.followed = 0;
        g.arm.clear();
        g.stop = FollowStop::Collision;
        g.failure = std::move(why);
        g.every_branch = every_branch;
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

// The new hand open at its grasp (`grasp_values`) beside the holding arm of `from` at `at`:
// nothing when they clear each other, else the contact (`every_branch`: the new gripper
// where the grasp puts it touches the holding arm or the object, on any IK branch).
std::optional<Failure> HandoverSpace::roomBesideHolder(robot::RobotCollision& collision, const SearchNode& from,
                                                       int arm, std::size_t at, const Eigen::VectorXd& grasp_values,
                                                       bool& every_branch) const {
  const auto& info = arms_[static_cast<std::size_t>(arm)];
  Eigen::VectorXd both = stateAt(from, at);
  robot::setGroupValues(model_->group(info.group), grasp_values, both);
  both[info.finger] = grasps_.finger_open;
  const auto& holder = arms_[static_cast<std::size_t>(from.arm)];
  collision.detachObject();
  collision.attachObject(model_->group(holder.group).tip_link,
                         grasps_.grasps[from.grasp].object_T_tool.inverse(Eigen::Isometry), holder.gripper_links);
  collision.setPositions(both);
  const auto c = collision.firstContact();
  if (!c) return std::nullopt;
  collision.setMovingLinks(moved_by_arm_[static_cast<std::size_t>(arm)]);
  every_branch = collision.firstContactOf(fixed_to_tool_[static_cast<std::size_t>(arm)]).has_value();
  collision.setMovingLinks({});
  Failure why = Failure::collision(Action::Room, c->a, c->b, at);
  why.arm = info.group;
  return why;
}

FollowResult HandoverSpace::followFrom(robot::RobotCollision& collision, int arm, std::size_t grasp, std::size_t at,
                                       const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) const {
  const auto& info = arms_[static_cast<std::size_t>(arm)];
  collision.detachObject();
  // A follow ends before a carried put-down: level 1 certified no motion into it.
  const auto piece = pieces_.upper_bound(at);
  const auto& along = piece == pieces_.end() ? path_ : piece->second;
  return followPath(collision, info.group, info.gripper_links, grasps_.grasps[grasp], along, at, rest, seed,
                    settings_.follow, deadline_);
}

// ---- the robot's states along a chain ----

void HandoverSpace::tuck(Eigen::VectorXd& q, int arm) const {
  const auto& g = model_->group(arms_[static_cast<std::size_t>(arm)].group);
  robot::setGroupValues(g, robot::groupValues(g, tucked_), q);
}

std::size_t HandoverSpace::lastHeld(const SearchNode& n) const {
  if (n.arm < 0) return 0;
  const Node& node = nodes_[n.id];
  return node.at + node.follow->arm.size() - 1;
}

Eigen::VectorXd HandoverSpace::stateAt(const SearchNode& n, std::size_t k) const {
  const Node& node = nodes_[n.id];
  Eigen::VectorXd q = node.q;
  if (n.arm >= 0)
    robot::setGroupValues(model_->group(arms_[static_cast<std::size_t>(n.arm)].group), node.follow->arm[k - node.at],
                          q);
  return q;
}

std::size_t HandoverSpace::pushNode(Node node) {
  node.unchecked = motions_->takeUnchecked();
  nodes_.push_back(std::move(node));
  return nodes_.size() - 1;
}

void HandoverSpace::noCandidates(const SearchNode& node, std::size_t at, std::size_t best) {
  report(format("  no grasp takes the object at state %zu and carries it past state %zu (farthest: %s)", at,
                node.reach - (node.reach > 0), best > 0 ? std::to_string(best - 1).c_str() : "none holds it there"));
}

std::string HandoverSpace::blockedAt(std::size_t state) const {
  // Every follow that got the object to `state - 1` and failed at `state`, by cause.
  std::map<std::string, std::size_t> causes;
  std::size_t n = 0;
  for (const auto& [key, f] : follows_.asked()) {
    if (f.complete || f.stop == FollowStop::OutOfTime || f.followed == 0 || std::get<3>(key) + f.followed != state)
      continue;
    ++n;
    std::string cause = f.stop == FollowStop::Unreachable ? "out of the arm's reach"
                        : f.stop == FollowStop::Jump      ? "a joint jump"
                                                          : "a collision";
    if (f.stop == FollowStop::Collision && f.failure && f.failure->cause == Cause::Collision)
      cause = f.failure->action == Action::Room ? "no room beside the holding arm (" + describeCause(*f.failure) + ")"
                                                : describeCause(*f.failure);
    ++causes[cause];
  }
  if (n == 0) {
    // No grasp stopped there: the take-overs there failed (a put-down carried there, say).
    const auto it = failed_take_overs_.find(state);
    if (it == failed_take_overs_.end()) return {};
    return format("%zu take-over%s there failed, the last: %s", it->second.first, it->second.first == 1 ? "" : "s",
                  describe(it->second.second).c_str());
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

std::vector<plan::Segment> HandoverSpace::assemble(const std::vector<SearchNode>& chain) const {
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

}  // namespace tangle::manipulation::detail
