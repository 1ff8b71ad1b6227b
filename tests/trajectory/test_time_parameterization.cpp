// The timing of a segment: from rest to rest, continuous velocities, the executed quintics
// within the velocity, acceleration and position limits at every sample, as fast as the
// limits allow on a straight move; stopping at each waypoint keeps exactly to the straight
// moves; a joint limits file is read and refused as MoveIt's format says.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "../TempDir.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/SceneError.h"
#include "tangle/trajectory/TimeParameterization.h"

using namespace tangle;
using trajectory::JointLimits;
using trajectory::TimingSettings;

namespace {

const std::filesystem::path kRobots = std::filesystem::path(TANGLE_SOURCE_DIR) / "robots";

JointLimits limits2(double v0, double a0, double v1, double a1) {
  const double inf = std::numeric_limits<double>::infinity();
  return {{-inf, -inf}, {inf, inf}, {v0, v1}, {a0, a1}};
}

std::vector<plan::Waypoint> line(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  plan::Waypoint a, b;
  a.q = from;
  b.q = to;
  return {a, b};
}

// The largest |velocity| / limit and |acceleration| / limit over the executed quintics,
// sampled finely, and the range each joint covers.
struct Measured {
  double velocity = 0.0, acceleration = 0.0;
  Eigen::VectorXd lowest, highest;
};
Measured measure(const std::vector<plan::Waypoint>& ws, const JointLimits& l) {
  Measured m;
  m.lowest = m.highest = ws.front().q;
  for (std::size_t k = 0; k + 1 < ws.size(); ++k)
    for (int i = 0; i <= 200; ++i) {
      const double t = ws[k].time + (ws[k + 1].time - ws[k].time) * i / 200.0;
      const auto x = trajectory::stateBetween(ws[k], ws[k + 1], t);
      for (Eigen::Index j = 0; j < x.q.size(); ++j) {
        const auto jj = static_cast<std::size_t>(j);
        m.velocity = std::max(m.velocity, std::abs(x.qd[j]) / l.velocity[jj]);
        m.acceleration = std::max(m.acceleration, std::abs(x.qdd[j]) / l.acceleration[jj]);
      }
      m.lowest = m.lowest.cwiseMin(x.q);
      m.highest = m.highest.cwiseMax(x.q);
    }
  return m;
}

}  // namespace

TEST(TimeOptimal, AStraightMoveTakesAboutTheBangBangTimeAndKeepsItsLimits) {
  // Joint 0 travels 1 rad at 1 rad/s and 2 rad/s^2: no timing can be faster than accelerating
  // at the limit, cruising, and braking at the limit, 1/1 + 1/2 = 1.5 s. Joint 1 goes along.
  const auto l = limits2(1.0, 2.0, 1.0, 2.0);
  auto ws = line({0.0, 0.0}, {1.0, 0.5});
  trajectory::subdivide(ws, 0.05);
  ASSERT_EQ(ws.size(), 21u);
  ASSERT_TRUE(trajectory::timeOptimal(ws, 3.0, l, TimingSettings{}));
  EXPECT_DOUBLE_EQ(ws.front().time, 3.0);
  // The motion's own length (plan time, not a clock).
  const double span = ws.back().time - ws.front().time;
  EXPECT_GE(span, 1.5 - 1e-6);
  EXPECT_LE(span, 1.5 * 1.15);
  for (std::size_t k = 1; k < ws.size(); ++k) EXPECT_GT(ws[k].time, ws[k - 1].time);
  EXPECT_EQ(ws.front().qd.norm(), 0.0);
  EXPECT_EQ(ws.back().qd.norm(), 0.0);
  const auto m = measure(ws, l);
  EXPECT_LE(m.velocity, 1.0 + 1e-6);
  EXPECT_LE(m.acceleration, 1.0 + 1e-6);
  EXPECT_GT(m.velocity, 0.9);  // it does cruise near the limit
  // On a straight move the curve is the line: joint 1 stays at half of joint 0.
  for (std::size_t k = 0; k + 1 < ws.size(); ++k) {
    const auto x = trajectory::stateBetween(ws[k], ws[k + 1], 0.5 * (ws[k].time + ws[k + 1].time));
    EXPECT_NEAR(x.q[1], 0.5 * x.q[0], 1e-3);
  }
}

TEST(TimeOptimal, ScalesSlowItDown) {
  const auto l = limits2(1.0, 2.0, 1.0, 2.0);
  auto full = line({0.0, 0.0}, {1.0, 0.5});
  trajectory::subdivide(full, 0.05);
  auto slow = full;
  ASSERT_TRUE(trajectory::timeOptimal(full, 0.0, l, TimingSettings{}));
  TimingSettings half;
  half.velocity_scale = 0.5;
  half.acceleration_scale = 0.25;
  ASSERT_TRUE(trajectory::timeOptimal(slow, 0.0, l, half));
  // Half the speed and a quarter of the acceleration: the same profile at half the rate.
  EXPECT_NEAR(slow.back().time, 2.0 * full.back().time, 0.05 * full.back().time);
  const auto m = measure(slow, l);
  EXPECT_LE(m.velocity, 0.5 + 1e-6);
  EXPECT_LE(m.acceleration, 0.25 + 1e-6);
}

