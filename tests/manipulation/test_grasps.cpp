// The ring's 24 grasps: the tool point on the wire, the fingers around it, the palm clear.
#include <gtest/gtest.h>

#include <fstream>

#include "../TempDir.h"
#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {
const std::filesystem::path kSource(TANGLE_SOURCE_DIR);
}

TEST(GraspSet, TheBundledSetHasThePapersTwentyFourGrasps) {
  const auto scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  ASSERT_FALSE(scene->object.grasps_file.empty());
  const auto set = manipulation::loadGraspSet(scene->object.grasps_file);
  ASSERT_EQ(set.grasps.size(), 24u);
  const auto& ring = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  int sideways = 0, aligned = 0;
  for (const auto& g : set.grasps) {
    const Eigen::Vector3d p = g.object_T_tool.translation();
    // On the wire's centreline; aligned grasps 0.75 mm nearer the ring's centre, for the wire
    // curves along their straight pads (scripts/make_ring_grasps.py).
    const double inward = g.name.starts_with("aligned") ? 0.00075 : 0.0;
    EXPECT_NEAR(std::hypot(p.x(), p.y()), ring.major_radius - inward, 1e-6) << g.name << ": tool point on the wire";
    EXPECT_NEAR(p.z(), 0.0, 1e-9);
    EXPECT_GT(std::abs(std::atan2(p.y(), p.x())), ring.gap_angle / 2 + 0.3) << g.name << ": away from the missing arc";
    const Eigen::Vector3d tangent = Eigen::Vector3d(-p.y(), p.x(), 0).normalized();
    const Eigen::Vector3d close = g.object_T_tool.linear().col(1), approach = g.object_T_tool.linear().col(0);
    EXPECT_NEAR(close.dot(tangent), 0.0, 1e-6) << g.name << ": fingers close across the wire";
    if (std::abs(approach.z()) > 0.99) ++aligned;
    if (std::abs(approach.z()) < 1e-6) ++sideways;
    const geometry::Pose pre = set.preGrasp(g);
    EXPECT_NEAR((pre.translation() - (p - set.pre_grasp_distance * approach)).norm(), 0.0, 1e-12);
  }
  EXPECT_EQ(sideways, 12);
  EXPECT_EQ(aligned, 12);
}

TEST(GraspSet, EveryGraspHoldsTheWireBetweenTheFingersWithThePalmClear) {
  const auto scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  const auto set = manipulation::loadGraspSet(scene->object.grasps_file);
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  Eigen::VectorXd q = model->withState("home", model->neutral());  // the right hand up in free space
  const geometry::Pose tool = robot::tipPose(*model, model->group("right_arm"), q);
  auto contacts = [&](double finger, const manipulation::Grasp& g) {
    robot::RobotCollision rc(model, *scene, tool * g.object_T_tool.inverse(Eigen::Isometry));
    q[model->variableIndex("r_gripper_l_finger_joint")] = finger;
    rc.setPositions(q);
    std::set<std::string> touched;
    for (const auto& c : rc.allContacts())
      if (c.a == "ring" || c.b == "ring") touched.insert(c.a == "ring" ? c.b : c.a);
    return touched;
  };
  for (const auto& g : set.grasps) {
    const auto closed = contacts(set.finger_closed, g);
    EXPECT_TRUE(closed.count("r_gripper_l_finger_link") && closed.count("r_gripper_r_finger_link")) << g.name;
    EXPECT_EQ(closed.count("r_wrist_roll_link"), 0u) << g.name << ": the palm touches the ring";
    EXPECT_EQ(closed.size(), 2u) << g.name << ": only the fingers touch the ring";
    EXPECT_TRUE(contacts(set.finger_open, g).empty()) << g.name << ": open fingers must clear the wire";
  }
}

