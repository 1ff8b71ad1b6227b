// planManipulation's stages one at a time (detail::PlanningRun): the object path sources, the
// grasp selection and generation, and the plan's assembly, timing and validation, each on
// TakeOut with seed 1, each checked for what it promises.
#include <gtest/gtest.h>

#include <set>

#include "../BundledData.h"
#include "tangle/manipulation/detail/PlanningRun.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

struct Stages : ::testing::Test {
  scene::Problem problem = scene::loadProblem(test::kRingCard / "takeout.yaml");
  std::shared_ptr<const robot::RobotModel> model = test::bundledRobot();
  manipulation::GraspSet grasps = manipulation::loadGraspSetFor(*problem.scene);
  std::shared_ptr<const object_planning::Roadmap> roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings = [] {
    manipulation::ManipulationSettings s;
    s.seed = 1;
    s.threads = 1;
    return s;
  }();
  manipulation::ProgressFn progress;

  std::unique_ptr<manipulation::detail::PlanningRun> run() {
    return std::make_unique<manipulation::detail::PlanningRun>(problem, model, grasps, roadmap, settings, progress);
  }
  // A level-1 answer (roadmap frame) in world poses.
  std::vector<geometry::Pose> world(const std::vector<geometry::Pose>& in_frame) const {
    std::vector<geometry::Pose> out;
    for (const auto& p : in_frame) out.push_back(problem.scene->referencePose() * p);
    return out;
  }
  static bool near(const geometry::Pose& a, const geometry::Pose& b) {
    return (a.translation() - b.translation()).norm() < 1e-6 && geometry::rotationAngle(a, b) < 1e-6;
  }
};

}  // namespace

TEST_F(Stages, TheStoredRoadmapGivesAFreePathFromStartToGoal) {
  auto r = run();
  ASSERT_FALSE(r->fitGrasps());
  const auto path = r->firstObjectPath();
  ASSERT_TRUE(path.query.success()) << path.query.reason;
  const auto dense = world(path.query.dense);
  ASSERT_GE(dense.size(), 2u);
  EXPECT_TRUE(near(dense.front(), problem.start));
  EXPECT_TRUE(near(dense.back(), problem.goal));
  EXPECT_TRUE(object_planning::checkObjectPath(*problem.scene, world(path.query.waypoints)).valid);
}

// A given path blocked halfway (one state moved into the card's post) is kept up to a few
// states before the block and level 1 plans on from there: the result is free, begins with the
// given path's lead-in and ends at the goal.
TEST_F(Stages, ABlockedGivenPathIsKeptUpToTheBlockAndPlannedOnFromThere) {
  std::vector<geometry::Pose> given;
  {
    auto r = run();
    ASSERT_FALSE(r->fitGrasps());
    given = world(r->firstObjectPath().query.dense);
  }
  ASSERT_GE(given.size(), 100u);
  const std::size_t block = given.size() / 2;
  given[block].translation() = problem.scene->findObstacle("card")->pose.translation();
  ASSERT_FALSE(object_planning::checkObjectPath(*problem.scene, given).valid);
  settings.first_object_path = given;
  auto r = run();
  ASSERT_FALSE(r->fitGrasps());
  const auto path = r->firstObjectPath();
  ASSERT_TRUE(path.query.success()) << path.query.reason;
  const auto dense = world(path.query.dense);
  EXPECT_TRUE(near(dense.back(), problem.goal));
  EXPECT_TRUE(object_planning::checkObjectPath(*problem.scene, dense).valid);  // what level 2 follows
  std::size_t kept = 0;
  while (kept < dense.size() && kept < block && near(dense[kept], given[kept])) ++kept;
  EXPECT_GE(kept, 2u) << "the free lead-in of the given path is kept";
  EXPECT_LT(kept, block) << "the blocked state is not";
}

