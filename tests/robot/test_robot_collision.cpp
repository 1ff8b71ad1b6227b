// Robot collision: the named states are free, known bad configurations are caught, and a
// held ring may touch only the gripper that holds it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;
using namespace tangle::robot;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

struct RobotCollisionTest : ::testing::Test {
  std::shared_ptr<const RobotModel> model =
      RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  std::shared_ptr<const scene::Scene> scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  Eigen::VectorXd home = model->withState("home", model->neutral());

  void set(Eigen::VectorXd& q, const std::string& joint, double v) { q[model->variableIndex(joint)] = v; }
  static bool has(const std::vector<RobotContact>& contacts, const std::string& a, const std::string& b_prefix) {
    for (const auto& c : contacts)
      if ((c.a == a && c.b.rfind(b_prefix, 0) == 0) || (c.b == a && c.a.rfind(b_prefix, 0) == 0)) return true;
    return false;
  }
};

// The ring held at the right gripper's tool point: the wire between the closed fingers.
geometry::Pose heldRing() {
  geometry::Pose t = geometry::Pose::Identity();
  t.linear().col(0) = Eigen::Vector3d::UnitZ();  // the gap away from the fingers
  t.linear().col(1) = Eigen::Vector3d::UnitX();
  t.linear().col(2) = Eigen::Vector3d::UnitY();
  t.translation() = Eigen::Vector3d(0, 0, 0.035);
  return t;
}

}  // namespace

TEST_F(RobotCollisionTest, NamedStatesAreFreeWithTheRingHooked) {
  RobotCollision rc(model, *scene, scene->worldPose("hooked_a"));
  for (const char* state : {"home", "tucked"}) {
    rc.setPositions(model->withState(state, model->neutral()));
    const auto c = rc.firstContact();
    EXPECT_FALSE(c.has_value()) << state << ": " << c->a << " touches " << c->b;
  }
}

TEST_F(RobotCollisionTest, ArmThroughTheTableIsCaught) {
  RobotCollision rc(model, *scene);
  Eigen::VectorXd q = home;
  for (const char* j : {"r_shoulder_pan_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint", "r_wrist_flex_joint"})
    set(q, j, 0.0);
  set(q, "r_shoulder_lift_joint", 0.5);  // straight out, 29 deg down: through the table top
  rc.setPositions(q);
  EXPECT_TRUE(has(rc.allContacts(), "table", "r_"));
}

TEST_F(RobotCollisionTest, CrossedArmsAreCaught) {
  RobotCollision rc(model, *scene);
  Eigen::VectorXd q = model->neutral();
  set(q, "r_shoulder_pan_joint", 0.7);
  set(q, "l_shoulder_pan_joint", -0.7);
  rc.setPositions(q);
  bool arms = false;
  for (const auto& c : rc.allContacts())
    arms = arms || (c.a.rfind("r_", 0) == 0 && c.b.rfind("l_", 0) == 0) ||
           (c.a.rfind("l_", 0) == 0 && c.b.rfind("r_", 0) == 0);
  EXPECT_TRUE(arms);
}

TEST_F(RobotCollisionTest, HeldRingTouchesItsGripperButNotTheOtherArm) {
  RobotCollision rc(model, *scene, geometry::Pose::Identity());
  // The right hand in the middle of the workspace, pointing down, where the left can reach.
  const auto& right = model->group("right_arm");
  IkSettings s;
  s.time_limit = 0.2;
  const auto put =
      solveIkGlobal(*model, right, geometry::poseFromXyzWxyz({0.4, -0.05, 1.0}, {0.7071068, 0, 0.7071068, 0}),
                    groupValues(right, home), s, &home);
  ASSERT_TRUE(put.success()) << put.reason;
  Eigen::VectorXd q = home;
  setGroupValues(right, put.q, q);
  rc.setPositions(q);
  const std::vector<std::string> right_gripper{"r_gripper_l_finger_link", "r_gripper_r_finger_link",
                                               "r_wrist_roll_link"};
  rc.attachObject("r_gripper_tool_frame", heldRing(), right_gripper);
  EXPECT_FALSE(rc.firstContact().has_value()) << "held: contact with its own gripper is allowed";
  // The fingers really are on the wire: released where it is, the same contact counts.
  rc.detachObject();
  EXPECT_TRUE(has(rc.allContacts(), "ring", "r_gripper"));
  rc.attachObject("r_gripper_tool_frame", heldRing(), right_gripper);
  // Bring the left gripper's tool point onto the held wire: a collision with the other arm.
  const geometry::Pose right_tool = tipPose(*model, right, q);
  const geometry::Pose ring = right_tool * heldRing();
  geometry::Pose target = ring * geometry::makePose(Eigen::Vector3d(0, 0.035, 0), Eigen::Quaterniond::Identity());
  target.linear() = right_tool.linear();
  const auto& left = model->group("left_arm");
  const auto ik = solveIkGlobal(*model, left, target, groupValues(left, home), s, &q);
  ASSERT_TRUE(ik.success()) << ik.reason;
  setGroupValues(left, ik.q, q);
  rc.setPositions(q);
  EXPECT_TRUE(has(rc.allContacts(), "ring", "l_")) << "the held ring must collide with the other arm";
}

