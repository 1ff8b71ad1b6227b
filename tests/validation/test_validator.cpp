// The independent validator: a planned plan passes; a plan broken in each way the issue names
// (a teleport, a drop, a collision, a joint-limit breach, a mismatched grasp) is rejected with
// a violation of that kind at the right time.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/trajectory/TimeParameterization.h"
#include "tangle/validation/PlanValidator.h"
#include "tangle/validation/ReplayCollision.h"
#include "tangle/validation/ReplayShapes.h"
#include "tangle/validation/UrdfKinematics.h"

using namespace tangle;

namespace {

const std::filesystem::path kDir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";

struct Planned {
  scene::Problem problem;
  std::shared_ptr<const robot::RobotModel> model;
  plan::Plan plan;
};

Planned planned(const std::string& name, trajectory::Timing timing = trajectory::Timing::TimeOptimal) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Planned r;
  r.problem = scene::loadProblem(kDir / (name + ".yaml"));
  r.model = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                    std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
  const auto grasps = manipulation::loadGraspSet(r.problem.scene->object.grasps_file);
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(r.problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  settings.threads = 1;
  settings.timing.timing = timing;
  const auto result = manipulation::planManipulation(r.problem, r.model, grasps, roadmap, settings);
  if (!result.success()) throw std::runtime_error(name + " did not plan: " + result.reason);
  r.plan = result.plan;
  return r;
}

const Planned& takeout() {
  static const Planned p = [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    Planned r;
    r.problem = scene::loadProblem(kDir / "takeout.yaml");
    r.model = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                      std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
    const auto grasps = manipulation::loadGraspSet(r.problem.scene->object.grasps_file);
    auto roadmap =
        std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(r.problem.scene->roadmap_file));
    const manipulation::ManipulationSettings settings;
    const auto result = manipulation::planManipulation(r.problem, r.model, grasps, roadmap, settings);
    if (!result.success()) throw std::runtime_error("TakeOut did not plan: " + result.reason);
    r.plan = result.plan;
    return r;
  }();
  return p;
}

bool has(const validation::ValidationReport& r, const std::string& kind, double from = -1, double to = 1e9) {
  for (const auto& v : r.violations)
    if (v.kind == kind && v.time >= from - 1e-9 && v.time <= to + 1e-9) return true;
  return false;
}

std::string list(const validation::ValidationReport& r) {
  std::string s;
  for (const auto& v : r.violations) s += v.kind + " at " + std::to_string(v.time) + ": " + v.message + "\n";
  return s;
}

validation::ValidationReport check(const plan::Plan& plan) {
  return validation::validatePlan(plan, takeout().problem, takeout().model);
}

// The first segment of a kind (and, optionally, moving a given arm).
plan::Segment& segment(plan::Plan& plan, plan::SegmentKind kind, std::size_t skip = 0) {
  for (auto& s : plan.segments)
    if (s.kind == kind && s.waypoints.size() >= 2 && skip-- == 0) return s;
  throw std::runtime_error("no such segment");
}

// The first transfer's hold re-gripped with `grasp` (the file grasp it used, moved by
// `tool_T_moved` in its tool frame), the object carried consistently with it wherever that arm
// held with that grasp: the plan's grasp `name`. Returns the times it spans.
std::pair<double, double> regrip(plan::Plan& p, const std::string& name, const geometry::Pose& tool_T_moved) {
  const auto grasps = manipulation::loadGraspSet(takeout().problem.scene->object.grasps_file);
  const auto hold = segment(p, plan::SegmentKind::Transfer).held_by.front();
  const auto g = *std::find_if(grasps.grasps.begin(), grasps.grasps.end(),
                               [&](const manipulation::Grasp& x) { return x.name == hold.grasp; });
  const plan::PlanGrasp moved{name, g.object_T_tool * tool_T_moved, grasps.closedFor(g)};
  p.grasps.push_back(moved);
  const auto& group = takeout().model->group(hold.arm);
  double from = 1e9, to = -1;
  for (auto& s : p.segments)
    for (auto& h : s.held_by)
      if (h.arm == hold.arm && h.grasp == hold.grasp) {
        h.grasp = name;
        for (auto& w : s.waypoints)
          w.object = robot::tipPose(*takeout().model, group, w.q) * moved.object_T_tool.inverse(Eigen::Isometry);
        from = std::min(from, s.waypoints.front().time);
        to = std::max(to, s.waypoints.back().time);
      }
  return {from, to};
}

}  // namespace

TEST(Validator, ThePlannedPlanIsValid) {
  const auto r = check(takeout().plan);
  EXPECT_TRUE(r.valid()) << list(r);
  EXPECT_GT(r.states_checked, takeout().plan.waypointCount());
}

TEST(Validator, RejectsATeleport) {
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transit);
  const double t = s.waypoints.front().time;
  for (auto& w : s.waypoints) w.time = t;  // the whole transit in no time
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "teleport", t, t)) << list(r);
}

TEST(Validator, RejectsADrop) {
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transfer, 1);  // the second transfer: mid-task
  s.held_by.clear();
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "drop", s.waypoints.front().time, s.waypoints.back().time)) << list(r);
}

TEST(Validator, RejectsACollision) {
  plan::Plan p = takeout().plan;
  const auto& model = *takeout().model;
  // The free arm's transit, bent through the card: its tool frame at the card's centre.
  auto& s = segment(p, plan::SegmentKind::Transit, 1);
  const auto& group = model.group(s.arm);
  robot::IkSettings ik;
  ik.time_limit = 0.5;
  const auto inside =
      robot::solveIkGlobal(model, group, takeout().problem.scene->referencePose(),
                           robot::groupValues(group, s.waypoints.front().q), ik, &s.waypoints.front().q);
  ASSERT_TRUE(inside.success()) << inside.reason;
  const std::size_t k = s.waypoints.size() / 2;
  robot::setGroupValues(group, inside.q, s.waypoints[k].q);
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "collision", s.waypoints.front().time, s.waypoints.back().time)) << list(r);
}

