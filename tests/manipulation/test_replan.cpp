// Replanning from a reached state: TakeOut planned, an obstacle appears ahead of the ring at half
// time (the old plan then touches it, after that time only), the rest planned from the state
// reached there, the object held as it is; the stitched plan passes the validator in the changed
// scene; a time outside the plan is refused.
#include <gtest/gtest.h>

#include "tangle/manipulation/Replan.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {
const std::filesystem::path kSource = std::filesystem::path(TANGLE_SOURCE_DIR);
}

TEST(Replan, AnObstacleAheadAtHalfTimeIsPlannedAroundFromWhereTheRobotIs) {
  const auto problem = scene::loadProblem(kSource / "problems/ring_card/takeout.yaml");
  const auto model = robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf",
                                             kSource / "robots/pr2_dual_arm.joint_limits.yaml");
  const auto grasps = manipulation::loadGraspSetFor(*problem.scene);
  auto roadmap = std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  settings.seed = 2;
  const auto first = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
  ASSERT_TRUE(first.success()) << first.reason;
  const double at = 0.5 * first.plan.duration();
  const auto changed = manipulation::sceneWithObstacleAhead(first.plan, at, problem, model);
  ASSERT_TRUE(changed.has_value());
  scene::Problem in_changed = problem;
  in_changed.scene = *changed;
  // The old plan runs into it, after `at` only.
  const auto old = validation::validatePlan(first.plan, in_changed, model);
  ASSERT_FALSE(old.valid());
  for (const auto& v : old.violations) EXPECT_GT(v.time, at) << v.kind << ": " << v.message;

  const auto r = manipulation::replanFrom(first.plan, at, in_changed, model, grasps, roadmap, settings);
  ASSERT_TRUE(r.success()) << manipulation::toString(r.status) << ": " << r.reason;
  EXPECT_FALSE(r.cut_time > at + 1e-9);  // plan time: the cut is at or before the time asked
  EXPECT_TRUE(r.validation.valid());
  // The rest starts exactly where the robot and the object were at the cut.
  const plan::Waypoint* cut = nullptr;
  for (const auto& s : first.plan.segments)
    for (const auto& w : s.waypoints)
      if (std::abs(w.time - r.cut_time) < 1e-12 && cut == nullptr) cut = &w;
  ASSERT_NE(cut, nullptr);
  const auto& start = r.rest.segments.front().waypoints.front();
  EXPECT_LT((start.q - cut->q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(start.object.isApprox(cut->object, 1e-12));
  EXPECT_NEAR(start.time, 0.0, 1e-12);
  if (r.hold) {
    EXPECT_EQ(r.rest.segments.front().held_by.front().arm, r.hold->arm);
  }
  // The stitched plan: the old one up to the cut, stopping there, then the rest; and it is
  // valid where the old one was not.
  EXPECT_TRUE(validation::validatePlan(r.stitched, in_changed, model).valid());
  EXPECT_NEAR(r.stitched.duration(), r.stitched.segments[r.cut_segment].waypoints.back().time + r.rest.duration(), 1e-9);
  EXPECT_EQ(r.stitched.segments[r.cut_segment].waypoints.back().qd.norm(), 0.0);

  // Bad input: a time past the plan's end, or before its start.
  EXPECT_EQ(manipulation::replanFrom(first.plan, first.plan.duration() + 1.0, in_changed, model, grasps, roadmap, settings).status,
            manipulation::ManipulationStatus::BadInput);
  EXPECT_EQ(manipulation::replanFrom(first.plan, -1.0, in_changed, model, grasps, roadmap, settings).status, manipulation::ManipulationStatus::BadInput);
}

// The hold a replan starts in was not chosen: where that hand can carry the object only a little
// way and no later state hands it over, the other arm takes it right where the rest starts
// (PutOn seed 3, the sphere where the bench puts it: before, every grasp sequence dead-ended).
TEST(Replan, TheOtherArmMayTakeTheObjectWhereTheRestStarts) {
  const auto problem = scene::loadProblem(kSource / "problems/keychain/put_on.yaml");
  const auto files = scene::robotFor(problem);
  const auto model = robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
  const auto grasps = manipulation::loadGraspSetFor(*problem.scene);
  auto roadmap = std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  settings.seed = 3;
  settings.search.time_limit = 600;  // what is planned, not how fast (sanitizers)
  const auto first = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
  ASSERT_TRUE(first.success()) << first.reason;
  const double at = 0.5 * first.plan.duration();
  const auto changed = manipulation::sceneWithObstacleAhead(first.plan, at, problem, model);
  ASSERT_TRUE(changed.has_value());
  scene::Problem in_changed = problem;
  in_changed.scene = *changed;
  in_changed.time_limit = 600;
  const auto r = manipulation::replanFrom(first.plan, at, in_changed, model, grasps, roadmap, settings);
  ASSERT_TRUE(r.success()) << manipulation::toString(r.status) << ": " << r.reason;
  ASSERT_TRUE(r.hold.has_value());
  const auto& sequence = r.rest.stats.grasp_sequence;
  ASSERT_GE(sequence.size(), 2u);
  EXPECT_EQ(sequence[0].substr(0, sequence[0].find(':')), r.hold->arm) << sequence[0];
  EXPECT_NE(sequence[1].substr(0, sequence[1].find(':')), r.hold->arm) << sequence[1];
  EXPECT_EQ(sequence[1].substr(sequence[1].rfind('@')), "@0") << sequence[1];
  EXPECT_TRUE(r.validation.valid());
}
