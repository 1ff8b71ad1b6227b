#include "tangle/manipulation/RobotPlacement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <tuple>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation {

namespace {

using util::format;

// Better: the start free, more states reached, more arm reaches, then less moved.
struct Better {
  double turn_weight;
  bool operator()(const RobotPlacement& a, const RobotPlacement& b) const {
    return std::make_tuple(a.start_free, a.reached, a.arm_reaches, -(a.shift + turn_weight * std::abs(a.turn))) >
           std::make_tuple(b.start_free, b.reached, b.arm_reaches, -(b.shift + turn_weight * std::abs(b.turn)));
  }
};

// What one placement is scored with: the sampled states and the grasps' reach.
struct Scorer {
  const scene::Problem& problem;
  const robot::RobotModel& model;
  std::vector<geometry::Pose> states;  // the sampled object poses
  GraspReach reach;

  Scorer(const scene::Problem& p, const robot::RobotModel& m, const GraspSet& g,
         const std::vector<geometry::Pose>& path, const RobotPlacementSettings& s, std::uint32_t seed)
      : problem(p), model(m), reach(m, g, s.grasps_tried, s.ik_restarts, seed) {
    const std::size_t n = std::max<std::size_t>(2, s.path_samples);
    for (std::size_t i = 0; i < n && !path.empty(); ++i) states.push_back(path[i * (path.size() - 1) / (n - 1)]);
  }

  // `rest`: the robot's start with every arm at rest; `start`: as the problem starts it.
  RobotPlacement score(RobotPlacement p, const Eigen::VectorXd& start, const Eigen::VectorXd& rest, std::size_t beat) {
    const auto placed = model.placedAt(p.robot_pose);
    robot::RobotCollision collision(placed, *problem.scene, states.front());
    p.arms = reach.arms().size();
    p.start_free = placed->withinLimits(start) && collision.isValid(start);
    if (!p.start_free) return p;
    robot::RobotData data;
    robot::forwardKinematics(*placed, rest, data);
    for (std::size_t k = 0; k < states.size(); ++k) {
      if (p.reached + (states.size() - k) < beat) return p;  // cannot beat the best any more
      ++p.samples;
      bool any = false;
      for (std::size_t a = 0; a < p.arms; ++a)
        if (reach.reaches(*placed, collision, data, a, states[k], rest)) {
          any = true;
          ++p.arm_reaches;
        }
      if (any) ++p.reached;
    }
    return p;
  }
};

}  // namespace

GraspReach::GraspReach(const robot::RobotModel& model, const GraspSet& grasps, std::size_t grasps_tried,
                       int ik_restarts, std::uint32_t seed)
    : grasps_(grasps), arms_(robot::grippingArms(model)) {
  const std::size_t k = std::min(grasps.grasps.size(), std::max<std::size_t>(1, grasps_tried));
  for (std::size_t i = 0; i < k; ++i) tried_.push_back(i * grasps.grasps.size() / k);
  for (const auto& arm : arms_) {
    const auto& group = model.group(arm.group);
    int first = -1;
    for (int j : group.chain)
      if (model.joints()[static_cast<std::size_t>(j)].variable >= 0) {
        first = j;
        break;
      }
    first_joint_.push_back(first);
    reach_.push_back(first >= 0 ? robot::reachBelow(model, first) : 0.0);
  }
  ik_.max_restarts = std::max(1, ik_restarts);
  ik_.time_limit = 1.0;  // a safety net: restarts bound it
  ik_.seed = seed;
}

bool GraspReach::reaches(const robot::RobotModel& placed, robot::RobotCollision& collision,
                         const robot::RobotData& data, std::size_t a, const geometry::Pose& object,
                         const Eigen::VectorXd& rest) {
  for (std::size_t g : tried_)
    if (reachesWith(placed, collision, data, a, object, rest, g)) return true;
  return false;
}

bool GraspReach::reachesWith(const robot::RobotModel& placed, robot::RobotCollision& collision,
                             const robot::RobotData& data, std::size_t a, const geometry::Pose& object,
                             const Eigen::VectorXd& rest, std::size_t g, bool opens) {
  const auto& group = placed.group(arms_[a].group);
  const auto& j = placed.joints()[static_cast<std::size_t>(first_joint_[a])];
  const Eigen::Vector3d shoulder = (data.link_poses[static_cast<std::size_t>(j.parent_link)] * j.origin).translation();
  const Grasp& grasp = grasps_.grasps.at(g);
  const geometry::Pose target = object * grasp.object_T_tool;
  if ((target.translation() - shoulder).norm() > reach_[a]) return false;
  ++ik_calls_;
  const auto r = robot::solveIkGlobal(placed, group, target, robot::groupValues(group, rest), ik_, &rest);
  if (!r.success()) return false;
  Eigen::VectorXd q = rest;
  robot::setGroupValues(group, r.q, q);
  if (arms_[a].finger >= 0) q[arms_[a].finger] = grasps_.closedFor(grasp);
  if (!placed.withinLimits(q)) return false;
  collision.detachObject();
  collision.setObjectPose(object);
  collision.setPositions(q);
  collision.attachObject(group.tip_link, grasp.object_T_tool.inverse(Eigen::Isometry), arms_[a].gripper_links);
  bool free = !collision.firstContact();
  if (free && opens && arms_[a].finger >= 0) {
    // The narrowest of the openings a release tries (the widest first).
    double opening = grasps_.finger_open;
    for (double o : grasps_.finger_openings) opening = std::min(opening, o);
    q[arms_[a].finger] = opening;
    collision.setPositions(q);
    free = !collision.firstContact();
  }
  collision.detachObject();
  return free;
}

