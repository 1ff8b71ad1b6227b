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

// A bundled problem planned for the settings' seed, and the same problem with the sphere the
// replanning benchmark puts ahead of that plan at half time.
struct ObstacleAhead {
  scene::Problem problem, in_changed;
  std::shared_ptr<const robot::RobotModel> model;
  manipulation::GraspSet grasps;
  std::shared_ptr<const object_planning::Roadmap> roadmap;
  manipulation::ManipulationResult first;
  double at = 0.0;
  bool placed = false;
};
ObstacleAhead obstacleAhead(const std::filesystem::path& file, const manipulation::ManipulationSettings& settings) {
  ObstacleAhead o;
  o.problem = scene::loadProblem(file);
  const auto files = scene::robotFor(o.problem);
  o.model = robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
  o.grasps = manipulation::loadGraspSetFor(*o.problem.scene);
  o.roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(o.problem.scene->roadmap_file));
  o.first = manipulation::planManipulation(o.problem, o.model, o.grasps, o.roadmap, settings);
  if (!o.first.success()) return o;
  o.at = 0.5 * o.first.plan.duration();
  const auto changed = manipulation::sceneWithObstacleAhead(o.first.plan, o.at, o.problem, o.model);
  o.in_changed = o.problem;
  if ((o.placed = changed.has_value())) o.in_changed.scene = *changed;
  return o;
}
}  // namespace

TEST(Replan, AnObstacleAheadAtHalfTimeIsPlannedAroundFromWhereTheRobotIs) {
  manipulation::ManipulationSettings settings;
  settings.seed = 2;
  const auto o = obstacleAhead(kSource / "problems/ring_card/takeout.yaml", settings);
  ASSERT_TRUE(o.first.success()) << o.first.reason;
  ASSERT_TRUE(o.placed);
  const auto& first = o.first;
  const auto& in_changed = o.in_changed;
  const auto& model = o.model;
  const double at = o.at;
  // The old plan runs into it, after `at` only.
  const auto old = validation::validatePlan(first.plan, in_changed, model);
  ASSERT_FALSE(old.valid());
  for (const auto& v : old.violations) EXPECT_GT(v.time, at) << v.kind << ": " << v.message;

  const auto r = manipulation::replanFrom(first.plan, at, in_changed, model, o.grasps, o.roadmap, settings);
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
  EXPECT_NEAR(r.stitched.duration(), r.stitched.segments[r.cut_segment].waypoints.back().time + r.rest.duration(),
              1e-9);
  EXPECT_EQ(r.stitched.segments[r.cut_segment].waypoints.back().qd.norm(), 0.0);

  // Bad input: a time past the plan's end, or before its start.
  EXPECT_EQ(manipulation::replanFrom(first.plan, first.plan.duration() + 1.0, in_changed, model, o.grasps, o.roadmap,
                                     settings)
                .status,
            manipulation::ManipulationStatus::BadInput);
  EXPECT_EQ(manipulation::replanFrom(first.plan, -1.0, in_changed, model, o.grasps, o.roadmap, settings).status,
            manipulation::ManipulationStatus::BadInput);
}

// The hold a replan starts in was not chosen: where that hand can carry the object only a little
// way and no later state hands it over, the other arm takes it right where the rest starts
// (PutOn seed 3, the sphere where the bench puts it: before, every grasp sequence dead-ended).
TEST(Replan, TheOtherArmMayTakeTheObjectWhereTheRestStarts) {
  manipulation::ManipulationSettings settings;
  settings.seed = 3;
  settings.search.time_limit = 600;  // what is planned, not how fast (sanitizers)
  auto o = obstacleAhead(kSource / "problems/keychain/put_on.yaml", settings);
  ASSERT_TRUE(o.first.success()) << o.first.reason;
  ASSERT_TRUE(o.placed);
  o.in_changed.time_limit = 600;
  const auto r = manipulation::replanFrom(o.first.plan, o.at, o.in_changed, o.model, o.grasps, o.roadmap, settings);
  ASSERT_TRUE(r.success()) << manipulation::toString(r.status) << ": " << r.reason;
  ASSERT_TRUE(r.hold.has_value());
  const auto& sequence = r.rest.stats.grasp_sequence;
  ASSERT_GE(sequence.size(), 2u);
  EXPECT_EQ(sequence[0].substr(0, sequence[0].find(':')), r.hold->arm) << sequence[0];
  EXPECT_NE(sequence[1].substr(0, sequence[1].find(':')), r.hold->arm) << sequence[1];
  EXPECT_EQ(sequence[1].substr(sequence[1].rfind('@')), "@0") << sequence[1];
  EXPECT_TRUE(r.validation.valid());
}
