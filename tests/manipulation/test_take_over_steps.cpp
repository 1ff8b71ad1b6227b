// The steps of a take-over, each on its own: what it adds (kinds, where each segment starts and
// ends, what it leaves unmoved), that a failed step says why and leaves the robot state as it
// was, and HeldObject, the one owner of where the object is. TakeOut's scene, the PR2, the
// ring resting at the problem's start.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <random>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/TakeOverSteps.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;
using manipulation::StepResult;

namespace {

struct StepsTest : ::testing::Test {
  void SetUp() override {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem = scene::loadProblem(std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card/takeout.yaml");
    const auto loaded = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                                std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
    model = loaded->placedAt(problem.robotPose());
    grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
    arms = robot::grippingArms(*model);
    start = manipulation::startConfiguration(*model, problem);
    tucked = model->withState(problem.rest_state, start);
    collision = std::make_unique<robot::RobotCollision>(model, *problem.scene, problem.start);
    object = std::make_unique<manipulation::HeldObject>(*model, arms, grasps, *collision);
    motions = std::make_unique<manipulation::DirectArmMotions>(*collision, arm_planning::ArmPlanningSettings{});
    steps = std::make_unique<manipulation::TakeOverSteps>(model, arms, grasps, *collision, *object, *motions, tucked);
    right = arm("right_arm");
  }
  int arm(const std::string& group) const {
    for (std::size_t i = 0; i < arms.size(); ++i)
      if (arms[i].group == group) return static_cast<int>(i);
    return -1;
  }
  const robot::Group& group(int a) const { return model->group(arms[static_cast<std::size_t>(a)].group); }
  // Every waypoint within the limits and, the object where the segment says, touching nothing
  // (a fresh collision model: the steps' own is not asked).
  void expectFree(const plan::Segment& s) const {
    robot::RobotCollision check(model, *problem.scene, problem.start);
    if (!s.held_by.empty()) {
      const auto& a = arms[static_cast<std::size_t>(arm(s.held_by.front().arm))];
      check.attachObject(model->group(a.group).tip_link,
                         graspNamed(s.held_by.front().grasp).object_T_tool.inverse(Eigen::Isometry), a.gripper_links);
    }
    for (const auto& w : s.waypoints) {
      EXPECT_TRUE(model->withinLimits(w.q));
      if (s.held_by.empty()) check.setObjectPose(w.object);
      check.setPositions(w.q);
      const auto c = check.firstContact();
      EXPECT_FALSE(c.has_value()) << plan::toString(s.kind) << ": " << (c ? c->a + " touches " + c->b : "");
    }
  }
  const manipulation::Grasp& graspNamed(const std::string& name) const {
    for (const auto& g : grasps.grasps)
      if (g.name == name) return g;
    throw std::out_of_range(name);
  }
  // The grasps of the resting ring the right arm reaches, its hand open touching nothing.
  std::vector<std::pair<const manipulation::Grasp*, Eigen::VectorXd>> reachableGrasps() const {
    std::vector<std::pair<const manipulation::Grasp*, Eigen::VectorXd>> out;
    const auto& g = group(right);
    robot::RobotCollision check(model, *problem.scene, problem.start);
    for (const auto& grasp : grasps.grasps) {
      robot::IkSettings ik;
      ik.seed = 3;
      const auto r = robot::solveIkGlobal(*model, g, problem.start * grasp.object_T_tool, robot::groupValues(g, tucked),
                                          ik, &tucked);
      if (!r.success()) continue;
      Eigen::VectorXd q = tucked;
      robot::setGroupValues(g, r.q, q);
      q[arms[static_cast<std::size_t>(right)].finger] = grasps.finger_open;
      if (!model->withinLimits(q) || !check.isValid(q)) continue;
      out.emplace_back(&grasp, r.q);
    }
    return out;
  }
  Eigen::VectorXd openHands(Eigen::VectorXd q) const {
    for (const auto& a : arms) q[a.finger] = grasps.finger_open;
    return q;
  }

  scene::Problem problem;
  std::shared_ptr<const robot::RobotModel> model;
  manipulation::GraspSet grasps;
  std::vector<robot::GripperArm> arms;
  Eigen::VectorXd start, tucked;
  std::unique_ptr<robot::RobotCollision> collision;
  std::unique_ptr<manipulation::HeldObject> object;
  std::unique_ptr<manipulation::DirectArmMotions> motions;
  std::unique_ptr<manipulation::TakeOverSteps> steps;
  int right = -1;
};

}  // namespace

// Held, the object rides with the tool (in the collision world too); resting, it stays where it
// was put whatever the robot does.
TEST_F(StepsTest, HeldObjectIsInTheHandOrWhereItWasLeft) {
  const auto& grasp = grasps.grasps.front();
  const std::vector<plan::Hold> hold{{"right_arm", grasp.name}};
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q = tucked;
    const auto& g = group(right);
    Eigen::VectorXd values = robot::groupValues(g, q);
    for (Eigen::Index i = 0; i < values.size(); ++i)
      values[i] += std::uniform_real_distribution<double>(-0.3, 0.3)(rng);
    robot::setGroupValues(g, values, q);
    object->place(hold, problem.start);
    collision->setPositions(q);
    const geometry::Pose expected = robot::tipPose(*model, g, q) * grasp.object_T_tool.inverse(Eigen::Isometry);
    EXPECT_TRUE(object->poseAt(q, hold).isApprox(expected, 1e-12));
    EXPECT_TRUE(object->pose().isApprox(expected, 1e-9)) << "the collision world carries it";
    EXPECT_EQ(object->holds().size(), 1u);
    const geometry::Pose left_at = expected;
    object->place({}, left_at);
    collision->setPositions(tucked);
    EXPECT_TRUE(object->pose().isApprox(left_at, 1e-12));
    EXPECT_TRUE(object->resting().isApprox(left_at, 1e-12));
    EXPECT_TRUE(object->poseAt(tucked, {}).isApprox(left_at, 1e-12));
    EXPECT_TRUE(object->holds().empty());
  }
}