TEST(TimeOptimal, ACurveWithCornersStaysWithinTheLimitsAndTheWaypointsRange) {
  // A zigzag of 40 random waypoints, joint 1 resting at its upper limit for a stretch.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.05, 0.05);
  JointLimits l = limits2(1.5, 3.0, 2.0, 4.0);
  l.upper[1] = 0.2;
  std::vector<plan::Waypoint> ws;
  Eigen::Vector2d q(0.0, 0.0);
  for (int k = 0; k < 40; ++k) {
    plan::Waypoint w;
    q[0] += step(rng);
    q[1] = k >= 10 && k < 20 ? 0.2 : std::min(0.2, q[1] + step(rng));
    w.q = q;
    ws.push_back(w);
  }
  ASSERT_TRUE(trajectory::timeOptimal(ws, 0.0, l, TimingSettings{}));
  const auto m = measure(ws, l);
  EXPECT_LE(m.velocity, 1.0 + 1e-6);
  EXPECT_LE(m.acceleration, 1.0 + 1e-6);
  EXPECT_LE(m.highest[1], 0.2 + 1e-9);  // never past the limit the waypoints rest at
  // Each waypoint is passed where it is, and velocities are continuous: the quintics on both
  // sides of a waypoint agree there.
  for (std::size_t k = 1; k + 1 < ws.size(); ++k) {
    const auto left = trajectory::stateBetween(ws[k - 1], ws[k], ws[k].time);
    const auto right = trajectory::stateBetween(ws[k], ws[k + 1], ws[k].time);
    EXPECT_LT((left.q - ws[k].q).norm(), 1e-9);
    EXPECT_LT((left.qd - right.qd).norm(), 1e-9);
  }
}

