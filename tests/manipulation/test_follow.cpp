// Following: every followed state holds the object where the grasp says, within limits,
// collision-free, without joint jumps; a stop says why.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "tangle/manipulation/Follow.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

// TakeOut's object path (world poses), the left arm's rest with its fingers closed.
struct FollowTest : ::testing::Test {
  void SetUp() override {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    const std::filesystem::path dir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";
    problem = scene::loadProblem(dir / "takeout.yaml");
    auto roadmap =
        std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
    object_planning::RoadmapQuery query(roadmap, *problem.scene);
    const auto object = query.queryInWorld({problem.start, problem.goal});
    ASSERT_TRUE(object.success());
    path = object.dense;
    model = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                    std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
    grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
    rest = model->withState("tucked", model->withState("home", model->neutral()));  // home sets the torso
    rest[model->variableIndex("l_gripper_l_finger_joint")] = grasps.finger_closed;
  }
  scene::Problem problem;
  std::vector<geometry::Pose> path;
  std::shared_ptr<const robot::RobotModel> model;
  manipulation::GraspSet grasps;
  Eigen::VectorXd rest;
  const std::vector<std::string> gripper{"l_gripper_l_finger_link", "l_gripper_r_finger_link", "l_wrist_roll_link"};
};

}  // namespace

TEST_F(FollowTest, FollowedStatesHoldTheObjectWithoutJumpsOrContacts) {
  const auto& arm = model->group("left_arm");
  manipulation::FollowSettings settings;
  std::size_t best = 0;
  for (const auto& g : grasps.grasps) {
    robot::RobotCollision rc(model, *problem.scene, path[0]);
    const auto f =
        manipulation::followPath(rc, "left_arm", gripper, g, path, 0, rest,
                                 robot::groupValues(arm, model->withState("home", model->neutral())), settings);
    best = std::max(best, f.followed);
    EXPECT_EQ(f.arm.size(), f.followed);
    // Why it stopped, as data: the state it stopped at (the next one), what was being done.
    EXPECT_EQ(f.failure.has_value(), !f.complete) << g.name;
    if (f.failure) {
      EXPECT_EQ(f.failure->action, manipulation::Action::Follow) << g.name;
      EXPECT_EQ(f.failure->state, f.followed) << g.name << ": " << manipulation::describe(*f.failure);
      EXPECT_EQ(f.failure->cause == manipulation::Cause::Collision, f.stop == manipulation::FollowStop::Collision);
      if (f.failure->cause == manipulation::Cause::Collision) {
        EXPECT_TRUE(!f.failure->body.empty() && !f.failure->other.empty()) << g.name;
      }
    }
    robot::RobotCollision check(model, *problem.scene, path[0]);
    check.attachObject("l_gripper_tool_frame", g.object_T_tool.inverse(Eigen::Isometry), gripper);
    for (std::size_t k = 0; k < f.arm.size(); ++k) {
      Eigen::VectorXd full = rest;
      robot::setGroupValues(arm, f.arm[k], full);
      EXPECT_TRUE(model->withinLimits(full));
      const geometry::Pose held = robot::tipPose(*model, arm, full) * g.object_T_tool.inverse(Eigen::Isometry);
      EXPECT_LT((held.translation() - path[k].translation()).norm(), 1e-4) << g.name << " state " << k;
      EXPECT_LT(geometry::rotationAngle(held, path[k]), 1e-3) << g.name << " state " << k;
      check.setPositions(full);
      EXPECT_FALSE(check.firstContact().has_value()) << g.name << " state " << k;
      if (k > 0) {
        EXPECT_LE((f.arm[k] - f.arm[k - 1]).cwiseAbs().maxCoeff(), settings.max_joint_jump + 1e-12);
      }
    }
  }
  EXPECT_GE(best, 5u) << "no grasp follows the start of TakeOut's path";
}

// A stop said to hold on every IK branch (the gripper or the ring touching what the arm does
// not move, at the state it stopped) does: following the same grasp from other IK branches
// (random seeds) never gets farther. The planner stops trying branches there.
TEST_F(FollowTest, AStopOnEveryBranchIsNotPassedFromAnotherBranch) {
  const auto& arm = model->group("left_arm");
  std::mt19937 rng(11);
  std::size_t stops = 0, branches = 0;
  for (const auto& g : grasps.grasps) {
    for (std::size_t from : {std::size_t{0}, path.size() / 3}) {
      robot::RobotCollision rc(model, *problem.scene, path[0]);
      const auto f =
          manipulation::followPath(rc, "left_arm", gripper, g, path, from, rest, robot::groupValues(arm, rest));
      if (!f.every_branch) continue;
      EXPECT_EQ(f.stop, manipulation::FollowStop::Collision) << g.name;
      ++stops;
      for (int attempt = 0; attempt < 4; ++attempt) {
        Eigen::VectorXd seed(static_cast<Eigen::Index>(arm.variables.size()));
        for (Eigen::Index i = 0; i < seed.size(); ++i) {
          const auto& v = model->variables()[static_cast<std::size_t>(arm.variables[static_cast<std::size_t>(i)])];
          seed[i] = std::uniform_real_distribution<double>(v.continuous ? -M_PI : v.lower,
                                                           v.continuous ? M_PI : v.upper)(rng);
        }
        const auto other = manipulation::followPath(rc, "left_arm", gripper, g, path, from, rest, seed);
        ++branches;
        EXPECT_LE(other.followed, f.followed)
            << g.name << " from state " << from << " (" << (f.failure ? manipulation::describe(*f.failure) : "complete")
            << "; the other: " << (other.failure ? manipulation::describe(*other.failure) : "complete") << ")";
      }
    }
  }
  EXPECT_GE(stops, 5u) << "too few stops on every branch among TakeOut's grasps";
  EXPECT_GE(branches, 20u);
}