TEST(GraspSet, BadFileIsNamed) {
  const test::TempDir dir("tangle_bad_grasps");
  const auto file = dir / "tangle_bad_grasps.yaml";
  std::ofstream(file) << "format: tangle-grasps\nversion: 1\nobject: ring\ngrasps:\n  - {name: a, position: [0, 0, 0], "
                         "orientation: [1, 0, 0, 0]}\n"
                         "  - {name: a, position: [0, 0, 0], orientation: [1, 0, 0, 0]}\n";
  try {
    (void)manipulation::loadGraspSet(file);
    FAIL();
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("used twice"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tangle_bad_grasps.yaml:6"), std::string::npos) << e.what();
  }
}

// Signed distances that the fit check rests on: exact for primitives, by the triangles (and a
// ray's parity for inside) for meshes.
TEST(GraspFit, SignedDistancesOfShapes) {
  EXPECT_NEAR(collision::signedDistance(collision::Box{{0.2, 0.1, 0.1}}, {0.15, 0, 0}), 0.05, 1e-12);
  EXPECT_NEAR(collision::signedDistance(collision::Box{{0.2, 0.1, 0.1}}, {0, 0, 0}), -0.05, 1e-12);
  EXPECT_NEAR(collision::signedDistance(collision::Sphere{0.1}, {0, 0.3, 0}), 0.2, 1e-12);
  EXPECT_NEAR(collision::signedDistance(collision::Cylinder{0.05, 0.2}, {0, 0, 0.15}), 0.05, 1e-12);
  EXPECT_NEAR(collision::signedDistance(collision::Capsule{0.05, 0.2}, {0, 0, 0.2}), 0.05, 1e-12);
  const auto ring = collision::makeSplitRing({0.035, 0.0025, 0.2618});
  EXPECT_LT(collision::signedDistance(ring, {0, 0.035, 0}), -0.002) << "the wire's centre is inside";
  EXPECT_NEAR(collision::signedDistance(ring, {0, 0.040, 0}), 0.0025, 2e-4)
      << "5 mm off the centreline: 2.5 mm outside";
  EXPECT_GT(collision::signedDistance(ring, {0, 0, 0}), 0.03) << "the ring's centre is empty";
  EXPECT_GT(collision::signedDistance(ring, {0.035, 0, 0}), 0.001) << "the missing arc holds no wire";
}

// Grasps written for a 35 mm ring, used with a 40 mm one: refused when the scene's grasps are
// loaded, naming the file and the grasp (they used to plan and validate, holding nothing).
TEST(GraspFit, GraspsOfAnotherRingAreRefused) {
  const auto scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  EXPECT_NO_THROW((void)manipulation::loadGraspSetFor(*scene));
  auto bigger = *scene;
  auto params = std::get<collision::SplitRing>(bigger.object.shape.shape).params;
  params.major_radius = 0.040;
  bigger.object.shape.shape = collision::makeSplitRing(params);
  try {
    (void)manipulation::loadGraspSetFor(bigger);
    FAIL() << "a 40 mm ring took the 35 mm grasps";
  } catch (const scene::SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ring_grasps.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find("mm outside"), std::string::npos) << m;
  }
  auto renamed = *scene;
  renamed.object.name = "key";
  EXPECT_THROW((void)manipulation::loadGraspSetFor(renamed), scene::SceneError);
}