// A long plan is replayed in pieces at once: the same report on one thread or on three, a
// plan with collisions in several segments (far apart in time: in different pieces) included.
TEST(Validator, TheReportIsTheSameOnAnyNumberOfThreads) {
  plan::Plan p = takeout().plan;
  const auto& model = *takeout().model;
  robot::IkSettings ik;
  ik.time_limit = 0.5;
  for (std::size_t skip : {0, 1, 2}) {
    auto& s = segment(p, plan::SegmentKind::Transit, skip);
    const auto& group = model.group(s.arm);
    const auto inside =
        robot::solveIkGlobal(model, group, takeout().problem.scene->referencePose(),
                             robot::groupValues(group, s.waypoints.front().q), ik, &s.waypoints.front().q);
    ASSERT_TRUE(inside.success()) << inside.reason;
    robot::setGroupValues(group, inside.q, s.waypoints[s.waypoints.size() / 2].q);
  }
  validation::ValidationSettings one, three;
  one.threads = 1;
  three.threads = 3;
  const auto a = validation::validatePlan(p, takeout().problem, takeout().model, one);
  const auto b = validation::validatePlan(p, takeout().problem, takeout().model, three);
  EXPECT_FALSE(a.valid());
  EXPECT_EQ(a.violation_count, b.violation_count);
  EXPECT_EQ(a.states_checked, b.states_checked);
  EXPECT_EQ(list(a), list(b));
  EXPECT_GE(a.violation_count, 3u);
}

TEST(Validator, RejectsAJointLimitBreach) {
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transit);
  const int elbow = takeout().model->variableIndex(s.arm.substr(0, 1) + "_elbow_flex_joint");
  auto& w = s.waypoints.back();
  w.q[elbow] = -2.6;  // limit -2.3213
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "joint_limits", w.time, w.time)) << list(r);
}

TEST(Validator, TheTimedPlanKeepsItsLimitsAndAFasterOneIsRejected) {
  const auto& plan = takeout().plan;
  for (const auto& s : plan.segments)
    for (const auto& w : s.waypoints) ASSERT_EQ(w.qd.size(), w.q.size());  // timed throughout
  const auto r = check(plan);
  EXPECT_GT(r.max_velocity_ratio, 0.1);
  EXPECT_LE(r.max_velocity_ratio, 1.0 + 1e-9);
  EXPECT_GT(r.max_acceleration_ratio, 0.1);
  EXPECT_LE(r.max_acceleration_ratio, 1.0 + 1e-9);
  // The longest transit run twice as fast: velocities x 2, accelerations x 4.
  plan::Plan p = plan;
  std::size_t longest = 0;
  for (std::size_t i = 0; i < p.segments.size(); ++i)
    if (p.segments[i].kind == plan::SegmentKind::Transit &&
        p.segments[i].waypoints.size() > p.segments[longest].waypoints.size())
      longest = i;
  const double t0 = p.segments[longest].waypoints.front().time, t1 = p.segments[longest].waypoints.back().time;
  for (std::size_t i = longest; i < p.segments.size(); ++i)
    for (auto& w : p.segments[i].waypoints) {
      if (i == longest) {
        w.time = t0 + 0.5 * (w.time - t0);
        w.qd *= 2.0;
        w.qdd *= 4.0;
      } else {
        w.time -= 0.5 * (t1 - t0);
      }
    }
  const auto fast = check(p);
  EXPECT_FALSE(fast.valid());
  EXPECT_TRUE(has(fast, "velocity", t0, t0 + 0.5 * (t1 - t0)) || has(fast, "acceleration", t0, t0 + 0.5 * (t1 - t0)))
      << list(fast);
  EXPECT_GT(fast.max_acceleration_ratio, 1.0);
}

TEST(Validator, BetweenTimedWaypointsItReplaysTheQuintic) {
  // A velocity of 1000 rad/s given at one waypoint of a transit: the quintic to the next swings
  // the elbow far past its limit (the straight line between them does not), and the replay
  // checks the states along that swing.
  const auto base = check(takeout().plan);
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transit);
  const int elbow = takeout().model->variableIndex(s.arm.substr(0, 1) + "_elbow_flex_joint");
  auto& a = s.waypoints[s.waypoints.size() / 2 - 1];
  const auto& b = s.waypoints[s.waypoints.size() / 2];
  a.qd[elbow] = 1000.0;
  const auto r = check(p);
  EXPECT_TRUE(has(r, "joint_limits", a.time, b.time)) << list(r);
  EXPECT_TRUE(has(r, "velocity", a.time, b.time)) << list(r);
  EXPECT_GT(r.states_checked, base.states_checked + 100);
  // Velocities without accelerations are malformed.
  plan::Plan q = takeout().plan;
  segment(q, plan::SegmentKind::Transit).waypoints.front().qdd.resize(0);
  EXPECT_TRUE(has(check(q), "format")) << list(check(q));
}

TEST(Validator, RejectsAMismatchedGrasp) {
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transfer);
  s.held_by.front().grasp =
      s.held_by.front().grasp == "aligned_150_regular" ? "aligned_210_regular" : "aligned_150_regular";
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "grasp", s.waypoints.front().time, s.waypoints.back().time)) << list(r);
}

TEST(Validator, RejectsAnOpenGripperThatHolds) {
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transfer);
  const auto arms = robot::grippingArms(*takeout().model);
  for (const auto& a : arms)
    if (a.group == s.held_by.front().arm)
      for (auto& w : s.waypoints) w.q[a.finger] = 0.015;
  const auto r = check(p);
  EXPECT_TRUE(has(r, "open_gripper", s.waypoints.front().time, s.waypoints.back().time)) << list(r);
}