// Every bundled robot's named states are free of itself and of every bundled class's scene,
// with the object at each problem's start: the states a plan starts in and tucks into.
TEST(BundledRobots, NamedStatesAreFreeInEveryBundledScene) {
  const auto robots = scene::discoverRobots(kSource / "robots");
  ASSERT_GE(robots.size(), 2u);
  for (const auto& r : robots) {
    const auto model = RobotModel::load(r.files.urdf, r.files.srdf, r.files.joint_limits);
    for (const auto& c : scene::discoverProblemClasses(kSource / "problems"))
      for (const auto& entry : c.problems) {
        const auto problem = scene::loadProblem(entry.file);
        RobotCollision rc(model, *problem.scene, problem.start);
        for (const char* state : {"home", "tucked"}) {
          const auto q = model->withState(state, model->neutral());
          EXPECT_TRUE(model->withinLimits(q)) << r.name << " " << state;
          rc.setPositions(q);
          const auto hit = rc.firstContact();
          EXPECT_FALSE(hit.has_value()) << r.name << " " << state << " in " << c.name << "/" << problem.name << ": "
                                        << hit->a << " touches " << hit->b;
        }
      }
  }
}

// The Panda-like arms follow Franka's published kinematics: with every joint at zero the
// flange stands 0.088 m forward of the base axis and 0.926 m above the base (0.333 + 0.316 +
// 0.384 - 0.107), pointing down; the tool point is 0.1034 m further down.
TEST(BundledRobots, ThePandaArmsFollowFrankasNumbers) {
  const auto model = RobotModel::load(kSource / "robots/panda_dual_arm.urdf", kSource / "robots/panda_dual_arm.srdf");
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model->variables().size()));
  for (const auto& [group, y] : {std::pair{"right_arm", -0.25}, std::pair{"left_arm", 0.25}}) {
    const auto tool = tipPose(*model, model->group(group), zero);
    EXPECT_LT((tool.translation() - Eigen::Vector3d(0.088, y, 0.80 + 0.926 - 0.1034)).norm(), 1e-9)
        << group << " " << tool.translation().transpose();
    EXPECT_LT((tool.linear().col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-9) << "approach straight down";
  }
}

// Skipping stretches by bounding boxes answers as checking every state does: random straight
// motions of the right arm (from home, toward the card, the table and the other arm; many
// collide), each checked both ways at 2 mm, with the ring hooked on the card.
TEST_F(RobotCollisionTest, SkippingFarStretchesAnswersAsEveryStateDoes) {
  RobotCollision rc(model, *scene, scene->worldPose("hooked_a"));
  const auto& group = model->group("right_arm");
  rc.setMovingLinks(linksMovedBy(*model, group));
  const std::vector<double> reach = chainReach(*model, group);
  std::mt19937 rng(17);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd start(static_cast<Eigen::Index>(group.variables.size()));
  for (std::size_t i = 0; i < group.variables.size(); ++i)
    start[static_cast<Eigen::Index>(i)] = home[group.variables[i]];
  int colliding = 0, free = 0;
  std::size_t states_every = 0, states_skipping = 0;
  for (int trial = 0; trial < 150; ++trial) {
    Eigen::VectorXd a = start, b = start;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      a[i] += 0.3 * gauss(rng);
      b[i] += 0.6 * gauss(rng);
    }
    Eigen::VectorXd full = home;
    auto at = [&](const Eigen::VectorXd& g) {
      setGroupValues(group, g, full);
      return full;
    };
    if (!rc.isValid(at(a))) continue;  // the start is the caller's
    double travel = 0;
    for (Eigen::Index i = 0; i < a.size(); ++i) travel += std::abs(b[i] - a[i]) * reach[static_cast<std::size_t>(i)];
    const auto steps = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(travel / 0.002)));
    bool every = true;
    for (std::size_t s = 1; s <= steps && every; ++s) {
      every = rc.isValid(at(a + (static_cast<double>(s) / static_cast<double>(steps)) * (b - a)));
      ++states_every;
    }
    // The robot left elsewhere first, the other arm too (bodies that do not move in the
    // motion stand elsewhere before it): the answer must not depend on it.
    Eigen::VectorXd elsewhere = home;
    for (const char* j : {"l_shoulder_pan_joint", "l_shoulder_lift_joint", "l_elbow_flex_joint", "l_wrist_flex_joint"})
      elsewhere[model->variableIndex(j)] += 0.5 * gauss(rng);
    rc.setPositions(elsewhere);
    const std::size_t before = rc.checks();
    const bool skipping =
        rc.statesFree(steps, travel / static_cast<double>(steps), [&](std::size_t s) -> const Eigen::VectorXd& {
          setGroupValues(group, a + (static_cast<double>(s) / static_cast<double>(steps)) * (b - a), full);
          return full;
        });
    states_skipping += rc.checks() - before;
    EXPECT_EQ(skipping, every) << "trial " << trial << ", " << steps << " states";
    (every ? free : colliding) += 1;
  }
  EXPECT_GT(free, 20);
  EXPECT_GT(colliding, 20);
  EXPECT_LT(states_skipping, states_every) << "skipping checked no fewer states";
  rc.setMovingLinks({});
}

