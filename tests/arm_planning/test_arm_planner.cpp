// Arm planning around the card: paths are collision-free at a finer resolution, end where
// asked, and failures say why.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "tangle/arm_planning/RandomArmStates.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;
using namespace tangle::arm_planning;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

struct ArmPlanning : ::testing::Test {
  ArmPlanning() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
  std::shared_ptr<const robot::RobotModel> model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  std::shared_ptr<const scene::Scene> scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  robot::RobotCollision collision{model, *scene, scene->worldPose("hooked_a")};
  Eigen::VectorXd rest = model->withState("tucked", model->neutral());
  Eigen::Vector3d card = scene->referencePose().translation();
};

// Re-checks a path at 1 mm of arm travel with the collision layer directly.
bool pathIsFree(robot::RobotCollision& rc, const robot::Group& g, Eigen::VectorXd full,
                const std::vector<Eigen::VectorXd>& path) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const int steps = static_cast<int>(std::ceil((path[i] - path[i - 1]).cwiseAbs().sum() * 1.0 / 0.001)) + 1;
    for (int k = 0; k <= steps; ++k) {
      robot::setGroupValues(g, path[i - 1] + (path[i] - path[i - 1]) * (static_cast<double>(k) / steps), full);
      if (!rc.isValid(full)) return false;
    }
  }
  return true;
}

}  // namespace

TEST_F(ArmPlanning, PathsAroundTheCardAreCollisionFree) {
  ArmPlanner planner(collision, "right_arm", rest);
  const auto states = randomStatesNear(planner, *model, rest, card, 0.3, 12, 4);
  ASSERT_EQ(states.size(), 12u);
  int solved = 0;
  for (std::size_t i = 0; i + 1 < states.size(); i += 2) {
    const auto r = planner.plan(states[i], states[i + 1]);
    if (!r.success()) continue;
    ++solved;
    EXPECT_TRUE(r.path.front().isApprox(states[i]));
    EXPECT_TRUE(r.path.back().isApprox(states[i + 1]));
    EXPECT_TRUE(pathIsFree(collision, planner.group(), rest, r.path));
  }
  EXPECT_GE(solved, 5) << "of 6 random pairs";
}

TEST_F(ArmPlanning, InvalidStartSaysWhatCollides) {
  ArmPlanner planner(collision, "right_arm", rest);
  Eigen::VectorXd into_table = robot::groupValues(planner.group(), model->neutral());
  into_table[1] = 0.5;  // shoulder lift: straight out and down, through the table
  const auto ok = randomStatesNear(planner, *model, rest, card, 0.3, 1, 1);
  ASSERT_EQ(ok.size(), 1u);
  const auto r = planner.plan(into_table, ok[0]);
  EXPECT_EQ(r.status, ArmPlanStatus::InvalidStart);
  EXPECT_NE(r.reason.find("table"), std::string::npos) << r.reason;
}

TEST_F(ArmPlanning, StraightRetreatFollowsTheGripperAxis) {
  ArmPlanner planner(collision, "right_arm", rest);
  const auto states = randomStatesNear(planner, *model, rest, card + Eigen::Vector3d(-0.15, -0.15, 0.1), 0.1, 5, 2);
  ASSERT_FALSE(states.empty());
  int done = 0;
  for (const auto& q0 : states) {
    const auto r = planner.straight(q0, -0.05);
    if (!r.success()) continue;
    ++done;
    Eigen::VectorXd a = rest, b = rest;
    robot::setGroupValues(planner.group(), r.path.front(), a);
    robot::setGroupValues(planner.group(), r.path.back(), b);
    const auto ta = robot::tipPose(*model, planner.group(), a), tb = robot::tipPose(*model, planner.group(), b);
    EXPECT_LT((tb.translation() - (ta.translation() - 0.05 * ta.linear().col(0))).norm(), 1e-4);
    EXPECT_LT(Eigen::AngleAxisd(ta.linear() * tb.linear().transpose()).angle(), 1e-3);
    for (std::size_t i = 1; i < r.path.size(); ++i) EXPECT_LE((r.path[i] - r.path[i - 1]).cwiseAbs().maxCoeff(), 0.1);
  }
  EXPECT_GE(done, 1);
}
