// The bundled robot: model, forward kinematics by hand, Jacobians, IK, bad files.
#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <random>

#include "../TempDir.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/scene/SceneError.h"

using namespace tangle;
using namespace tangle::robot;

namespace {

const std::filesystem::path kRobots = std::filesystem::path(TANGLE_SOURCE_DIR) / "robots";
std::shared_ptr<const RobotModel> model() {
  static auto m = RobotModel::load(kRobots / "pr2_dual_arm.urdf", kRobots / "pr2_dual_arm.srdf");
  return m;
}
constexpr double kShoulderZ = 0.051 + 0.739675 + 0.3;  // the torso lift at 0.3 m
// Every variable at 0 but the torso lift, at its home 0.3 m.
Eigen::VectorXd upright(const RobotModel& m) {
  Eigen::VectorXd q = m.neutral();
  q[m.variableIndex("torso_lift_joint")] = 0.3;
  return q;
}
constexpr double kPi = std::numbers::pi;

Eigen::VectorXd randomWithin(const RobotModel& m, const Group& g, std::mt19937& rng) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(g.variables.size()));
  for (std::size_t i = 0; i < g.variables.size(); ++i) {
    const auto& v = m.variables()[static_cast<std::size_t>(g.variables[i])];
    const double lo = v.continuous ? -kPi : v.lower, hi = v.continuous ? kPi : v.upper;
    q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace

TEST(RobotModel, LoadsArmsGroupsStates) {
  const auto m = model();
  EXPECT_EQ(m->group("right_arm").variables.size(), 7u);
  EXPECT_EQ(m->group("left_arm").variables.size(), 7u);
  EXPECT_EQ(m->group("arms").variables.size(), 14u);
  EXPECT_EQ(m->variables().size(), 17u);  // 14 arm joints + one finger per gripper (the other mimics) + the torso lift
  const auto& torso = m->variables()[static_cast<std::size_t>(m->variableIndex("torso_lift_joint"))];
  EXPECT_DOUBLE_EQ(torso.lower, 0.0);
  EXPECT_DOUBLE_EQ(torso.upper, 0.33);
  EXPECT_DOUBLE_EQ(m->withState("home", m->neutral())[m->variableIndex("torso_lift_joint")],
                   0.3);  // the torso group's home
  const auto& pan = m->variables()[static_cast<std::size_t>(m->variableIndex("r_shoulder_pan_joint"))];
  EXPECT_DOUBLE_EQ(pan.lower, -2.2854);
  EXPECT_DOUBLE_EQ(pan.upper, 0.7146);
  const auto& lpan = m->variables()[static_cast<std::size_t>(m->variableIndex("l_shoulder_pan_joint"))];
  EXPECT_DOUBLE_EQ(lpan.lower, -0.7146);
  EXPECT_TRUE(m->variables()[static_cast<std::size_t>(m->variableIndex("r_forearm_roll_joint"))].continuous);
  EXPECT_TRUE(m->withinLimits(m->withState("home", m->neutral())));
  EXPECT_TRUE(m->withinLimits(m->withState("tucked", m->neutral())));
  EXPECT_EQ(m->endEffectors().size(), 2u);
  EXPECT_GT(m->disabledCollisions().size(), 20u);
  EXPECT_THROW((void)m->group("nope"), std::out_of_range);
}

TEST(ForwardKinematics, PosesComputedByHand) {
  const auto m = model();
  const auto& arm = m->group("right_arm");
  Eigen::VectorXd q = upright(*m);
  auto tool = [&] { return tipPose(*m, arm, q); };
  // Straight out in front: 0.1 + 0.4 + 0.321 + 0.18 past the pan axis at x = -0.05.
  EXPECT_TRUE(tool().translation().isApprox(Eigen::Vector3d(0.951, -0.188, kShoulderZ), 1e-12));
  EXPECT_TRUE(tool().linear().isIdentity(1e-12));
  // Pan -90 deg: the arm points to the robot's right.
  q[m->variableIndex("r_shoulder_pan_joint")] = -kPi / 2;
  EXPECT_TRUE(tool().translation().isApprox(Eigen::Vector3d(-0.05, -0.188 - 1.001, kShoulderZ), 1e-12));
  // Elbow -90 deg: the forearm and the tool point straight up from the elbow.
  q = upright(*m);
  q[m->variableIndex("r_elbow_flex_joint")] = -kPi / 2;
  EXPECT_TRUE(tool().translation().isApprox(Eigen::Vector3d(0.45, -0.188, kShoulderZ + 0.501), 1e-12));
  // Forearm roll turns the tool about its own axis only.
  q = upright(*m);
  q[m->variableIndex("r_forearm_roll_joint")] = 1.0;
  EXPECT_TRUE(tool().translation().isApprox(Eigen::Vector3d(0.951, -0.188, kShoulderZ), 1e-12));
  EXPECT_NEAR(Eigen::AngleAxisd(tool().linear()).angle(), 1.0, 1e-12);
  // The whole-robot pass agrees with the chain pass, and the left arm mirrors the right.
  RobotData data;
  forwardKinematics(*m, q, data);
  EXPECT_TRUE(data.link_poses[static_cast<std::size_t>(m->linkIndex("r_gripper_tool_frame"))].isApprox(tool(), 1e-12));
  EXPECT_TRUE(data.link_poses[static_cast<std::size_t>(m->linkIndex("l_gripper_tool_frame"))].translation().isApprox(
      Eigen::Vector3d(0.951, 0.188, kShoulderZ), 1e-12));
  // Mimic finger: the right finger follows the left one, opposite direction.
  q[m->variableIndex("r_gripper_l_finger_joint")] = 0.03;
  forwardKinematics(*m, q, data);
  const auto l = data.link_poses[static_cast<std::size_t>(m->linkIndex("r_gripper_l_finger_link"))].translation();
  const auto r = data.link_poses[static_cast<std::size_t>(m->linkIndex("r_gripper_r_finger_link"))].translation();
  EXPECT_NEAR((l - r).norm(), 0.06, 1e-12);
}

// The torso lift raises both arms; a robot placed elsewhere carries every link and tool pose,
// and the Jacobian turns with it.
TEST(ForwardKinematics, TheTorsoLiftsAndThePlacementCarriesTheRobot) {
  const auto m = model();
  const auto& arm = m->group("right_arm");
  Eigen::VectorXd q = upright(*m);
  const geometry::Pose high = tipPose(*m, arm, q);
  q[m->variableIndex("torso_lift_joint")] = 0.1;
  EXPECT_TRUE(tipPose(*m, arm, q).translation().isApprox(high.translation() - Eigen::Vector3d(0, 0, 0.2), 1e-12));
  const geometry::Pose where = geometry::makePose(Eigen::Vector3d(0.3, -0.2, 0),
                                                  Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())));
  const auto placed = m->placedAt(where);
  EXPECT_TRUE(m->rootPose().isApprox(geometry::Pose::Identity()));
  EXPECT_TRUE(tipPose(*placed, arm, q).isApprox(where * tipPose(*m, arm, q), 1e-12));
  RobotData a, b;
  forwardKinematics(*m, q, a);
  forwardKinematics(*placed, q, b);
  for (std::size_t l = 0; l < a.link_poses.size(); ++l)
    EXPECT_TRUE(b.link_poses[l].isApprox(where * a.link_poses[l], 1e-12));
  geometry::Pose tip;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 7), Jp(6, 7);
  tipJacobian(*m, arm, q, tip, J);
  tipJacobian(*placed, arm, q, tip, Jp);
  EXPECT_TRUE(Jp.topRows<3>().isApprox(where.linear() * J.topRows<3>(), 1e-12));
  EXPECT_TRUE(Jp.bottomRows<3>().isApprox(where.linear() * J.bottomRows<3>(), 1e-12));
  // IK for a world target, with the torso where q has it, lands the tool on the target.
  IkSettings s;
  s.max_restarts = 20;
  const geometry::Pose target = tipPose(*placed, arm, q);
  const auto r = solveIkGlobal(*placed, arm, target, groupValues(arm, upright(*m)), s, &q);
  ASSERT_TRUE(r.success()) << r.reason;
  Eigen::VectorXd solved = q;
  setGroupValues(arm, r.q, solved);
  EXPECT_LT((tipPose(*placed, arm, solved).translation() - target.translation()).norm(), 1e-4);
}