// Tuck moves that arm alone to its tucked values, along a free motion; tucked already, it adds
// nothing. A transit to a state in collision fails, says why, and leaves the state as it was.
TEST_F(StepsTest, TuckAndTransitMoveOneArmOrSayWhyNot) {
  object->place({}, problem.start);
  Eigen::VectorXd q = openHands(model->withState("home", start));
  const Eigen::VectorXd before = q;
  const auto r = steps->tuck(right, q, {});
  ASSERT_TRUE(r.ok()) << manipulation::describe(r.failure);
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& s = r.segments.front();
  EXPECT_EQ(s.kind, plan::SegmentKind::Transit);
  EXPECT_EQ(s.arm, "right_arm");
  EXPECT_LT((s.waypoints.front().q - before).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((robot::groupValues(group(right), s.waypoints.back().q) - robot::groupValues(group(right), tucked))
                .cwiseAbs()
                .maxCoeff(),
            1e-9);
  EXPECT_LT((s.waypoints.back().q - q).cwiseAbs().maxCoeff(), 1e-12) << "the state advanced to its end";
  const auto& moved = group(right).variables;
  for (const auto& w : s.waypoints)
    for (Eigen::Index v = 0; v < q.size(); ++v) {
      if (std::find(moved.begin(), moved.end(), v) != moved.end()) continue;
      EXPECT_EQ(w.q[v], before[v]) << "variable " << v << " of another group moved";
    }
  expectFree(s);
  const Eigen::VectorXd there = q;
  const auto again = steps->tuck(right, q, {});
  EXPECT_TRUE(again.ok());
  EXPECT_TRUE(again.segments.empty());
  EXPECT_EQ(q, there);

  // A goal where the arm is inside the table or the card: found by random states.
  std::mt19937 rng(9);
  Eigen::VectorXd bad = q;
  robot::RobotCollision check(model, *problem.scene, problem.start);
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::VectorXd values = robot::groupValues(group(right), q);
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      const auto& v = model->variables()[static_cast<std::size_t>(group(right).variables[static_cast<std::size_t>(i)])];
      values[i] =
          std::uniform_real_distribution<double>(v.continuous ? -3.0 : v.lower, v.continuous ? 3.0 : v.upper)(rng);
    }
    robot::setGroupValues(group(right), values, bad);
    if (!check.isValid(bad)) break;
  }
  ASSERT_FALSE(check.isValid(bad));
  const auto failed = steps->transit(right, q, bad, {});
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.failure.action, manipulation::Action::Transit);
  EXPECT_EQ(failed.failure.cause, manipulation::Cause::NoMotion);
  EXPECT_EQ(failed.failure.arm, "right_arm");
  EXPECT_NE(failed.failure.detail.find("goal"), std::string::npos) << manipulation::describe(failed.failure);
  EXPECT_TRUE(failed.segments.empty());
  EXPECT_EQ(q, there) << "a failed step leaves the state";
}

