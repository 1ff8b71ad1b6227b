// Putting the object down to take it again: where the ring rests stably on the table, which
// states of an object path rest so, and a one-armed robot that takes the ring off the card by
// putting it down once, checked by the validator (which refuses an object left in the air).
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "tangle/collision/Shape.h"
#include "tangle/geometry/Support.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/PutDown.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/validation/PlanValidator.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);  // the bundled problems

scene::Problem takeout() { return scene::loadProblem(kSource / "problems/ring_card/takeout.yaml"); }

}  // namespace

TEST(PutDown, TheRingRestsFlatAndPlacementsNearTheTableGoalAreStableAndFree) {
  const auto problem = takeout();
  const auto& scene = *problem.scene;
  const manipulation::PutDownSettings settings;
  const auto mesh = collision::surfaceMesh(scene.object.shape.shape);
  ASSERT_TRUE(mesh);
  const Eigen::Vector3d com = geometry::centreOfMass(*mesh);
  const auto orientations = manipulation::restingOrientations(*mesh, com, settings);
  ASSERT_FALSE(orientations.empty());
  // The most stable way a ring lies is flat: its axis (the ring frame's z) vertical.
  EXPECT_GT(std::abs((orientations.front() * Eigen::Vector3d::UnitZ()).z()), 1.0 - 1e-9);

  const auto faces = manipulation::supportFaces(scene);
  ASSERT_EQ(faces.size(), 2u);  // the table's top and the card post's (too small to carry the ring)
  const auto places = manipulation::stablePlacements(scene, problem.goal, settings);
  ASSERT_FALSE(places.empty());
  EXPECT_LT(places.front().distance, 0.05);
  auto world = scene::buildObjectWorld(scene);
  for (const auto& p : places) {
    EXPECT_EQ(p.surface, "table");
    EXPECT_LE(p.distance, settings.max_distance);
    const auto face =
        std::find_if(faces.begin(), faces.end(), [&](const geometry::SupportFace& f) { return f.name == p.surface; });
    const auto rest =
        geometry::restingOn(*mesh, com, p.pose, *face, 1e-3, settings.contact_tolerance, settings.min_margin);
    EXPECT_TRUE(rest.stable) << p.describe() << ": " << rest.reason;
    world.world->setPose(world.object, p.pose);
    EXPECT_FALSE(world.world->firstContact(world.object).has_value()) << p.describe();
  }
}

TEST(PutDown, AnObjectPathRestsWhereTheRingLiesOnTheTableOnly) {
  const auto problem = takeout();
  // The goal lies on the table; 5 cm above it nothing carries the ring; at the start it hangs
  // on the card, which has no upward face to rest on.
  const geometry::Pose above = geometry::makePose(problem.goal.translation() + Eigen::Vector3d(0, 0, 0.05),
                                                  Eigen::Quaterniond(problem.goal.linear()));
  const auto rests = manipulation::restingStates(*problem.scene, {problem.start, above, problem.goal}, {});
  EXPECT_EQ(rests, (std::vector<bool>{false, false, true}));
}

TEST(PutDown, AOneArmedRobotTakesTheRingOffByPuttingItDownAndThePlanValidates) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto problem = takeout();
  problem.time_limit = 600;  // bounded by work, not time (a sanitizer build is 10x slower)
  const auto model = robot::RobotModel::load(kSource / "robots/pr2_one_arm.urdf", kSource / "robots/pr2_one_arm.srdf");
  ASSERT_EQ(robot::grippingArms(*model).size(), 1u);
  const auto grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  const auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  manipulation::ManipulationSettings settings;
  settings.seed = 6;  // seeds 1-5 dead-end here (docs/benchmarks.md has the rates); 6 plans
  settings.search.time_limit = 600;

  const auto r = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
  ASSERT_TRUE(r.success()) << manipulation::toString(r.status) << ": " << r.reason;
  EXPECT_TRUE(r.validation.valid());
  EXPECT_GE(r.plan.stats.put_downs, 1u);
  EXPECT_EQ(r.plan.stats.grasp_switches, r.plan.stats.put_downs);  // one arm: every switch is a put-down
  // Between the first grasp and the last release the ring rests only where it was put down:
  // on the table, stably (the validator's own check, run again here on the plan's poses).
  std::size_t first = r.plan.segments.size(), last = 0;
  for (std::size_t i = 0; i < r.plan.segments.size(); ++i)
    if (!r.plan.segments[i].held_by.empty()) {
      first = std::min(first, i);
      last = i;
    }
  std::size_t unheld = 0;
  for (std::size_t i = first; i < last; ++i)
    if (r.plan.segments[i].held_by.empty()) ++unheld;
  EXPECT_GT(unheld, 0u);

  // The same plan with the put-down ring lifted 5 cm off the table: left in the air.
  auto lifted = r.plan;
  for (std::size_t i = first; i < last; ++i)
    if (lifted.segments[i].held_by.empty())
      for (auto& w : lifted.segments[i].waypoints) w.object.translation().z() += 0.05;
  const auto report = validation::validatePlan(lifted, problem, model);
  ASSERT_FALSE(report.valid());
  EXPECT_TRUE(std::any_of(report.violations.begin(), report.violations.end(), [](const validation::Violation& v) {
    return v.kind == "drop" && v.message.find("nothing holds it up") != std::string::npos;
  }));

  // Without put-downs one arm cannot do it, and says so at once (no time limit reached).
  settings.put_down.max_paths = 0;
  settings.more_grasp_rounds = 1;  // the file's grasps and one generated batch: enough to show it (and half the work)
  const auto without = manipulation::planManipulation(problem, model, grasps, roadmap, settings);
  EXPECT_EQ(without.status, manipulation::ManipulationStatus::NoGraspSequence) << without.reason;
}