TEST(Validator, RejectsAWrongStartAndGoal) {
  plan::Plan p = takeout().plan;
  p.segments.front().waypoints.front().q[0] += 0.2;
  p.segments.back().waypoints.back().object.translation().z() += 0.01;
  const auto r = check(p);
  EXPECT_TRUE(has(r, "start")) << list(r);
  EXPECT_TRUE(has(r, "goal") || has(r, "drop")) << list(r);
}

TEST(Validator, RejectsAPlanForAnotherRobotOrProblem) {
  plan::Plan p = takeout().plan;
  p.problem = "change_hole";
  EXPECT_TRUE(has(check(p), "format"));
  p = takeout().plan;
  p.variables.pop_back();
  EXPECT_TRUE(has(check(p), "format"));
}

// A segment starts where the one before ended: deleting a transit (the times kept, so no speed
// is exceeded) leaves a seam that is reported, and the move across it is replayed too.
TEST(Validator, RejectsADeletedSegment) {
  plan::Plan p = takeout().plan;
  std::size_t index = 0;
  while (index < p.segments.size() &&
         !(p.segments[index].kind == plan::SegmentKind::Transit && index > 0 &&
           p.segments[index].waypoints.size() > 2 &&
           (p.segments[index].waypoints.front().q - p.segments[index].waypoints.back().q).cwiseAbs().maxCoeff() > 0.3))
    ++index;
  ASSERT_LT(index, p.segments.size()) << "no transit that moves far";
  const double t = p.segments[index + 1].waypoints.front().time;
  p.segments.erase(p.segments.begin() + static_cast<std::ptrdiff_t>(index));
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "seam", t, t)) << list(r);
  EXPECT_GT(r.states_checked, check(takeout().plan).states_checked / 2);
}

// Two segments swapped: seams on both sides.
TEST(Validator, RejectsSwappedSegments) {
  plan::Plan p = takeout().plan;
  ASSERT_GT(p.segments.size(), 4u);
  std::swap(p.segments[1], p.segments[2]);
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "seam") || has(r, "teleport")) << list(r);
}

// A joint value of 1e6 is a joint-limit breach, and the replay refuses the move rather than
// stepping through it at 3 mm (it used to hang).
TEST(Validator, AHugeJointValueIsRefusedNotReplayed) {
  plan::Plan p = takeout().plan;
  auto& s = segment(p, plan::SegmentKind::Transit);
  s.waypoints[1].q[0] = 1e6;
  const auto r = check(p);
  EXPECT_FALSE(r.valid());
  EXPECT_TRUE(has(r, "joint_limits")) << list(r);
  EXPECT_TRUE(has(r, "format")) << list(r);
}

// The broken plans of the trust issue, each rejected with the kind that says what is wrong.
TEST(Validator, BrokenPlansAreRejectedWithTheRightKind) {
  const auto& model = *takeout().model;
  struct Broken {
    std::string what, kind;
    std::function<void(plan::Plan&)> edit;
    std::string names = "";  // the violation also names this (the body hit)
  };
  auto transfer = [](plan::Plan& p) -> plan::Segment& { return segment(p, plan::SegmentKind::Transfer); };
  // The second transit's middle waypoint moved where the arm's tool is at `target`.
  auto armInto = [&](plan::Plan& p, const geometry::Pose& target) {
    auto& s = segment(p, plan::SegmentKind::Transit, 1);
    const auto& group = model.group(s.arm);
    robot::IkSettings ik;
    ik.time_limit = 0.5;
    const auto r = robot::solveIkGlobal(model, group, target, robot::groupValues(group, s.waypoints.front().q), ik,
                                        &s.waypoints.front().q);
    if (!r.success()) throw std::runtime_error("no IK there: " + r.reason);
    robot::setGroupValues(group, r.q, s.waypoints[s.waypoints.size() / 2].q);
  };
  // The first transit after the start that moves a joint more than 0.3 rad.
  auto farTransit = [](const plan::Plan& p) {
    std::size_t i = 1;
    while (!(p.segments[i].kind == plan::SegmentKind::Transit &&
             (p.segments[i].waypoints.front().q - p.segments[i].waypoints.back().q).cwiseAbs().maxCoeff() > 0.3))
      ++i;
    return i;
  };
  const std::vector<Broken> cases{
      {"the object moved 5 mm in a held segment", "grasp",
       [&](plan::Plan& p) { transfer(p).waypoints[1].object.translation().x() += 0.005; }},
      {"a holding arm's joint changed 0.2 rad", "grasp",
       [&](plan::Plan& p) {
         auto& s = transfer(p);
         s.waypoints[1].q[model.group(s.held_by.front().arm).variables.front()] += 0.2;
       }},
      {"a joint past its limit", "joint_limits",
       [&](plan::Plan& p) {
         segment(p, plan::SegmentKind::Transit).waypoints.back().q[model.variableIndex("r_elbow_flex_joint")] = 0.3;
       }},
      {"the object let go in mid-air", "drop",
       [&](plan::Plan& p) { segment(p, plan::SegmentKind::Transfer, 1).held_by.clear(); }},
      {"a segment deleted and the times shifted", "seam",
       [&](plan::Plan& p) {
         const std::size_t i = farTransit(p);
         const double gap = p.segments[i].waypoints.back().time - p.segments[i].waypoints.front().time;
         p.segments.erase(p.segments.begin() + static_cast<std::ptrdiff_t>(i));
         for (std::size_t k = i; k < p.segments.size(); ++k)
           for (auto& w : p.segments[k].waypoints) w.time -= gap;
       }},
      {"the final pose moved 2 cm", "goal",
       [&](plan::Plan& p) { p.segments.back().waypoints.back().object.translation().y() += 0.02; }},
      {"a NaN joint value", "format",
       [&](plan::Plan& p) { segment(p, plan::SegmentKind::Transit).waypoints[1].q[0] = std::nan(""); }},
      {"time going backwards", "teleport",
       [&](plan::Plan& p) { segment(p, plan::SegmentKind::Transit).waypoints[1].time -= 5.0; }},
      {"an arm waypoint into the table", "collision",
       [&](plan::Plan& p) {
         const bool right = segment(p, plan::SegmentKind::Transit, 1).arm == "right_arm";
         armInto(p, geometry::makePose(Eigen::Vector3d(0.45, right ? -0.25 : 0.25, 0.71),
                                       Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()))));
       },
       "table"},
      {"an arm waypoint into the card", "collision",
       [&](plan::Plan& p) { armInto(p, takeout().problem.scene->referencePose()); }, "card"},
      {"a segment deleted, the times kept", "seam",
       [&](plan::Plan& p) { p.segments.erase(p.segments.begin() + static_cast<std::ptrdiff_t>(farTransit(p))); }},
      {"two segments swapped", "seam", [&](plan::Plan& p) { std::swap(p.segments[1], p.segments[2]); }},
      {"fingers closed 5 mm off the wire", "squeeze|no_contact",
       [&](plan::Plan& p) {
         regrip(p, "off_the_wire", geometry::makePose(Eigen::Vector3d(0, 0.005, 0), Eigen::Quaterniond::Identity()));
       }},
  };
  // The table of the trust issue's note: what was broken, the kind expected, what was said first.
  std::printf("| broken | expected | first violation of that kind |\n|---|---|---|\n");
  validation::ValidationSettings every;  // every violation reported: the one naming the body may come late
  every.max_reports_per_kind = 1000000;
  for (const auto& c : cases) {
    plan::Plan p = takeout().plan;
    c.edit(p);
    const auto r = validation::validatePlan(p, takeout().problem, takeout().model, every);
    EXPECT_FALSE(r.valid()) << c.what;
    const validation::Violation* first = nullptr;
    for (const auto& v : r.violations)
      if (first == nullptr && ("|" + c.kind + "|").find("|" + v.kind + "|") != std::string::npos &&
          v.message.find(c.names) != std::string::npos)
        first = &v;
    EXPECT_NE(first, nullptr) << c.what << ": expected a '" << c.kind << "' violation naming '" << c.names
                              << "', got:\n"
                              << list(r);
    if (first != nullptr)
      std::printf("| %s | %s | %s at t = %.3f s: %.160s (%zu violations) |\n", c.what.c_str(), c.kind.c_str(),
                  first->kind.c_str(), first->time, first->message.c_str(), r.violations.size());
  }
}