std::string RobotPlacement::describe() const {
  const auto& r = robot_pose.linear();
  std::string s = format("at x %+.3f m, y %+.3f m, heading %+.1f deg", robot_pose.translation().x(),
                         robot_pose.translation().y(), std::atan2(r(1, 0), r(0, 0)) * 180.0 / M_PI);
  for (const auto& [name, value] : joints) s += format(", %s %.3f", name.c_str(), value);
  if (!start_free) return s + ": the robot's start configuration touches something there";
  return s + format(": %zu of %zu path states in reach (%zu arm reaches of %zu)", reached, samples, arm_reaches,
                    samples * arms);
}

std::string RobotPlacementResult::summary() const {
  if (!moved())
    return format("the robot stays where the problem puts it (%s; %zu placements scored)", asked.describe().c_str(),
                  evaluated);
  return format(
      "the robot stands %.3f m and %.1f deg from where the problem puts it: %s; there: %s (%zu placements scored)",
      chosen.shift, chosen.turn * 180.0 / M_PI, chosen.describe().c_str(), asked.describe().c_str(), evaluated);
}

std::vector<int> placementJoints(const robot::RobotModel& model, const RobotPlacementSettings& settings) {
  std::vector<bool> planned(model.variables().size(), false);
  for (const auto& arm : robot::grippingArms(model)) {
    for (int v : model.group(arm.group).variables) planned[static_cast<std::size_t>(v)] = true;
    if (arm.finger >= 0) planned[static_cast<std::size_t>(arm.finger)] = true;
  }
  std::vector<int> searched;
  if (settings.joints.empty()) {
    for (std::size_t i = 0; i < planned.size(); ++i)
      if (!planned[i] && std::isfinite(model.variables()[i].lower) && std::isfinite(model.variables()[i].upper))
        searched.push_back(static_cast<int>(i));
    return searched;
  }
  for (const auto& name : settings.joints) {
    int v = -1;
    try {
      v = model.variableIndex(name);
    } catch (const std::out_of_range& e) {
      throw std::invalid_argument(e.what());
    }
    if (planned[static_cast<std::size_t>(v)])
      throw std::invalid_argument("joint '" + name +
                                  "' is moved by an arm or its gripper; a placement sets only other joints");
    if (!std::isfinite(model.variables()[static_cast<std::size_t>(v)].lower) ||
        !std::isfinite(model.variables()[static_cast<std::size_t>(v)].upper))
      throw std::invalid_argument("joint '" + name + "' has no finite limits to search within");
    searched.push_back(v);
  }
  return searched;
}

scene::Problem placedProblem(const scene::Problem& problem, const RobotPlacement& placement) {
  scene::Problem placed = problem;
  placed.robot_pose = placement.robot_pose;
  for (const auto& [name, value] : placement.joints) placed.robot_start.joints[name] = value;
  return placed;
}

RobotPlacementResult searchRobotPlacement(const scene::Problem& problem, const robot::RobotModel& model,
                                          const GraspSet& grasps, const std::vector<geometry::Pose>& path,
                                          const RobotPlacementSettings& settings, std::uint32_t seed) {
  if (path.empty()) throw std::invalid_argument("robot placement: the object path is empty");
  if (!(settings.max_shift >= 0) || !(settings.max_turn >= 0) || !std::isfinite(settings.max_shift) ||
      !std::isfinite(settings.max_turn))
    throw std::invalid_argument("robot placement: max_shift and max_turn must be finite and not negative");
  Scorer scorer(problem, model, grasps, path, settings, seed);
  const Eigen::VectorXd start = startConfiguration(model, problem);

  const std::vector<int> searched = placementJoints(model, settings);
  auto restFor = [&](const Eigen::VectorXd& q) { return model.withState(problem.rest_state, q); };

  RobotPlacementResult result;
  const geometry::Pose asked_pose = problem.robotPose();
  RobotPlacement asked;
  asked.robot_pose = asked_pose;
  for (int v : searched) asked.joints[model.variables()[static_cast<std::size_t>(v)].name] = start[v];
  result.asked = scorer.score(asked, start, restFor(start), 0);
  result.chosen = result.asked;
  result.evaluated = 1;
  const std::size_t all = scorer.states.size();
  if (result.asked.start_free && result.asked.reached == all &&
      result.asked.arm_reaches == all * scorer.reach.arms().size()) {
    result.ik_calls = scorer.reach.ikCalls();
    return result;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Better better{settings.turn_weight};
  for (std::size_t c = 0; c < settings.candidates; ++c) {
    RobotPlacement p;
    const double dx = settings.max_shift * unit(rng), dy = settings.max_shift * unit(rng),
                 turn = settings.max_turn * unit(rng);
    p.robot_pose =
        asked_pose * geometry::makePose(Eigen::Vector3d(dx, dy, 0),
                                        Eigen::Quaterniond(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())));
    p.shift = std::hypot(dx, dy);
    p.turn = turn;
    Eigen::VectorXd q = start;
    for (int v : searched) {
      const auto& var = model.variables()[static_cast<std::size_t>(v)];
      q[v] = var.lower + (var.upper - var.lower) * 0.5 * (1.0 + unit(rng));
      p.joints[var.name] = q[v];
    }
    const auto& best = result.chosen;
    p = scorer.score(p, q, restFor(q), best.start_free ? best.reached : 0);
    ++result.evaluated;
    if (p.samples == all && better(p, result.asked)) result.ranked.push_back(p);
    if (p.samples == all && better(p, result.chosen)) result.chosen = p;
  }
  std::stable_sort(result.ranked.begin(), result.ranked.end(), better);
  if (result.ranked.size() > 1 + settings.fallbacks) result.ranked.resize(1 + settings.fallbacks);
  result.ik_calls = scorer.reach.ikCalls();
  return result;
}

}  // namespace tangle::manipulation