// Level 1 asked again around a stretch of the path searched: another free path between the
// same ends, or nothing where the roadmap has no other (then the stage says so). Over the four
// paper problems at least one has another.
TEST_F(Stages, ADetourIsAnotherFreePathBetweenTheSameEnds) {
  std::size_t detours = 0;
  for (const char* name : {"takeout", "flip_reinsert", "change_hole", "center_hook"}) {
    SCOPED_TRACE(name);
    problem = scene::loadProblem(test::kRingCard / (std::string(name) + ".yaml"));
    auto r = run();
    ASSERT_FALSE(r->fitGrasps());
    const auto first = r->firstObjectPath();
    ASSERT_TRUE(first.query.success());
    (void)r->searchOn(first);  // the path searched: the one a detour must differ from
    const auto detour = r->detour(first.query.dense.size() / 2);
    if (!detour) continue;
    ++detours;
    ASSERT_TRUE(detour->query.success()) << detour->query.reason;
    const bool same =
        detour->query.waypoints.size() == first.query.waypoints.size() &&
        std::equal(detour->query.waypoints.begin(), detour->query.waypoints.end(), first.query.waypoints.begin(),
                   [](const auto& a, const auto& b) { return near(a, b); });
    EXPECT_FALSE(same) << "the detour is the first path again";
    const auto dense = world(detour->query.dense);
    EXPECT_TRUE(near(dense.front(), problem.start));
    EXPECT_TRUE(near(dense.back(), problem.goal));
    EXPECT_TRUE(object_planning::checkObjectPath(*problem.scene, world(detour->query.waypoints)).valid);
  }
  EXPECT_GE(detours, 1u);
}

// Grasps whose closed hand presses deeper than the validator allows are left out; when none is
// left the stage says so (bad input), naming the robot.
TEST_F(Stages, GraspsThatCloseTooFarStopAtTheObjectAndThoseThatCannotAreLeftOut) {
  EXPECT_FALSE(run()->fitGrasps());
  // Fingers told to close fully: they stop where the pads press the 5 mm wire, as a real
  // gripper's do, and the plan made with them (written into it by their new names) validates.
  for (auto& g : grasps.grasps) g.finger_closed = 0.0;
  {
    auto r = run();
    ASSERT_FALSE(r->fitGrasps());
    ASSERT_FALSE(r->badStart());
    const auto path = r->firstObjectPath();
    ASSERT_TRUE(path.query.success());
    ASSERT_TRUE(r->searchOn(path));
    const auto result = r->complete();
    ASSERT_TRUE(result.success()) << result.reason;
    EXPECT_TRUE(result.validation.valid())
        << (result.validation.violations.empty() ? "" : result.validation.violations.front().message);
    ASSERT_FALSE(result.plan.grasps.empty());
    for (const auto& g : result.plan.grasps) {
      EXPECT_TRUE(g.name.ends_with("_stopped")) << g.name;
      EXPECT_GT(g.finger_closed, 0.0005) << g.name;  // about half the wire less the squeeze
    }
  }
  // Tools pushed 10 cm further along their approach: the palm is in the wire whatever the
  // fingers do, so no grasp is left, and that is bad input.
  for (auto& g : grasps.grasps) g.object_T_tool = g.object_T_tool * Eigen::Translation3d(0.10, 0.0, 0.0);
  const auto bad = run()->fitGrasps();
  ASSERT_TRUE(bad.has_value());
  EXPECT_NE(bad->find("no given grasp fits the hand of robot"), std::string::npos) << *bad;
}

// Generated grasps join the set when asked for, and not when the settings turn them off.
TEST_F(Stages, GeneratedGraspsJoinTheSetOnlyWhenAskedFor) {
  settings.more_grasps = 4;
  auto r = run();
  ASSERT_FALSE(r->fitGrasps());
  EXPECT_TRUE(r->addGeneratedGrasps());
  r.reset();  // a run holds OMPL's seed (omplSeedMutex) while it lives: one at a time
  settings.more_grasps = 0;
  auto off = run();
  ASSERT_FALSE(off->fitGrasps());
  EXPECT_FALSE(off->addGeneratedGrasps());
}