// A segment is timed the faster way: a zigzag of short steps stops at each corner sooner than
// the spline through them gets round; a gentle arc of many waypoints keeps the spline.
TEST(TimeSegment, KeepsTheFasterOfTheSplineAndStoppingAtEachWaypoint) {
  const JointLimits l = limits2(1.5, 3.0, 2.0, 4.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(-0.05, 0.05);
  std::vector<plan::Waypoint> zigzag, arc;
  for (int k = 0; k < 40; ++k) {
    plan::Waypoint w;
    w.q = Eigen::Vector2d(step(rng), step(rng));
    zigzag.push_back(w);
    w.q = Eigen::Vector2d(std::cos(0.02 * k), std::sin(0.02 * k));
    arc.push_back(w);
  }
  for (auto* ws : {&zigzag, &arc}) {
    auto stopping = *ws, curve = *ws, chosen = *ws;
    trajectory::stopAtEachWaypoint(stopping, 1.0, l, TimingSettings{});
    trajectory::subdivide(curve, TimingSettings{}.max_step);
    const bool spline = trajectory::timeOptimal(curve, 1.0, l, TimingSettings{});
    const bool stops = trajectory::timeSegment(chosen, 1.0, l, TimingSettings{});
    const double best = spline ? std::min(curve.back().time, stopping.back().time) : stopping.back().time;
    EXPECT_NEAR(chosen.back().time, best, 1e-12);
    EXPECT_EQ(stops, !spline || stopping.back().time < curve.back().time);
    EXPECT_DOUBLE_EQ(chosen.front().time, 1.0);
    const auto m = measure(chosen, l);
    EXPECT_LE(m.velocity, 1.0 + 1e-6);
    EXPECT_LE(m.acceleration, 1.0 + 1e-6);
  }
  EXPECT_TRUE(trajectory::timeSegment(zigzag, 0.0, l, TimingSettings{})) << "the zigzag stops at each corner";
  EXPECT_FALSE(trajectory::timeSegment(arc, 0.0, l, TimingSettings{})) << "the arc keeps the spline";
  auto forced = arc;
  EXPECT_TRUE(trajectory::timeSegment(forced, 0.0, l, TimingSettings{}, /*stop_at_each=*/true));
  ASSERT_EQ(forced.size(), 40u);  // its own waypoints, each reached at rest
  for (const auto& w : forced) EXPECT_LT(w.qd.norm(), 1e-12);
}

TEST(TimeOptimal, TooFewWaypointsAreLeftAlone) {
  auto ws = line({0.0, 0.0}, {1.0, 0.5});
  EXPECT_FALSE(trajectory::timeOptimal(ws, 0.0, limits2(1, 1, 1, 1), TimingSettings{}));
  EXPECT_EQ(ws[1].qd.size(), 0);
}

TEST(StopAtEachWaypoint, KeepsToTheStraightMovesAndTheirLimits) {
  const auto l = limits2(1.0, 2.0, 1.0, 2.0);
  std::vector<plan::Waypoint> ws = line({0.0, 0.0}, {1.0, 0.5});
  plan::Waypoint c;
  c.q = Eigen::Vector2d(1.0, -0.5);
  ws.push_back(c);
  trajectory::stopAtEachWaypoint(ws, 0.0, l, TimingSettings{});
  for (const auto& w : ws) {
    EXPECT_EQ(w.qd.norm(), 0.0);
    EXPECT_EQ(w.qdd.norm(), 0.0);
  }
  // A 1 rad move rest to rest along the quintic: 15/8 s at 1 rad/s, sqrt(10/sqrt(3)/2) s at 2 rad/s^2.
  EXPECT_NEAR(ws[1].time, std::max(1.875, std::sqrt(10.0 / std::sqrt(3.0) / 2.0)), 1e-9);
  const auto m = measure(ws, l);
  EXPECT_LE(m.velocity, 1.0 + 1e-9);
  EXPECT_LE(m.acceleration, 1.0 + 1e-9);
  // Exactly on the straight moves: joint 1 is half of joint 0 on the first.
  const auto x = trajectory::stateBetween(ws[0], ws[1], 0.3 * ws[1].time);
  EXPECT_NEAR(x.q[1], 0.5 * x.q[0], 1e-12);
}

TEST(Subdivide, CutsOnlyWhereTheObjectStaysPut) {
  auto ws = line({0.0, 0.0}, {0.2, 0.0});
  plan::Waypoint moved;
  moved.q = Eigen::Vector2d(0.4, 0.0);
  moved.object.translation().x() = 0.01;  // the object moves with this step (a transfer)
  ws.push_back(moved);
  trajectory::subdivide(ws, 0.05);
  ASSERT_EQ(ws.size(), 6u);  // 4 pieces where it rests, the moving step left as it is
  for (std::size_t k = 1; k < 5; ++k) EXPECT_NEAR(ws[k].q[0], 0.05 * static_cast<double>(k), 1e-12);
  EXPECT_NEAR(ws[5].q[0], 0.4, 1e-12);
}

TEST(TimingSettings, OutOfRangeNumbersAreRefused) {
  for (double bad : {0.0, -0.5, 1.5, std::nan("")}) {
    TimingSettings s;
    s.velocity_scale = bad;
    EXPECT_THROW(s.check(), std::invalid_argument) << bad;
    s = TimingSettings{};
    s.acceleration_scale = bad;
    EXPECT_THROW(s.check(), std::invalid_argument) << bad;
  }
}

TEST(JointLimitsFile, TheBundledPr2HasAccelerationLimitsForEveryArmJoint) {
  const auto model = robot::RobotModel::load(kRobots / "pr2_dual_arm.urdf", kRobots / "pr2_dual_arm.srdf",
                                             kRobots / "pr2_dual_arm.joint_limits.yaml");
  for (const char* arm : {"right_arm", "left_arm"})
    for (int v : model->group(arm).variables)
      EXPECT_GT(model->variables()[static_cast<std::size_t>(v)].acceleration, 0.0);
  // Velocities stay the URDF's.
  EXPECT_DOUBLE_EQ(model->variables()[static_cast<std::size_t>(model->variableIndex("r_shoulder_pan_joint"))].velocity,
                   2.088);
  EXPECT_DOUBLE_EQ(
      model->variables()[static_cast<std::size_t>(model->variableIndex("r_shoulder_pan_joint"))].acceleration, 3.0);
}

TEST(JointLimitsFile, ABrokenFileIsOneErrorNamingIt) {
  const test::TempDir dir("tangle_joint_limits");
  auto expectError = [&](const std::string& text, const std::string& part) {
    const auto file = dir / "limits.yaml";
    std::ofstream(file) << text;
    try {
      (void)robot::RobotModel::load(kRobots / "pr2_dual_arm.urdf", kRobots / "pr2_dual_arm.srdf", file);
      ADD_FAILURE() << "no error for " << text;
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("limits.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectError("joint_limits:\n  no_such_joint: {has_acceleration_limits: true, max_acceleration: 1}\n",
              "no_such_joint");
  expectError("joint_limits:\n  r_elbow_flex_joint: {has_acceleration_limits: true, max_acceleration: -1}\n",
              "max_acceleration");
  expectError("joint_limits:\n  r_elbow_flex_joint: {has_acceleration_limits: true, max_acceleration: .nan}\n",
              "max_acceleration");
  expectError("joint_limits:\n  r_elbow_flex_joint: {has_acceleration_limits: true}\n", "max_acceleration");
  expectError("joint_limits:\n  r_elbow_flex_joint: {max_accel: 2}\n", "max_accel");
  expectError("default_velocity_scaling_factor: 0.1\njoint_limits: {}\n", "default_velocity_scaling_factor");
  expectError("joint_limits: [1, 2]\n", "joint_limits");
}