// Where the robot stood before a motion check does not enter its answer: the resting ring
// placed in the left gripper as it stood (touching it), the left arm then back at home for the
// right arm's motion, which touches nothing.
TEST_F(RobotCollisionTest, AMotionCheckDoesNotDependOnWhereTheRobotStoodBefore) {
  RobotCollision rc(model, *scene, scene->worldPose("hooked_a"));
  const auto& right = model->group("right_arm");
  Eigen::VectorXd aside = home;
  aside[model->variableIndex("l_shoulder_pan_joint")] += 0.8;
  rc.setObjectPose(tipPose(*model, model->group("left_arm"), aside));  // the wire through the left hand
  rc.setPositions(aside);
  const auto touching = rc.firstContact();
  ASSERT_TRUE(touching.has_value());
  EXPECT_TRUE(touching->a == "ring" || touching->b == "ring") << touching->a << " - " << touching->b;
  rc.setMovingLinks(linksMovedBy(*model, right));
  Eigen::VectorXd full = home;
  Eigen::VectorXd a(static_cast<Eigen::Index>(right.variables.size()));
  for (std::size_t i = 0; i < right.variables.size(); ++i) a[static_cast<Eigen::Index>(i)] = home[right.variables[i]];
  Eigen::VectorXd b = a;
  b[0] += 0.2;  // the shoulder pans a little
  const std::size_t steps = 50;
  bool every = true;
  for (std::size_t s = 1; s <= steps && every; ++s) {
    setGroupValues(right, a + (static_cast<double>(s) / steps) * (b - a), full);
    every = rc.isValid(full);
  }
  ASSERT_TRUE(every) << "the right arm's motion should touch nothing";
  rc.setPositions(aside);  // as it stood before
  EXPECT_TRUE(rc.statesFree(steps, 0.002, [&](std::size_t s) -> const Eigen::VectorXd& {
    setGroupValues(right, a + (static_cast<double>(s) / steps) * (b - a), full);
    return full;
  }));
  rc.setMovingLinks({});
}