// A grasp the plan defines itself is checked like the file's, and it must hold something: a
// hand 30 mm short of the wire (beyond its fingertips), the object carried consistently with it, is no grasp.
TEST(Validator, APlanGraspThatTouchesNothingIsRejected) {
  plan::Plan p = takeout().plan;
  const auto grasps = manipulation::loadGraspSet(takeout().problem.scene->object.grasps_file);
  const auto hold = segment(p, plan::SegmentKind::Transfer).held_by.front();
  const auto g = *std::find_if(grasps.grasps.begin(), grasps.grasps.end(),
                               [&](const manipulation::Grasp& x) { return x.name == hold.grasp; });
  const auto [from, to] =
      regrip(p, "hover", geometry::makePose(Eigen::Vector3d(-0.03, 0, 0), Eigen::Quaterniond::Identity()));
  const auto& hover = p.grasps.back();
  const auto r = check(p);
  EXPECT_TRUE(has(r, "no_contact", from, to)) << list(r);
  EXPECT_FALSE(has(r, "grasp", from, to)) << "the object is where the hovering grasp says: " << list(r);
  // The plan's grasps go through its file; one that redefines a file grasp is refused.
  const auto back = plan::planFromJson(plan::toJson(p), "round trip");
  ASSERT_EQ(back.grasps.size(), 1u);
  EXPECT_TRUE(back.grasps.front().object_T_tool.isApprox(hover.object_T_tool, 1e-12));
  plan::Plan clash = takeout().plan;
  clash.grasps.push_back(plan::PlanGrasp{hold.grasp, g.object_T_tool, 0.002});
  EXPECT_TRUE(has(check(clash), "format"));
}

// A problem's via poses must be passed, in order: a pose the plan's object passes is accepted,
// one it never reaches or two in the wrong order are a `via` violation.
TEST(Validator, ViaPosesArePassedInOrder) {
  const auto& t = takeout();
  std::vector<geometry::Pose> passed;
  for (const auto& seg : t.plan.segments)
    if (!seg.held_by.empty()) passed.push_back(seg.waypoints.back().object);
  ASSERT_GE(passed.size(), 2u);
  auto problem = t.problem;
  problem.via = {passed.front(), passed.back()};
  problem.via_labels = {"first", "last"};
  EXPECT_TRUE(validation::validatePlan(t.plan, problem, t.model).valid())
      << list(validation::validatePlan(t.plan, problem, t.model));
  problem.via = {passed.back(), passed.front()};
  const auto reversed = validation::validatePlan(t.plan, problem, t.model);
  EXPECT_TRUE(has(reversed, "via")) << list(reversed);
  problem.via = {problem.scene->worldPose("hooked_b")};
  problem.via_labels = {"hooked_b"};
  const auto never = validation::validatePlan(t.plan, problem, t.model);
  ASSERT_TRUE(has(never, "via")) << list(never);
  EXPECT_NE(never.violations.front().message.find("hooked_b"), std::string::npos);
}