TEST(ForwardKinematics, JacobianMatchesFiniteDifferences) {
  const auto m = model();
  const auto& arm = m->group("left_arm");
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = m->neutral();
    setGroupValues(arm, randomWithin(*m, arm, rng), q);
    geometry::Pose tip;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 7);
    tipJacobian(*m, arm, q, tip, J);
    EXPECT_TRUE(tip.isApprox(tipPose(*m, arm, q), 1e-12));
    for (int c = 0; c < 7; ++c) {
      Eigen::VectorXd qp = q;
      const double h = 1e-6;
      qp[arm.variables[static_cast<std::size_t>(c)]] += h;
      const geometry::Pose tp = tipPose(*m, arm, qp);
      const Eigen::Vector3d dp = (tp.translation() - tip.translation()) / h;
      const Eigen::AngleAxisd dr(tp.linear() * tip.linear().transpose());
      EXPECT_LT((J.col(c).head<3>() - dp).norm(), 1e-5) << c;
      EXPECT_LT((J.col(c).tail<3>() - dr.angle() / h * dr.axis()).norm(), 1e-5) << c;
    }
  }
}

TEST(InverseKinematics, GlobalRoundTripsWithinLimits) {
  const auto m = model();
  const auto& arm = m->group("right_arm");
  std::mt19937 rng(5);
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q = m->neutral();
    setGroupValues(arm, randomWithin(*m, arm, rng), q);
    const geometry::Pose target = tipPose(*m, arm, q);
    IkSettings s;
    s.time_limit = 0.05;
    s.seed = static_cast<std::uint32_t>(trial);
    const auto r = solveIkGlobal(*m, arm, target, groupValues(arm, m->neutral()), s);
    if (!r.success()) continue;
    ++solved;
    Eigen::VectorXd sol = m->neutral();
    setGroupValues(arm, r.q, sol);
    EXPECT_TRUE(m->withinLimits(sol));
    const geometry::Pose reached = tipPose(*m, arm, sol);
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-5);
    EXPECT_LT(Eigen::AngleAxisd(reached.linear() * target.linear().transpose()).angle(), 1e-4);
  }
  EXPECT_GE(solved, 198) << "IK solved " << solved << " of 200 reachable poses";
}