// The chain found is assembled into a plan that starts and ends where the problem says, is timed
// (times never go back) and passes the validator.
TEST_F(Stages, TheChainFoundIsAssembledTimedAndValidated) {
  auto r = run();
  ASSERT_FALSE(r->badStart());
  ASSERT_FALSE(r->fitGrasps());
  const auto path = r->firstObjectPath();
  ASSERT_TRUE(path.query.success());
  ASSERT_TRUE(r->searchOn(path));
  const auto result = r->complete();
  ASSERT_TRUE(result.success()) << result.reason;
  EXPECT_TRUE(result.validation.valid());
  const auto& segments = result.plan.segments;
  ASSERT_FALSE(segments.empty());
  // Where the object is comes from the holding arm's kinematics: within the validator's tolerances.
  auto within = [&](const geometry::Pose& a, const geometry::Pose& b) {
    return (a.translation() - b.translation()).norm() <= settings.validation.position_tolerance &&
           geometry::rotationAngle(a, b) <= settings.validation.angle_tolerance;
  };
  EXPECT_TRUE(within(segments.front().waypoints.front().object, problem.start));
  EXPECT_TRUE(within(segments.back().waypoints.back().object, problem.goal));
  double t = -1.0;
  for (const auto& s : segments)
    for (const auto& w : s.waypoints) {
      EXPECT_GE(w.time, t);
      t = w.time;
    }
  EXPECT_GT(result.plan.stats.validation_time_s, 0.0);
}

// The take-over composer on the real robot, along the chain the grasp search finds on TakeOut
// (which hands the ring over): the segments it composes join without a jump, the object is held
// by someone from the first grasp on (never dropped), and at each handover the new hand closes
// before the old one opens.
TEST_F(Stages, TheComposedHandoversJoinUpAndNeverDropTheObject) {
  std::vector<geometry::Pose> path;
  {
    auto r = run();
    ASSERT_FALSE(r->fitGrasps());
    path = world(r->firstObjectPath().query.dense);
  }
  plan::PlanStats stats;
  manipulation::detail::HandoverSpace space(model, problem, grasps, path, settings, {}, stats);
  const auto found = manipulation::searchGrasps(space, settings.search);
  ASSERT_EQ(found.status, manipulation::SearchStatus::Success) << found.reason;
  ASSERT_GE(found.chain.size(), 3u) << "TakeOut needs a handover";
  const auto segments = space.assemble(found.chain);
  ASSERT_FALSE(segments.empty());
  bool taken = false, let_go = false;  // the first grasp closed; the last hand opened at the goal
  std::set<std::string> holding;       // the arms whose hands are closed on the object
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const auto& s = segments[i];
    ASSERT_FALSE(s.waypoints.empty());
    if (i > 0) {
      const auto& prev = segments[i - 1].waypoints.back();
      EXPECT_LE((prev.q - s.waypoints.front().q).cwiseAbs().maxCoeff(), 1e-9) << "a jump before segment " << i;
    }
    if (s.kind == plan::SegmentKind::Release && holding.count(s.arm)) {
      holding.erase(s.arm);
      if (holding.empty()) {  // the last hand opens: only at the goal, once
        EXPECT_FALSE(let_go) << "segment " << i;
        let_go = true;
        const auto& at = s.waypoints.front().object;
        EXPECT_LE((at.translation() - problem.goal.translation()).norm(), settings.validation.position_tolerance)
            << "segment " << i << ": the last hand opens away from the goal";
      }
    }
    if (taken && !let_go) {
      EXPECT_FALSE(s.held_by.empty()) << "segment " << i << " (" << plan::toString(s.kind) << ") drops the object";
    }
    if (s.kind == plan::SegmentKind::Grasp) {  // held from the end of its closing on
      taken = true;
      holding.insert(s.arm);
    }
  }
  EXPECT_TRUE(let_go);
  EXPECT_TRUE(taken);
}