// Open and close move that gripper's finger alone, to the grasp file's open value and the
// grasp's closed one; open already, open adds nothing.
TEST_F(StepsTest, OpenAndCloseMoveOneFinger) {
  object->place({}, problem.start);
  Eigen::VectorXd q = tucked;
  const auto finger = arms[static_cast<std::size_t>(right)].finger;
  q[finger] = grasps.finger_closed;
  const Eigen::VectorXd before = q;
  const auto opened = steps->open(right, q, {});
  ASSERT_TRUE(opened.ok()) << manipulation::describe(opened.failure);
  ASSERT_EQ(opened.segments.size(), 1u);
  const auto& s = opened.segments.front();
  EXPECT_EQ(s.kind, plan::SegmentKind::Release);
  ASSERT_EQ(s.waypoints.size(), 2u);
  EXPECT_EQ(s.waypoints.front().q, before);
  EXPECT_EQ(s.waypoints.back().q[finger], grasps.finger_open);
  Eigen::VectorXd expected = before;
  expected[finger] = grasps.finger_open;
  EXPECT_EQ(q, expected);
  expectFree(s);
  EXPECT_TRUE(steps->open(right, q, {}).segments.empty());
  const auto& grasp = grasps.grasps.front();
  const auto closed = steps->close(right, grasp, q, {});
  ASSERT_TRUE(closed.ok()) << manipulation::describe(closed.failure);
  ASSERT_EQ(closed.segments.size(), 1u);
  EXPECT_EQ(closed.segments.front().kind, plan::SegmentKind::Grasp);
  EXPECT_EQ(q[finger], grasps.closedFor(grasp));
}