TEST(InverseKinematics, WarmStartStaysNearTheSeed) {
  const auto m = model();
  const auto& arm = m->group("left_arm");
  std::mt19937 rng(9);
  Eigen::VectorXd q = m->withState("home", m->neutral());
  Eigen::VectorXd g = groupValues(arm, q);
  for (int step = 0; step < 100; ++step) {
    // A target moved 2 mm from the current tip: the solution must move only a little.
    Eigen::VectorXd full = m->neutral();
    setGroupValues(arm, g, full);
    geometry::Pose target = tipPose(*m, arm, full);
    target.translation() += 0.002 * Eigen::Vector3d(std::normal_distribution<double>()(rng), 0.5, 0.2).normalized();
    const auto r = solveIkLocal(*m, arm, target, g);
    ASSERT_TRUE(r.success()) << r.reason;
    EXPECT_LT((r.q - g).cwiseAbs().maxCoeff(), 0.05) << "a jump in joint space";
    g = r.q;
  }
}

TEST(InverseKinematics, UnreachableSaysWhy) {
  const auto m = model();
  const auto& arm = m->group("right_arm");
  geometry::Pose far = geometry::Pose::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0, 1);
  IkSettings s;
  s.time_limit = 0.01;
  const auto r = solveIkGlobal(*m, arm, far, groupValues(arm, m->neutral()), s);
  EXPECT_EQ(r.status, IkStatus::Timeout);
  EXPECT_NE(r.reason.find("no solution"), std::string::npos);
}