// Where the robot stands is the plan's to say, on the problem's floor: lifted or tilted it is a
// `robot_pose` violation; moved without planning again, the held object no longer follows the
// hand. A joint no arm moves (the torso) may start elsewhere but must stay put.
TEST(Validator, TheRobotStandsOnItsFloorAndItsTorsoStaysPut) {
  const auto& t = takeout();
  plan::Plan lifted = t.plan;
  lifted.robot_pose = geometry::makePose(Eigen::Vector3d(0, 0, 0.1), Eigen::Quaterniond::Identity());
  const auto up = check(lifted);
  EXPECT_TRUE(has(up, "robot_pose")) << list(up);
  plan::Plan tilted = t.plan;
  tilted.robot_pose =
      geometry::makePose(Eigen::Vector3d::Zero(), Eigen::Quaterniond(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX())));
  EXPECT_TRUE(has(check(tilted), "robot_pose"));
  plan::Plan moved = t.plan;
  moved.robot_pose = geometry::makePose(Eigen::Vector3d(0.05, 0, 0), Eigen::Quaterniond::Identity());
  const auto slid = check(moved);
  EXPECT_FALSE(has(slid, "robot_pose")) << "a planar move is the plan's choice";
  EXPECT_TRUE(has(slid, "grasp") || has(slid, "start")) << list(slid);
  // The torso lowered at the start and kept there is a placement; changed midway, it is not.
  const int torso = t.model->variableIndex("torso_lift_joint");
  plan::Plan low = t.plan;
  for (auto& s : low.segments)
    for (auto& w : s.waypoints) w.q[torso] = 0.25;
  const auto lowered = check(low);
  EXPECT_FALSE(has(lowered, "start", 0, 0)) << list(lowered);
  plan::Plan changing = t.plan;
  auto& mid = changing.segments[changing.segments.size() / 2];
  for (auto& w : mid.waypoints) w.q[torso] = 0.2;
  const auto changed = check(changing);
  EXPECT_TRUE(has(changed, "start", -1e9)) << list(changed);
}

// The validator's kinematics (the URDF read again into KDL) and the planner's (RobotModel) are
// two implementations: every link of both bundled robots, placed and at random joint values,
// mimic fingers included, lands in the same place.
TEST(Validator, ItsOwnKinematicsAgreeWithThePlannersOnEveryLink) {
  for (const std::string name : {"pr2_dual_arm", "panda_dual_arm"}) {
    const auto dir = std::filesystem::path(TANGLE_SOURCE_DIR) / "robots";
    const auto model =
        robot::RobotModel::load(dir / (name + ".urdf"), dir / (name + ".srdf"))
            ->placedAt(geometry::makePose(Eigen::Vector3d(0.3, -0.2, 0.05),
                                          Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()))));
    std::vector<std::string> names;
    for (const auto& v : model->variables()) names.push_back(v.name);
    validation::UrdfKinematics kdl(model->urdfFile(), names);
    std::vector<int> order;
    for (const auto& l : model->links()) order.push_back(kdl.link(l.name));
    for (std::size_t i = 0; i < names.size(); ++i) {  // the limits, read twice, agree too
      const auto& v = model->variables()[i];
      const auto& l = kdl.limits(i);
      EXPECT_EQ(l.continuous, v.continuous) << name << " " << v.name;
      EXPECT_EQ(l.lower, v.lower) << name << " " << v.name;
      EXPECT_EQ(l.upper, v.upper) << name << " " << v.name;
      EXPECT_EQ(l.velocity, v.velocity) << name << " " << v.name;
    }
    std::mt19937 rng(11);
    for (int trial = 0; trial < 50; ++trial) {
      Eigen::VectorXd q = model->neutral();
      for (std::size_t i = 0; i < model->variables().size(); ++i) {
        const auto& v = model->variables()[i];
        const double lo = v.continuous ? -3.0 : v.lower, hi = v.continuous ? 3.0 : v.upper;
        q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      robot::RobotData ours;
      robot::forwardKinematics(*model, q, ours);
      std::vector<geometry::Pose> theirs;
      kdl.linkPoses(q, model->rootPose(), order, theirs);
      for (std::size_t l = 0; l < model->links().size(); ++l) {
        EXPECT_LT((ours.link_poses[l].translation() - theirs[l].translation()).norm(), 1e-9)
            << name << " " << model->links()[l].name;
        EXPECT_LT(geometry::rotationAngle(ours.link_poses[l], theirs[l]), 1e-9)
            << name << " " << model->links()[l].name;
      }
    }
  }
}

// The validator's own meshes: every vertex on the shape's true surface, and the holed plate's
// faces exactly the plate less its holes' polygons (the decomposition leaves no gap or overlap).
TEST(Validator, ItsOwnMeshesLieOnTheShapes) {
  const geometry::RingParams ring;
  const double tolerance = 2e-5;
  const auto m = validation::replayRingMesh(ring, tolerance);
  ASSERT_GT(m.triangles.size(), 1000u);
  for (const auto& v : m.vertices) {
    const double off = std::hypot(v.head<2>().norm() - ring.major_radius, v.z());
    // On the wire's surface, or a cap's centre on the centreline.
    EXPECT_TRUE(std::abs(off - ring.minor_radius) < 1e-12 || off < 1e-12) << v.transpose();
    EXPECT_GE(std::abs(std::atan2(v.y(), v.x())), 0.5 * ring.gap_angle - 1e-12) << "a vertex in the missing arc";
  }
  geometry::CardParams card;
  card.holes = {{{-0.04, 0.0}, 0.013}, {{0.03, 0.02}, 0.008}, {{0.055, -0.02}, 0.01}};
  const auto plate = validation::replayPlateMesh(card, tolerance);
  double top = 0.0, holes = 0.0;
  for (const auto& t : plate.triangles) {
    const Eigen::Vector3d& a = plate.vertices[t[0]];
    const Eigen::Vector3d& b = plate.vertices[t[1]];
    const Eigen::Vector3d& c = plate.vertices[t[2]];
    if (a.z() > 0 && b.z() > 0 && c.z() > 0) top += 0.5 * (b - a).cross(c - a).norm();
  }
  for (const auto& h : card.holes) {
    const double n = std::ceil(M_PI / std::acos(1.0 - tolerance / h.radius));
    holes += 0.5 * n * h.radius * h.radius * std::sin(2.0 * M_PI / n);  // the inscribed polygon
  }
  EXPECT_NEAR(top, card.width * card.height - holes, 1e-10);
  EXPECT_THROW(validation::replayPlateMesh(
                   geometry::CardParams{0.16, 0.08, 0.004, {{{0.0, 0.0}, 0.02}, {{0.03, 0.0}, 0.02}}, 16}, tolerance),
               std::invalid_argument);
}

