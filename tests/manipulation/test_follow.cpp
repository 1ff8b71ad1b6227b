// Following: every followed state holds the object where the grasp says, within limits,
// collision-free, without joint jumps; a stop says why.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "tangle/manipulation/Follow.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

TEST(Follow, FollowedStatesHoldTheObjectWithoutJumpsOrContacts) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::filesystem::path dir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";
  const auto problem = scene::loadProblem(dir / "takeout.yaml");
  auto roadmap = std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  object_planning::RoadmapQuery query(roadmap, *problem.scene);
  const geometry::Pose frame = query.fullSpace().frame();
  const auto object = query.query(frame.inverse(Eigen::Isometry) * problem.start, frame.inverse(Eigen::Isometry) * problem.goal);
  ASSERT_TRUE(object.success());
  std::vector<geometry::Pose> path;
  for (const auto& p : object.dense) path.push_back(frame * p);

  const auto model = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                             std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf");
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  Eigen::VectorXd rest = model->withState("tucked", model->withState("home", model->neutral()));  // home sets the torso
  rest[model->variableIndex("l_gripper_l_finger_joint")] = grasps.finger_closed;
  const auto& arm = model->group("left_arm");
  manipulation::FollowSettings settings;
  std::size_t best = 0;
  for (const auto& g : grasps.grasps) {
    robot::RobotCollision rc(model, *problem.scene, path[0]);
    const auto f = manipulation::followPath(rc, "left_arm", {"l_gripper_l_finger_link", "l_gripper_r_finger_link", "l_wrist_roll_link"},
                                            g, path, 0, rest, robot::groupValues(arm, model->withState("home", model->neutral())), settings);
    best = std::max(best, f.followed);
    EXPECT_EQ(f.arm.size(), f.followed);
    EXPECT_FALSE(f.reason.empty()) << g.name;
    if (!f.complete) {
      EXPECT_NE(f.reason.find("state"), std::string::npos) << g.name << ": " << f.reason;
    }
    robot::RobotCollision check(model, *problem.scene, path[0]);
    check.attachObject("l_gripper_tool_frame", g.object_T_tool.inverse(Eigen::Isometry),
                       {"l_gripper_l_finger_link", "l_gripper_r_finger_link", "l_wrist_roll_link"});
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