// Generated grasps for the ring and the PR2's hand: they fit the ring, close only the fingers
// on it (each at its own closed value), clear it when open, survive a save and a load, and
// the same seed gives the same set.
TEST(GraspGeneration, RingGraspsHoldTheWireWithTheFingersAlone) {
  const auto scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  const auto arms = robot::grippingArms(*model);
  ASSERT_FALSE(arms.empty());
  const manipulation::HandModel hand(*model, arms.front());
  // The PR2 model's fingers each move 0..45 mm from the middle: the opening is twice the joint.
  EXPECT_NEAR(hand.opening(0.01), 0.02, 2e-4);
  EXPECT_NEAR(hand.fingerFor(0.03), 0.015, 2e-4);
  manipulation::GraspGenerationSettings settings;
  settings.max_grasps = 16;
  manipulation::GraspGenerationReport report;
  const auto set = manipulation::generateGrasps(scene->object, *model, arms.front(), settings, &report);
  EXPECT_EQ(set.grasps.size(), 16u) << report.summary();
  EXPECT_NO_THROW(manipulation::requireGraspsFit(set, scene->object));
  const auto& ring = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  // The fingers close until the hand presses the squeeze into the wire, both pads alike.
  const manipulation::HandDepth depth(hand, scene->object);
  for (const auto& g : set.grasps) {
    EXPECT_NEAR(depth(g.object_T_tool, *g.finger_closed), settings.squeeze, 1e-4) << g.name;
    const auto [minus, plus] = depth.sides(g.object_T_tool, *g.finger_closed);
    EXPECT_GE(std::min(minus, plus), 0.5 * settings.squeeze) << g.name;
  }
  Eigen::VectorXd q = model->withState("home", model->neutral());
  const geometry::Pose tool = robot::tipPose(*model, model->group(arms.front().group), q);
  for (const auto& g : set.grasps) {
    ASSERT_TRUE(g.finger_closed.has_value());
    // Across the wire: the closing axis is square to the wire's tangent at the tool point.
    const Eigen::Vector3d p = g.object_T_tool.translation();
    EXPECT_NEAR(std::hypot(std::hypot(p.x(), p.y()) - ring.major_radius, p.z()), 0.0, ring.minor_radius) << g.name;
    const Eigen::Vector3d tangent = Eigen::Vector3d(-p.y(), p.x(), 0).normalized();
    EXPECT_LT(std::abs(g.object_T_tool.linear().col(1).dot(tangent)),
              std::sin(std::atan(settings.friction_coefficient)))
        << g.name;
    auto touched = [&](double finger) {
      robot::RobotCollision rc(model, *scene, tool * g.object_T_tool.inverse(Eigen::Isometry));
      q[arms.front().finger] = finger;
      rc.setPositions(q);
      std::set<std::string> links;
      for (const auto& c : rc.allContacts())
        if (c.a == "ring" || c.b == "ring") links.insert(c.a == "ring" ? c.b : c.a);
      return links;
    };
    const auto closed = touched(*g.finger_closed);
    EXPECT_EQ(closed, (std::set<std::string>{"r_gripper_l_finger_link", "r_gripper_r_finger_link"})) << g.name;
    EXPECT_TRUE(touched(set.finger_open).empty()) << g.name << ": the open hand touches the ring";
  }
  test::TempDir dir;
  manipulation::saveGraspSet(set, dir / "g.yaml", {"a test"});
  const auto loaded = manipulation::loadGraspSet(dir / "g.yaml");
  ASSERT_EQ(loaded.grasps.size(), set.grasps.size());
  EXPECT_NEAR(loaded.finger_open, set.finger_open, 1e-9);
  for (std::size_t i = 0; i < set.grasps.size(); ++i) {
    EXPECT_EQ(loaded.grasps[i].name, set.grasps[i].name);
    EXPECT_NEAR(geometry::rotationAngle(loaded.grasps[i].object_T_tool, set.grasps[i].object_T_tool), 0.0, 1e-6);
    EXPECT_NEAR(*loaded.grasps[i].finger_closed, *set.grasps[i].finger_closed, 1e-9);
  }
  const auto again = manipulation::generateGrasps(scene->object, *model, arms.front(), settings);
  ASSERT_EQ(again.grasps.size(), set.grasps.size());
  for (std::size_t i = 0; i < set.grasps.size(); ++i)
    EXPECT_TRUE(again.grasps[i].object_T_tool.isApprox(set.grasps[i].object_T_tool));
}

// An object the hand cannot span: one error naming the object and saying why.
// The time limit bounds the sampling of pairs too (each sample's ray crosses every triangle):
// a million samples on the hanger stop where the limit is, and the error says so.
TEST(GraspGeneration, TheTimeLimitStopsTheSamplingOfPairs) {
  const auto scene = scene::loadScene(kSource / "problems/coat_hanger/scene.yaml");
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  manipulation::GraspGenerationSettings settings;
  settings.surface_samples = 1000000;
  settings.time_limit = 0.05;
  manipulation::GraspGenerationReport report;
  try {
    const auto set =
        manipulation::generateGrasps(scene->object, *model, robot::grippingArms(*model).front(), settings, &report);
    EXPECT_TRUE(report.stopped_at_time_limit);  // a very fast machine may keep a few
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("before the time limit"), std::string::npos) << e.what();
  }
  // The report is written before the error: fewer pairs than samples were drawn.
  EXPECT_LT(report.pairs, settings.surface_samples);
}

TEST(GraspGeneration, AnObjectTooBigForTheHandIsAnErrorThatSaysWhy) {
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  scene::ManipulatedObject ball;
  ball.name = "ball";
  ball.shape.type = "sphere";
  ball.shape.shape = collision::Sphere{0.2};
  try {
    (void)manipulation::generateGrasps(ball, *model, robot::grippingArms(*model).front(), {});
    FAIL() << "a 40 cm ball got grasps";
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no grasp for 'ball'"), std::string::npos) << what;
    EXPECT_NE(what.find("too wide"), std::string::npos) << what;
  }
}