// The validator's collision answers as the planner's does (FCL and the exact ring-card test)
// for the robot at random positions with the ring held at random near the card: the same
// contact or none, but where the two differ by less than the validator's mesh tolerance.
TEST(Validator, ItsOwnCollisionAgreesWithThePlanners) {
  const auto& problem = takeout().problem;
  const auto model = takeout().model;
  robot::RobotCollision planner(model, *problem.scene, problem.start);
  std::vector<std::string> names;
  for (const auto& v : model->variables()) names.push_back(v.name);
  validation::UrdfKinematics kdl(model->urdfFile(), names);
  const validation::ValidationSettings settings;
  validation::ReplayCollision ours(*model, kdl, *problem.scene, settings.mesh_tolerance);
  std::vector<int> all(kdl.linkCount()), order;
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  for (const auto& l : model->links()) order.push_back(kdl.link(l.name));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const geometry::Pose card = problem.scene->referencePose();
  std::size_t robot_hits = 0, object_hits = 0, differ = 0, trials = 1500;
  for (std::size_t trial = 0; trial < trials; ++trial) {
    Eigen::VectorXd q = model->neutral();
    for (std::size_t i = 0; i < model->variables().size(); ++i) {
      const auto& v = model->variables()[i];
      q[static_cast<Eigen::Index>(i)] =
          v.continuous ? 3.0 * u(rng) : v.lower + 0.5 * (u(rng) + 1.0) * (v.upper - v.lower);
    }
    // The ring within a few centimetres of the card's holes, turned at random.
    const Eigen::Quaterniond turn = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    const geometry::Pose ring =
        card * geometry::makePose(Eigen::Vector3d(0.06 * u(rng), 0.05 * u(rng), 0.03 * u(rng)), turn);
    std::vector<geometry::Pose> poses, by_model;
    kdl.linkPoses(q, model->rootPose(), all, poses);
    for (const int k : order) by_model.push_back(poses[static_cast<std::size_t>(k)]);
    planner.setLinkPoses(by_model);
    planner.setObjectPose(ring);
    ours.setLinkPoses(poses);
    ours.setObjectPose(ring);
    ours.setObjectTouchable({});
    const auto a = planner.firstContact();
    const auto b = ours.firstContact();
    robot_hits += a && a->a != problem.scene->object.name && a->b != problem.scene->object.name;
    object_hits += a && (a->a == problem.scene->object.name || a->b == problem.scene->object.name);
    if (a.has_value() != b.has_value()) {
      ++differ;
      std::printf("trial %zu: planner %s, validator %s\n", trial, a ? (a->a + "-" + a->b).c_str() : "free",
                  b ? (b->a + "-" + b->b).c_str() : "free");
    }
  }
  EXPECT_GT(robot_hits, 50u) << "the trials cover robot contacts";
  EXPECT_GT(object_hits, 50u) << "the trials cover ring-card contacts";
  // Only grazes may differ (a contact shallower than the mesh tolerance): rare at random.
  EXPECT_LE(differ, trials / 200) << "the two collision models disagree too often";
}

// The grasps as they are: the bundled ones hold their objects between the fingers within the
// squeeze for the robot they were made for. A ring 5 mm bigger than its grasps: the sideways
// grasps still hold it (the wire sits 5 mm deeper between the pads), the aligned ones close
// a pad onto the wire. And a plan whose hand closes 5 mm off the wire is rejected.
TEST(Validator, GraspsHoldTheirObjectsAndOnesOffTheWireAreRejected) {
  for (const std::string problem : {"ring_card/takeout.yaml", "keychain/take_off.yaml", "coat_hanger/lift_off.yaml"}) {
    const auto p = scene::loadProblem(std::filesystem::path(TANGLE_SOURCE_DIR) / "problems" / problem);
    for (const auto& f : validation::measureGrasps(p, takeout().model)) {
      EXPECT_TRUE(f.fault.empty()) << problem << " " << f.grasp << " " << f.arm << ": " << f.fault;
      EXPECT_GT(f.squeeze, 0.0) << problem << " " << f.grasp << ": the closed fingers press on the object";
    }
  }
  scene::Problem bigger = takeout().problem;
  auto scene = std::make_shared<scene::Scene>(*bigger.scene);
  auto params = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  params.major_radius = 0.040;
  scene->object.shape.shape = collision::makeSplitRing(params);
  bigger.scene = scene;
  for (const auto& f : validation::measureGrasps(bigger, takeout().model))
    EXPECT_EQ(f.fault.empty(), f.grasp.starts_with("sideways")) << f.grasp << " " << f.arm << ": " << f.fault;

  // The first hold's grasp moved 5 mm along its closing direction, the object carried with it.
  plan::Plan p = takeout().plan;
  const auto [from, to] =
      regrip(p, "off_the_wire", geometry::makePose(Eigen::Vector3d(0, 0.005, 0), Eigen::Quaterniond::Identity()));
  const auto r = check(p);
  EXPECT_TRUE(has(r, "squeeze", from, to) || has(r, "no_contact", from, to)) << list(r);
}