// The approach ends at the grasp, coming straight along the tool's x axis from the pre-grasp
// distance (or half or a quarter of it), after a transit from where the arm was; the fingers
// close on the ring; released, the hand backs straight off and the ring stays where it is.
// An approach to an arm state in collision fails with the contact and leaves the state.
TEST_F(StepsTest, ApproachCloseReleaseRetreat) {
  const auto& g = group(right);
  object->place({}, problem.start);
  Eigen::VectorXd q = openHands(tucked);
  const Eigen::VectorXd before = q;
  // The first grasp in reach whose approach works; the others say why and leave the state.
  const manipulation::Grasp* grasp = nullptr;
  Eigen::VectorXd grasp_values;
  StepResult r;
  std::size_t tried = 0;
  for (const auto& [candidate, values] : reachableGrasps()) {
    ++tried;
    r = steps->approach(right, q, values, {});
    if (r.ok()) {
      grasp = candidate;
      grasp_values = values;
      break;
    }
    EXPECT_EQ(r.failure.arm, "right_arm");
    EXPECT_EQ(r.failure.action, manipulation::Action::Approach);
    EXPECT_TRUE(r.segments.empty());
    EXPECT_EQ(q, before) << candidate->name << ": " << manipulation::describe(r.failure);
  }
  ASSERT_NE(grasp, nullptr) << "no approach to any of " << tried << " grasps in reach of the right arm";
  ASSERT_EQ(r.segments.size(), 2u);
  EXPECT_EQ(r.segments[0].kind, plan::SegmentKind::Transit);
  EXPECT_EQ(r.segments[1].kind, plan::SegmentKind::Approach);
  EXPECT_LT((r.segments[0].waypoints.front().q - before).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((robot::groupValues(g, q) - grasp_values).cwiseAbs().maxCoeff(), 1e-12) << "it ends at the grasp";
  const geometry::Pose at = robot::tipPose(*model, g, q);
  const geometry::Pose from = robot::tipPose(*model, g, r.segments[1].waypoints.front().q);
  const Eigen::Vector3d back = at.inverse(Eigen::Isometry) * from.translation();
  const double d = -back.x();
  EXPECT_LT(back.tail<2>().norm(), 1e-4) << "straight along the tool's x axis";
  EXPECT_TRUE(std::abs(d - grasps.pre_grasp_distance) < 1e-4 || std::abs(d - grasps.pre_grasp_distance / 2) < 1e-4 ||
              std::abs(d - grasps.pre_grasp_distance / 4) < 1e-4)
      << d << " m back";
  EXPECT_LT(geometry::rotationAngle(at, from), 1e-3);
  for (const auto& s : r.segments) expectFree(s);

  const auto closed = steps->close(right, *grasp, q, {});
  ASSERT_TRUE(closed.ok()) << manipulation::describe(closed.failure);
  const std::vector<plan::Hold> hold{{"right_arm", grasp->name}};
  object->place(hold, problem.start);
  const geometry::Pose held = object->poseAt(q, hold);
  EXPECT_LT((held.translation() - problem.start.translation()).norm(), 1e-4)
      << "the grasp holds the ring where it rests";

  object->place({}, held);
  const auto released = steps->release(right, q, {});
  ASSERT_TRUE(released.ok()) << manipulation::describe(released.failure);
  const double opening = q[arms[static_cast<std::size_t>(right)].finger];
  EXPECT_NE(std::find(grasps.finger_openings.begin(), grasps.finger_openings.end(), opening),
            grasps.finger_openings.end());
  const geometry::Pose grasped_tool = robot::tipPose(*model, g, q);
  const auto retreated = steps->retreat(right, q, {});
  ASSERT_TRUE(retreated.ok()) << manipulation::describe(retreated.failure);
  ASSERT_EQ(retreated.segments.size(), 1u);
  EXPECT_EQ(retreated.segments.front().kind, plan::SegmentKind::Retreat);
  const Eigen::Vector3d away = grasped_tool.inverse(Eigen::Isometry) * robot::tipPose(*model, g, q).translation();
  EXPECT_LT(away.x(), -grasps.pre_grasp_distance / 4 + 1e-4);
  EXPECT_LT(away.tail<2>().norm(), 1e-4);
  for (const auto& w : retreated.segments.front().waypoints)
    EXPECT_TRUE(w.object.isApprox(held, 1e-12)) << "the ring stays";
  expectFree(retreated.segments.front());

  // The grasp state moved into the card: the open hand there touches it.
  Eigen::VectorXd inside = q;
  const Eigen::VectorXd kept = q;
  robot::RobotCollision check(model, *problem.scene, held);
  std::mt19937 rng(2);
  Eigen::VectorXd values = grasp_values;
  for (int trial = 0; trial < 2000; ++trial) {
    values = grasp_values;
    for (Eigen::Index i = 0; i < values.size(); ++i)
      values[i] += std::uniform_real_distribution<double>(-0.4, 0.4)(rng);
    robot::setGroupValues(g, values, inside);
    if (model->withinLimits(inside) && !check.isValid(inside)) break;
  }
  ASSERT_FALSE(check.isValid(inside));
  const auto failed = steps->approach(right, q, values, {});
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.failure.action, manipulation::Action::Approach);
  EXPECT_EQ(failed.failure.cause, manipulation::Cause::Collision);
  EXPECT_TRUE(!failed.failure.body.empty() && !failed.failure.other.empty());
  EXPECT_NE(manipulation::describe(failed.failure).find("the open hand at the grasp touches something"),
            std::string::npos)
      << manipulation::describe(failed.failure);
  EXPECT_EQ(q, kept);
}

// A segment of the arm that holds the object carries it: at every waypoint the object is where
// the tool and the grasp put it.
TEST_F(StepsTest, TheHoldingArmsSegmentCarriesTheObject) {
  const auto& grasp = grasps.grasps.front();
  const std::vector<plan::Hold> hold{{"right_arm", grasp.name}};
  object->place(hold, problem.start);
  const auto& g = group(right);
  Eigen::VectorXd q = tucked;
  std::vector<Eigen::VectorXd> path;
  for (int k = 0; k <= 4; ++k) {
    Eigen::VectorXd v = robot::groupValues(g, tucked);
    v[0] += 0.05 * k;
    path.push_back(v);
  }
  const auto s = steps->armSegment(plan::SegmentKind::Transfer, g, q, path, hold);
  ASSERT_EQ(s.waypoints.size(), path.size());
  for (const auto& w : s.waypoints)
    EXPECT_TRUE(
        w.object.isApprox(robot::tipPose(*model, g, w.q) * grasp.object_T_tool.inverse(Eigen::Isometry), 1e-12));
  EXPECT_EQ(robot::groupValues(g, q), path.back());
}