TEST(RobotModel, BrokenFilesAreNamed) {
  const test::TempDir dir("tangle_robot_tests");
  std::ofstream(dir / "broken.urdf") << "<robot name='x'><link name='a'/><joint name='j' type='revolute'>";
  std::ofstream(dir / "bad.srdf") << "<robot name='pr2_dual_arm'><group name='g'><chain base_link='torso_lift_link' "
                                     "tip_link='nowhere'/></group></robot>";
  const auto srdf = kRobots / "pr2_dual_arm.srdf", urdf = kRobots / "pr2_dual_arm.urdf";
  auto expectError = [](const auto& call, const std::string& part) {
    try {
      call();
      ADD_FAILURE() << "no error, expected " << part;
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expectError([&] { RobotModel::load(dir / "missing.urdf", srdf); }, "missing.urdf: file not found");
  expectError([&] { RobotModel::load(dir / "broken.urdf", srdf); }, "broken.urdf: not a valid URDF");
  expectError([&] { RobotModel::load(urdf, dir / "bad.srdf"); }, "no link named 'nowhere'");
}

// reachBelow bounds, in random configurations of both bundled robots (fingers anywhere in
// their travel), the distance from each arm joint's origin to every collision shape's farthest
// point below it; the hand and fingers are what the bound adds beyond the tool point.
TEST(RobotModel, ReachBelowBoundsEveryPointAJointMoves) {
  std::mt19937 rng(3);
  for (const char* name : {"pr2_dual_arm", "panda_dual_arm"}) {
    const auto m = RobotModel::load(kRobots / (std::string(name) + ".urdf"), kRobots / (std::string(name) + ".srdf"));
    const auto& g = m->group("right_arm");
    RobotData data;
    double slack = 1e9;
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::VectorXd q = m->neutral();
      setGroupValues(g, randomWithin(*m, g, rng), q);
      for (std::size_t v = 0; v < m->variables().size(); ++v)
        if (!m->variables()[v].continuous)
          q[static_cast<Eigen::Index>(v)] =
              std::uniform_real_distribution<double>(m->variables()[v].lower, m->variables()[v].upper)(rng);
      forwardKinematics(*m, q, data);
      for (const int ji : g.chain) {
        const auto& j = m->joints()[static_cast<std::size_t>(ji)];
        if (j.variable < 0) continue;
        const double reach = reachBelow(*m, ji);
        const Eigen::Vector3d origin = data.link_poses[static_cast<std::size_t>(j.child_link)].translation();
        std::vector<int> below{j.child_link};
        for (std::size_t k = 0; k < below.size(); ++k)
          for (const auto& c : m->joints())
            if (c.parent_link == below[k]) below.push_back(c.child_link);
        for (const int l : below)
          for (const auto& e : m->links()[static_cast<std::size_t>(l)].collision) {
            const double far = (data.link_poses[static_cast<std::size_t>(l)] * e.origin.translation() - origin).norm() +
                               collision::boundingRadius(e.shape);
            EXPECT_LE(far, reach + 1e-12)
                << name << " " << j.name << " link " << m->links()[static_cast<std::size_t>(l)].name;
            slack = std::min(slack, reach - far);
          }
      }
    }
    EXPECT_GE(slack, 0.0) << name;
  }
  // The PR2's wrist roll moves its fingers: at least the tool's 0.18 m plus the pads beyond it.
  const auto m = model();
  const auto& g = m->group("right_arm");
  const auto wrist = std::find_if(g.chain.begin(), g.chain.end(), [&](int ji) {
    return m->joints()[static_cast<std::size_t>(ji)].name == "r_wrist_roll_joint";
  });
  ASSERT_NE(wrist, g.chain.end());
  EXPECT_GT(reachBelow(*m, *wrist), 0.19);
}

// The links a chain's tip carries whatever its joints do: for both bundled robots, every link
// listed keeps its pose relative to the tip when the arm's joints change, and every link the
// arm moves that is not listed changes it.
TEST(RobotModel, LinksFixedToTipKeepTheirPoseRelativeToTheTip) {
  std::mt19937 rng(5);
  for (const char* name : {"pr2_dual_arm", "panda_dual_arm"}) {
    const auto m = RobotModel::load(kRobots / (std::string(name) + ".urdf"), kRobots / (std::string(name) + ".srdf"));
    const auto& g = m->group("right_arm");
    const auto fixed = linksFixedToTip(*m, g);
    const auto moved = linksMovedBy(*m, g);
    ASSERT_FALSE(fixed.empty()) << name;
    EXPECT_NE(std::find(fixed.begin(), fixed.end(), g.tip), fixed.end()) << name << ": the tip itself";
    for (int l : fixed)
      EXPECT_NE(std::find(moved.begin(), moved.end(), l), moved.end())
          << name << ": a fixed link the arm does not move";
    EXPECT_LT(fixed.size(), moved.size()) << name;
    RobotData a, b;
    const Eigen::VectorXd q0 = m->withState("home", m->neutral());
    std::vector<double> most(m->links().size(), 0.0);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q1 = q0;
      setGroupValues(g, randomWithin(*m, g, rng), q1);
      forwardKinematics(*m, q0, a);
      forwardKinematics(*m, q1, b);
      const auto& ta = a.link_poses[static_cast<std::size_t>(g.tip)];
      const auto& tb = b.link_poses[static_cast<std::size_t>(g.tip)];
      for (int l : moved) {
        const geometry::Pose ra = ta.inverse(Eigen::Isometry) * a.link_poses[static_cast<std::size_t>(l)];
        const geometry::Pose rb = tb.inverse(Eigen::Isometry) * b.link_poses[static_cast<std::size_t>(l)];
        most[static_cast<std::size_t>(l)] =
            std::max(most[static_cast<std::size_t>(l)],
                     (ra.translation() - rb.translation()).norm() + geometry::rotationAngle(ra, rb));
      }
    }
    for (int l : moved) {
      const bool listed = std::find(fixed.begin(), fixed.end(), l) != fixed.end();
      const std::string link = m->links()[static_cast<std::size_t>(l)].name;
      if (listed)
        EXPECT_LT(most[static_cast<std::size_t>(l)], 1e-9) << name << " " << link;
      else
        EXPECT_GT(most[static_cast<std::size_t>(l)], 1e-3) << name << " " << link;
    }
  }
}