// The replay skips the object's test against an obstacle it was measured apart from while it
// has moved less than that gap: along slow straight walks of the ring, turning as it goes, from
// a few centimetres off the card through it and out (steps of 0.2 and 1 mm), the answers at
// every pose are those of a replay that forgets every pose before, contacts included.
TEST(Validator, ItsObjectChecksSkippedByAGapAnswerAsCheckingEveryPose) {
  const auto& problem = takeout().problem;
  const auto model = takeout().model;
  std::vector<std::string> names;
  for (const auto& v : model->variables()) names.push_back(v.name);
  validation::UrdfKinematics kdl(model->urdfFile(), names);
  const validation::ValidationSettings settings;
  validation::ReplayCollision walking(*model, kdl, *problem.scene, settings.mesh_tolerance);
  validation::ReplayCollision forgetting(*model, kdl, *problem.scene, settings.mesh_tolerance);
  std::vector<geometry::Pose> poses;
  std::vector<int> all(kdl.linkCount());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  kdl.linkPoses(model->withState("tucked", model->withState("home", model->neutral())), model->rootPose(), all, poses);
  for (auto* r : {&walking, &forgetting}) {
    r->setLinkPoses(poses);
    r->setObjectTouchable({});
  }
  const geometry::Pose card = problem.scene->referencePose();
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t contacts = 0, changes = 0, steps = 0;
  for (int walk = 0; walk < 12; ++walk) {
    const Eigen::Vector3d aim(0.05 * u(rng), 0.03 * u(rng), 0.0);
    const Eigen::Vector3d heading = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1.0).normalized();
    const double step = walk % 2 == 0 ? 2e-4 : 1e-3;
    const int n = static_cast<int>(0.12 / step);
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    Eigen::Quaterniond turn = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    bool before = false;
    for (int k = 0; k <= n; ++k, ++steps) {
      const Eigen::Vector3d p = aim + (k * step - 0.06) * heading;
      turn = (turn * Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * step, axis))).normalized();  // 2 mrad a mm
      const geometry::Pose ring = card * geometry::makePose(p, turn);
      walking.setObjectPose(ring);
      forgetting.forgetPoses();
      forgetting.setObjectPose(ring);
      const auto a = walking.firstContact();
      const auto b = forgetting.firstContact();
      ASSERT_EQ(a.has_value(), b.has_value()) << "walk " << walk << " step " << k;
      if (a) {
        EXPECT_EQ(a->a + "-" + a->b, b->a + "-" + b->b) << "walk " << walk << " step " << k;
      }
      contacts += a.has_value();
      changes += k > 0 && a.has_value() != before;
      before = a.has_value();
    }
  }
  EXPECT_GT(contacts, steps / 10) << "the walks should touch the card";
  EXPECT_LT(contacts, steps * 9 / 10) << "and be apart from it";
  EXPECT_GE(changes, 12u) << "the walks should enter and leave contact";
}

// What a controller and a gripper really do, on a planned TakeOut and CenterHook (seed 1): five
// small edits, each physically wrong, each rejected with its kind; the plans themselves pass.
class PhysicalEdits : public ::testing::TestWithParam<const char*> {
 protected:
  static const Planned& plannedOnce(const std::string& name) {
    static std::map<std::string, Planned> cache;
    auto it = cache.find(name);
    if (it == cache.end()) it = cache.emplace(name, planned(name)).first;
    return it->second;
  }
  const Planned& p = plannedOnce(GetParam());
  validation::ValidationReport validate(const plan::Plan& plan) const {
    return validation::validatePlan(plan, p.problem, p.model);
  }
  [[nodiscard]] const robot::GripperArm& armOf(const std::string& group) const {
    static const auto arms = robot::grippingArms(*p.model);
    return *std::find_if(arms.begin(), arms.end(), [&](const robot::GripperArm& a) { return a.group == group; });
  }
};

TEST_P(PhysicalEdits, ThePlanItselfPasses) {
  const auto r = validate(p.plan);
  EXPECT_TRUE(r.valid()) << list(r);
}

TEST_P(PhysicalEdits, FingersClosingThroughTheWireAreASqueeze) {
  plan::Plan e = p.plan;
  auto& grasp = segment(e, plan::SegmentKind::Grasp);
  const auto& arm = armOf(grasp.arm);
  const double lower = p.model->variables()[static_cast<std::size_t>(arm.finger)].lower;
  // One waypoint before the end, the fingers shut all the way; at the end back at the grasp's value.
  auto& w = grasp.waypoints[grasp.waypoints.size() - 2];
  w.q[arm.finger] = lower;
  const auto r = validate(e);
  EXPECT_TRUE(has(r, "squeeze", w.time, w.time)) << list(r);
}

TEST_P(PhysicalEdits, AGripperOpenedALittleWhileItCarriesIsALooseGrip) {
  plan::Plan e = p.plan;
  const auto hold = segment(e, plan::SegmentKind::Transfer).held_by.front();
  const auto& arm = armOf(hold.arm);
  bool holding = false;
  double from = -1;
  for (auto& s : e.segments) {
    const bool holds = std::any_of(s.held_by.begin(), s.held_by.end(),
                                   [&](const plan::Hold& h) { return h.arm == hold.arm && h.grasp == hold.grasp; });
    if (holds && !holding) from = s.waypoints.front().time;
    if (!holds && holding) break;
    holding = holds;
    if (holds)
      for (auto& w : s.waypoints) w.q[arm.finger] += 0.0009;  // 0.45 mm looser per pad
  }
  const auto r = validate(e);
  EXPECT_TRUE(has(r, "open_gripper", from, from)) << list(r);
}

