// Where the robot stands: a robot put out of reach fails fast where it stands and, allowed to
// move (the placement search), plans from a place its arms reach, and the plan validates
// against the problem as asked; where the arms reach everything the search leaves it alone.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <nlohmann/json.hpp>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/RobotPlacement.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/validation/PlanValidator.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);  // the bundled problems

struct Setup {
  scene::Problem problem;
  std::shared_ptr<const robot::RobotModel> model;
  manipulation::GraspSet grasps;
  std::shared_ptr<const object_planning::Roadmap> roadmap;
};

Setup takeout() {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  Setup s;
  s.problem = scene::loadProblem(kSource / "problems/ring_card/takeout.yaml");
  s.model = robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  s.grasps = manipulation::loadGraspSet(s.problem.scene->object.grasps_file);
  s.roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(s.problem.scene->roadmap_file));
  return s;
}

// 45 cm back, 10 cm to the left and turned 20 deg: the arms no longer carry the ring off the card.
geometry::Pose farAway() {
  return geometry::makePose(Eigen::Vector3d(-0.45, 0.1, 0),
                            Eigen::Quaterniond(Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ())));
}

}  // namespace

TEST(RobotPlacement, ARobotOutOfReachIsMovedWhereItsArmsReachAndThePlanValidates) {
  auto s = takeout();
  s.problem.robot_pose = farAway();
  s.problem.time_limit = 600;  // the outcome is bounded by work, not time (a sanitizer build is 10x slower)
  manipulation::ManipulationSettings settings;
  settings.seed = 1;
  settings.search.time_limit = 600;
  const auto stays = manipulation::planManipulation(s.problem, s.model, s.grasps, s.roadmap, settings);
  ASSERT_FALSE(stays.success()) << "the robot reaches TakeOut from 45 cm back: the test needs a farther place";
  EXPECT_EQ(stays.status, manipulation::ManipulationStatus::NoGraspSequence)
      << stays.reason;  // answered, not timed out

  settings.placement.search = true;
  const auto moved = manipulation::planManipulation(s.problem, s.model, s.grasps, s.roadmap, settings);
  ASSERT_TRUE(moved.success()) << manipulation::toString(moved.status) << ": " << moved.reason;
  EXPECT_TRUE(moved.validation.valid());
  ASSERT_TRUE(moved.plan.robot_pose.has_value());
  const geometry::Pose shift = farAway().inverse(Eigen::Isometry) * *moved.plan.robot_pose;
  EXPECT_GT(shift.translation().norm(), 0.01) << "the robot did not move";
  EXPECT_NEAR(shift.translation().z(), 0.0, 1e-12) << "it stays on its floor";
  EXPECT_NEAR(shift.linear()(2, 2), 1.0, 1e-12) << "it is not tilted";
  EXPECT_LE(std::hypot(shift.translation().x(), shift.translation().y()),
            std::sqrt(2.0) * settings.placement.max_shift + 1e-9);
  EXPECT_NE(moved.plan.stats.placement.find("the robot stands"), std::string::npos) << moved.plan.stats.placement;
  // The torso: where the search put it, within its limits, the same all plan long.
  const int torso = s.model->variableIndex("torso_lift_joint");
  const double lift = moved.plan.segments.front().waypoints.front().q[torso];
  EXPECT_GE(lift, 0.0);
  EXPECT_LE(lift, 0.33);
  for (const auto& seg : moved.plan.segments)
    for (const auto& w : seg.waypoints) ASSERT_DOUBLE_EQ(w.q[torso], lift);
  // The validator checks it again from the file, against the problem as asked.
  const auto again =
      validation::validatePlan(plan::planFromJson(plan::toJson(moved.plan), "round trip"), s.problem, s.model);
  EXPECT_TRUE(again.valid()) << (again.violations.empty() ? "" : again.violations.front().message);
}

TEST(RobotPlacement, WhereTheArmsReachTheWholePathTheRobotStays) {
  const auto s = takeout();
  object_planning::RoadmapQuery query(s.roadmap, *s.problem.scene);
  const auto object = query.queryInWorld(s.problem);
  ASSERT_TRUE(object.success());
  const std::vector<geometry::Pose>& path = object.dense;
  manipulation::RobotPlacementSettings settings;
  settings.search = true;
  const auto r = manipulation::searchRobotPlacement(s.problem, *s.model, s.grasps, path, settings, 1);
  EXPECT_FALSE(r.moved()) << r.summary();
  EXPECT_EQ(r.evaluated, 1u);
  EXPECT_TRUE(r.asked.start_free);
  EXPECT_EQ(r.asked.reached, r.asked.samples);
  // Out of reach: the search scores others and finds one that reaches more.
  auto far = s.problem;
  far.robot_pose = farAway();
  const auto f = manipulation::searchRobotPlacement(far, *s.model, s.grasps, path, settings, 1);
  EXPECT_TRUE(f.moved()) << f.summary();
  EXPECT_GT(f.evaluated, 1u);
  EXPECT_GT(std::make_pair(f.chosen.reached, f.chosen.arm_reaches),
            std::make_pair(f.asked.reached, f.asked.arm_reaches))
      << f.summary();
  // Joints an arm moves are not the placement's to choose.
  settings.joints = {"r_elbow_flex_joint"};
  EXPECT_THROW((void)manipulation::placementJoints(*s.model, settings), std::invalid_argument);
  settings.joints = {"no_such_joint"};
  EXPECT_THROW((void)manipulation::placementJoints(*s.model, settings), std::invalid_argument);
  settings.joints = {};
  const auto joints = manipulation::placementJoints(*s.model, settings);
  ASSERT_EQ(joints.size(), 1u);
  EXPECT_EQ(s.model->variables()[static_cast<std::size_t>(joints.front())].name, "torso_lift_joint");
}

// Where the best-scored placement puts the robot, level 2 can still dead-end between the
// sampled states (robot 45 cm back, ChangeHole, seed 2: at state 5): the robot moves to the next
// best placement and the plan made there validates. Work-bounded: the same on a slow machine.
TEST(RobotPlacement, ADeadEndMovesTheRobotToTheNextBestPlacement) {
  auto s = takeout();
  s.problem = scene::loadProblem(kSource / "problems/ring_card/change_hole.yaml",
                                 kSource / "problems/ring_card/robot_elsewhere/robot_back_45.yaml");
  s.problem.time_limit = 600;  // the plan ends in work, not time (a sanitizer build is 10x slower)
  manipulation::ManipulationSettings settings;
  settings.seed = 2;
  settings.search.time_limit = 600;
  settings.placement.search = true;
  const auto r = manipulation::planManipulation(s.problem, s.model, s.grasps, s.roadmap, settings);
  ASSERT_TRUE(r.success()) << manipulation::toString(r.status) << ": " << r.reason;
  EXPECT_TRUE(r.validation.valid());
  EXPECT_NE(r.plan.stats.placement.find("dead-ended there, so it stands at placement "), std::string::npos)
      << r.plan.stats.placement;
  // The first placement was where level 2 dead-ended (with fallbacks = 0 it ends there: the
  // reason names the stretch).
  EXPECT_NE(r.plan.stats.placement.find("the robot stands"), std::string::npos);
}