// Forward kinematics turns the columns of a pose for a joint along x, y or z instead of
// multiplying by a rotation matrix: every link pose, the tips and the Jacobian's tip are the
// same numbers, to the last bit, as parent * origin * motion with Eigen's AngleAxis (the plans
// stay the same); in both bundled robots and in a robot whose axes point anywhere, both signs.
TEST(ForwardKinematics, TheSameNumbersAsTheMatrixProducts) {
  const test::TempDir dir("tangle_fk_tests");
  std::ofstream(dir / "tilted.urdf") << R"(<robot name="tilted">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0.1 0.2 0.3" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0.6 0.8 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.4" rpy="0 0.7 0"/>
    <axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0.2 0 0" rpy="0.1 0 0"/>
    <axis xyz="1 1 1"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="j4" type="continuous"><parent link="c"/><child link="d"/><origin xyz="0 0.1 0" rpy="0 0 1.2"/>
    <axis xyz="-1 0 0"/></joint>
  <joint name="j5" type="revolute"><parent link="d"/><child link="e"/><origin xyz="0 0 0.1" rpy="0.4 0.4 0.4"/>
    <axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";
  std::ofstream(dir / "tilted.srdf")
      << R"(<robot name="tilted"><group name="arm"><chain base_link="base" tip_link="e"/></group></robot>)";
  std::vector<std::shared_ptr<const RobotModel>> models{
      model(), RobotModel::load(kRobots / "panda_dual_arm.urdf", kRobots / "panda_dual_arm.srdf"),
      RobotModel::load(dir / "tilted.urdf", dir / "tilted.srdf")};
  std::mt19937 rng(11);
  for (const auto& m : models) {
    // The reference: parent * origin * (rotation about, or shift along, the axis), matrices.
    auto reference = [&](const Eigen::VectorXd& q) {
      std::vector<geometry::Pose> poses(m->links().size());
      poses[0] = m->rootPose();
      for (const auto& j : m->joints()) {
        const double v = j.variable >= 0   ? q[j.variable]
                         : j.mimic_of >= 0 ? j.mimic_multiplier * q[j.mimic_of] + j.mimic_offset
                                           : 0.0;
        geometry::Pose motion = geometry::Pose::Identity();
        if (j.type == JointType::Revolute || j.type == JointType::Continuous)
          motion.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
        if (j.type == JointType::Prismatic) motion.translation() = v * j.axis;
        poses[static_cast<std::size_t>(j.child_link)] =
            poses[static_cast<std::size_t>(j.parent_link)] * j.origin * motion;
      }
      return poses;
    };
    auto random = [&] {
      Eigen::VectorXd q(static_cast<Eigen::Index>(m->variables().size()));
      for (std::size_t i = 0; i < m->variables().size(); ++i) {
        const auto& v = m->variables()[i];
        q[static_cast<Eigen::Index>(i)] =
            std::uniform_real_distribution<double>(v.continuous ? -kPi : v.lower, v.continuous ? kPi : v.upper)(rng);
      }
      return q;
    };
    RobotData data, updated;
    std::vector<char> changed;
    Eigen::VectorXd previous = random();
    forwardKinematics(*m, previous, updated);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd q = random();
      const auto expected = reference(q);
      forwardKinematics(*m, q, data);
      updateForwardKinematics(*m, q, previous, updated, changed);
      previous = q;
      for (std::size_t l = 0; l < expected.size(); ++l) {
        ASSERT_TRUE(data.link_poses[l].matrix() == expected[l].matrix())
            << m->name() << " link " << m->links()[l].name << "\n"
            << data.link_poses[l].matrix() << "\n"
            << expected[l].matrix();
        ASSERT_TRUE(updated.link_poses[l].matrix() == expected[l].matrix())
            << m->name() << " link " << m->links()[l].name << " (updated)";
      }
      for (const auto& g : m->groups()) {
        if (g.chain.empty()) continue;
        const auto& tip = expected[static_cast<std::size_t>(g.tip)];
        EXPECT_TRUE(tipPose(*m, g, q).matrix() == tip.matrix()) << m->name() << " " << g.name;
        geometry::Pose jt;
        Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
        tipJacobian(*m, g, q, jt, jacobian);
        EXPECT_TRUE(jt.matrix() == tip.matrix()) << m->name() << " " << g.name << " (the Jacobian's tip)";
      }
    }
  }
}