TEST_P(PhysicalEdits, AVelocityStepAtASeamIsAContinuityFault) {
  plan::Plan e = p.plan;
  std::size_t i = 1;
  while (i < e.segments.size() && !(e.segments[i].waypoints.front().time == e.segments[i - 1].waypoints.back().time &&
                                    e.segments[i - 1].waypoints.back().qd.cwiseAbs().maxCoeff() == 0.0))
    ++i;
  ASSERT_LT(i, e.segments.size());
  auto& w = e.segments[i].waypoints.front();
  const auto wrist = static_cast<Eigen::Index>(std::find(e.variables.begin(), e.variables.end(), "r_wrist_roll_joint") -
                                               e.variables.begin());
  w.qd[wrist] = 1.8;
  const auto r = validate(e);
  EXPECT_TRUE(has(r, "continuity", w.time, w.time)) << list(r);
}

TEST_P(PhysicalEdits, AVelocityStepAtARepeatedWaypointIsAContinuityFault) {
  plan::Plan e = p.plan;
  auto& s = segment(e, plan::SegmentKind::Transit);
  const std::size_t k = s.waypoints.size() / 2;
  plan::Waypoint twin = s.waypoints[k];
  twin.qd[1] += 1.8;
  s.waypoints.insert(s.waypoints.begin() + static_cast<std::ptrdiff_t>(k) + 1, twin);
  const auto r = validate(e);
  EXPECT_TRUE(has(r, "continuity", twin.time, twin.time)) << list(r);
}

TEST_P(PhysicalEdits, APlanWithItsVelocitiesRemovedMustStopAtEachWaypoint) {
  plan::Plan e = p.plan;
  for (auto& s : e.segments)
    for (auto& w : s.waypoints) w.qd.resize(0), w.qdd.resize(0);
  const auto r = validate(e);
  EXPECT_TRUE(has(r, "continuity")) << list(r);
  // Timed for that by the planner (velocity_only: rest to rest), it passes.
  const auto stops = planned(GetParam(), trajectory::Timing::VelocityOnly);
  const auto ok = validation::validatePlan(stops.plan, stops.problem, stops.model);
  EXPECT_TRUE(ok.valid()) << list(ok);
  EXPECT_GT(stops.plan.segments.back().waypoints.back().time, p.plan.segments.back().waypoints.back().time);
}

INSTANTIATE_TEST_SUITE_P(TakeOutAndCenterHook, PhysicalEdits, ::testing::Values("takeout", "center_hook"));

// The JointTrajectory export resampled at 1 kHz: no velocity step larger than one control
// period of the acceleration limit, for either arm, the plan's quintics between its points.
TEST(Validator, TheJointTrajectoryExportHasNoVelocityStepAt1kHz) {
  const auto& p = takeout();
  const auto limits = trajectory::jointLimits(*p.model, trajectory::TimingSettings{});
  for (const auto& arm : robot::grippingArms(*p.model)) {
    std::vector<std::string> joints;
    for (const int v : p.model->group(arm.group).variables) joints.push_back(p.model->variables()[v].name);
    joints.push_back(p.model->variables()[static_cast<std::size_t>(arm.finger)].name);
    const auto j = plan::jointTrajectory(p.plan, joints);
    const auto& points = j["points"];
    ASSERT_GT(points.size(), 2u);
    std::size_t samples = 0;
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      auto at = [&](std::size_t i) {
        const auto& t = points[i]["time_from_start"];
        return t["sec"].get<double>() + 1e-9 * t["nanosec"].get<double>();
      };
      const double t0 = at(k), t1 = at(k + 1), h = t1 - t0;
      ASSERT_GT(h, 0.0);
      for (std::size_t n = 0; n < joints.size(); ++n) {
        const auto var =
            static_cast<std::size_t>(std::find_if(p.model->variables().begin(), p.model->variables().end(),
                                                  [&](const robot::Variable& v) { return v.name == joints[n]; }) -
                                     p.model->variables().begin());
        const double q0 = points[k]["positions"][n], q1 = points[k + 1]["positions"][n];
        const double v0 = points[k]["velocities"][n], v1 = points[k + 1]["velocities"][n];
        const double a0 = points[k]["accelerations"][n], a1 = points[k + 1]["accelerations"][n];
        // The quintic through both ends' position, velocity and acceleration.
        const double c3 = (20 * (q1 - q0) - (8 * v1 + 12 * v0) * h - (3 * a0 - a1) * h * h) / (2 * h * h * h);
        const double c4 = (30 * (q0 - q1) + (14 * v1 + 16 * v0) * h + (3 * a0 - 2 * a1) * h * h) / (2 * h * h * h * h);
        const double c5 = (12 * (q1 - q0) - 6 * (v1 + v0) * h - (a0 - a1) * h * h) / (2 * h * h * h * h * h);
        auto velocity = [&](double t) {
          return v0 + a0 * t + 3 * c3 * t * t + 4 * c4 * t * t * t + 5 * c5 * t * t * t * t;
        };
        const double step_limit = limits.acceleration[var] * 1e-3 * (1 + 1e-4) + 1e-9;
        for (double t = 0; t + 1e-3 <= h; t += 1e-3, ++samples)
          ASSERT_LE(std::abs(velocity(t + 1e-3) - velocity(t)), step_limit)
              << joints[n] << " at " << t0 + t << " s (point " << k << ")";
      }
    }
    EXPECT_GT(samples, 10000u);
  }
}