// The ring held by the left hand while the right arm moves: it does not move, so its pairs with
// what does not move either are checked once, not at every state; the answers stay those of
// checking every state, a held ring touching the card included (at every state then).
TEST_F(RobotCollisionTest, AnObjectHeldByAnArmThatStaysAnswersAsEveryStateDoes) {
  const auto& left = model->group("left_arm");
  const auto& right = model->group("right_arm");
  const auto card =
      *std::find_if(scene->obstacles.begin(), scene->obstacles.end(), [](const auto& o) { return o.name == "card"; });
  std::mt19937 rng(23);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const std::vector<double> reach = chainReach(*model, right);
  Eigen::VectorXd start(static_cast<Eigen::Index>(right.variables.size()));
  for (std::size_t i = 0; i < right.variables.size(); ++i)
    start[static_cast<Eigen::Index>(i)] = home[right.variables[i]];
  int free = 0, colliding = 0, ring_on_card = 0;
  for (int trial = 0; trial < 80; ++trial) {
    RobotCollision rc(model, *scene, scene->worldPose("hooked_a"));
    // Held where it hangs on the card (free), or through the card itself (touching it).
    const geometry::Pose ring = trial % 4 == 3 ? card.pose : scene->worldPose("hooked_a");
    rc.setPositions(home);
    rc.attachObject(left.tip_link, tipPose(*model, left, home).inverse(Eigen::Isometry) * ring, {});
    rc.setMovingLinks(linksMovedBy(*model, right));
    Eigen::VectorXd a = start, b = start;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      a[i] += 0.3 * gauss(rng);
      b[i] += 0.6 * gauss(rng);
    }
    Eigen::VectorXd full = home;
    auto at = [&](const Eigen::VectorXd& g) -> const Eigen::VectorXd& {
      setGroupValues(right, g, full);
      return full;
    };
    double travel = 0;
    for (Eigen::Index i = 0; i < a.size(); ++i) travel += std::abs(b[i] - a[i]) * reach[static_cast<std::size_t>(i)];
    const auto steps = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(travel / 0.002)));
    bool every = true;
    for (std::size_t s = 1; s <= steps && every; ++s)
      every = rc.isValid(at(a + (static_cast<double>(s) / static_cast<double>(steps)) * (b - a)));
    rc.setPositions(at(a));
    const bool skipping =
        rc.statesFree(steps, travel / static_cast<double>(steps), [&](std::size_t s) -> const Eigen::VectorXd& {
          return at(a + (static_cast<double>(s) / static_cast<double>(steps)) * (b - a));
        });
    EXPECT_EQ(skipping, every) << "trial " << trial << ", " << steps << " states";
    if (!skipping) {
      const auto c = rc.firstContact();  // at the state statesFree stopped at
      ASSERT_TRUE(c.has_value()) << "trial " << trial;
      ring_on_card += (c->a == "ring" && c->b == "card") || (c->a == "card" && c->b == "ring");
    }
    (every ? free : colliding) += 1;
  }
  EXPECT_GT(free, 10);
  EXPECT_GT(colliding, 25);
  EXPECT_GE(ring_on_card, 15) << "the ring held through the card touches it whatever the other arm does";
}

// firstContactOf(the links fixed to the tip) finds the contacts that no other configuration of
// the arm for the same tip pose avoids: random right-arm configurations near the card with the
// ring hooked on it; where such a contact is found, every other IK solution for that tip pose
// has it too, and firstContact() finds a contact there; an arm contact it leaves alone.
TEST_F(RobotCollisionTest, ContactsOfTheToolsEndStayOnEveryIkBranch) {
  RobotCollision rc(model, *scene, scene->worldPose("hooked_a"));
  const auto& group = model->group("right_arm");
  rc.setMovingLinks(linksMovedBy(*model, group));
  const auto fixed = linksFixedToTip(*model, group);
  std::mt19937 rng(29);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd start(static_cast<Eigen::Index>(group.variables.size()));
  for (std::size_t i = 0; i < group.variables.size(); ++i)
    start[static_cast<Eigen::Index>(i)] = home[group.variables[i]];
  int tool_contacts = 0, arm_only = 0, other_branches = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Eigen::VectorXd g = start;
    for (Eigen::Index i = 0; i < g.size(); ++i) g[i] += 0.6 * gauss(rng);
    Eigen::VectorXd full = home;
    setGroupValues(group, g, full);
    if (!model->withinLimits(full)) continue;
    rc.setPositions(full);
    const auto any = rc.firstContact();
    const auto tool = rc.firstContactOf(fixed);
    if (tool) {
      ++tool_contacts;
      EXPECT_TRUE(any.has_value()) << "trial " << trial;
      const auto target = tipPose(*model, group, full);
      for (int branch = 0; branch < 3; ++branch) {
        Eigen::VectorXd seed = start;
        for (Eigen::Index i = 0; i < seed.size(); ++i) seed[i] += 1.0 * gauss(rng);
        const auto ik = solveIkGlobal(*model, group, target, seed, {}, &full);
        if (!ik.success()) continue;
        Eigen::VectorXd other = full;
        setGroupValues(group, ik.q, other);
        rc.setPositions(other);
        if ((ik.q - g).cwiseAbs().maxCoeff() > 0.05) ++other_branches;
        EXPECT_TRUE(rc.firstContactOf(fixed).has_value())
            << "trial " << trial << " branch " << branch << ": " << tool->a << " - " << tool->b;
        EXPECT_TRUE(rc.firstContact().has_value()) << "trial " << trial << " branch " << branch;
      }
    } else if (any) {
      ++arm_only;
    }
  }
  EXPECT_GT(tool_contacts, 10);
  EXPECT_GT(other_branches, 10) << "too few other IK branches tried";
  EXPECT_GT(arm_only, 5) << "no contact of the arm alone among the trials";
  rc.setMovingLinks({});
}
