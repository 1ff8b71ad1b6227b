// Failures as data, and the parts level 2's search space is made of: the arm-motion cache with
// its deferred certification, and the workers that measure follows on every core.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>

#include "tangle/manipulation/Failure.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/detail/ArmMotionCache.h"
#include "tangle/manipulation/detail/FollowCache.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;
using manipulation::Action;
using manipulation::Cause;
using manipulation::Failure;

namespace {

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct TakeOutScene : ::testing::Test {
  void SetUp() override {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    problem = scene::loadProblem(std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card/takeout.yaml");
    model = robot::RobotModel::load(std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf",
                                    std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf")
                ->placedAt(problem.robotPose());
    grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
    start = manipulation::startConfiguration(*model, problem);
  }
  scene::Problem problem;
  std::shared_ptr<const robot::RobotModel> model;
  manipulation::GraspSet grasps;
  Eigen::VectorXd start;
};

}  // namespace

// The text is made from the fields alone: the bodies in contact, the state, the numbers; the
// cause without the state, so that failures alike count together.
TEST(Failure, DescribedFromItsFieldsAlone) {
  Failure touch = Failure::collision(Action::Follow, "l_finger", "card", 12);
  EXPECT_EQ(manipulation::describe(touch), "state 12: l_finger touches card");
  EXPECT_EQ(manipulation::describeCause(touch), "l_finger touches card");

  Failure jump = Failure::of(Action::Follow, Cause::JointJump);
  jump.state = 7;
  jump.value = 0.25;
  jump.limit = 0.1;
  EXPECT_TRUE(has(manipulation::describe(jump), "state 7")) << manipulation::describe(jump);
  EXPECT_TRUE(has(manipulation::describe(jump), "0.250 rad")) << manipulation::describe(jump);
  EXPECT_EQ(manipulation::describeCause(jump), "a joint jump");

  Failure room = Failure::collision(Action::Room, "r_palm", "l_wrist", 30);
  EXPECT_EQ(manipulation::describe(room), "state 30: no room beside the holding arm (r_palm touches l_wrist)");

  Failure back = Failure::of(Action::Retreat, Cause::NoMotion, "straight move stopped at 0.004 m");
  back.role = manipulation::Role::Holder;
  back.arm = "left_arm";
  EXPECT_EQ(manipulation::describe(back),
            "the holding arm (left_arm) cannot back off: straight move stopped at 0.004 m");

  Failure graze = Failure::of(Action::Certify, Cause::Grazes);
  graze.value = 0.001;
  EXPECT_TRUE(has(manipulation::describe(graze), "1.0 mm")) << manipulation::describe(graze);

  Failure stay = Failure::collision(Action::Stay, "l_elbow", "r_forearm", 44);
  stay.role = manipulation::Role::Holder;
  stay.arm = "left_arm";
  stay.tuck_detail = "no path";
  const std::string s = manipulation::describe(stay);
  EXPECT_TRUE(has(s, "cannot tuck away: no path") && has(s, "at state 44 l_elbow touches r_forearm")) << s;

  // Every action and cause has a name (Python and the viewer show them).
  for (auto a :
       {Action::Follow, Action::Room, Action::Tuck, Action::Transit, Action::Open, Action::Close, Action::Approach,
        Action::Release, Action::Retreat, Action::Carry, Action::Stay, Action::LetGo, Action::Certify, Action::Hold})
    EXPECT_STRNE(manipulation::toString(a), "unknown");
  for (auto c : {Cause::Unreachable, Cause::JointJump, Cause::Collision, Cause::NoMotion, Cause::FingersBlocked,
                 Cause::Grazes, Cause::OutOfTime}) {
    EXPECT_STRNE(manipulation::toString(c), "unknown");
    EXPECT_FALSE(manipulation::describe(Failure::of(Action::Follow, c)).empty());
  }
}

// Every job runs once, on one of at most `threads` collision models (the caller's thread among
// them), and a job's exception comes back to the caller after all have joined.
TEST_F(TakeOutScene, FollowWorkersRunEveryJobOnceOnTheirOwnModels) {
  manipulation::detail::FollowWorkers workers(model, *problem.scene, problem.start, 2);
  EXPECT_EQ(workers.threads(), 2u);
  std::vector<std::atomic<int>> done(50);
  std::mutex m;
  std::set<const robot::RobotCollision*> models;
  workers.run(done.size(), [&](std::size_t i, robot::RobotCollision& c) {
    ++done[i];
    std::lock_guard<std::mutex> lock(m);
    models.insert(&c);
  });
  for (const auto& d : done) EXPECT_EQ(d.load(), 1);
  EXPECT_LE(models.size(), 2u);
  std::atomic<int> ran{0};
  EXPECT_THROW(workers.run(20,
                           [&](std::size_t i, robot::RobotCollision&) {
                             ++ran;
                             if (i == 7) throw std::runtime_error("job 7");
                           }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 20) << "the other jobs still ran";
}

// The same arm motion asked twice in the same world is planned once; deferred, its paths wait
// uncertified until the take-over they belong to is confirmed, then are checked finely.
TEST_F(TakeOutScene, ArmMotionCachePlansACallOnceAndCertifiesWhenAsked) {
  robot::RobotCollision collision(model, *problem.scene, problem.start);
  const auto arms = robot::grippingArms(*model);
  manipulation::HeldObject object(*model, arms, grasps, collision);
  object.place({}, problem.start);
  arm_planning::ArmPlanningSettings settings;
  plan::PlanStats stats;
  manipulation::detail::ArmMotionCache motions(collision, object, settings, /*defer_certification=*/true, stats);
  const auto& left = model->group("left_arm");
  const Eigen::VectorXd tucked = model->withState(problem.rest_state, start);
  const auto first = motions.plan(left.name, start, robot::groupValues(left, start), robot::groupValues(left, tucked));
  ASSERT_TRUE(first.success()) << first.reason;
  EXPECT_EQ(stats.arm_planner_calls, 1u);
  const auto again = motions.plan(left.name, start, robot::groupValues(left, start), robot::groupValues(left, tucked));
  ASSERT_TRUE(again.success());
  EXPECT_EQ(stats.arm_planner_calls, 1u) << "asked again in the same world: answered with the path found";
  EXPECT_EQ(again.path, first.path);
  const auto unchecked = motions.takeUnchecked();
  EXPECT_EQ(unchecked.size(), 2u);
  EXPECT_TRUE(motions.takeUnchecked().empty()) << "taken once";
  EXPECT_FALSE(motions.certify(unchecked).has_value()) << "a planned path to the tucked arm is free";
  // A sweep of the shoulder into the other arm and the table is not: the failure says what and how finely it was
  // checked.
  auto through = unchecked.front();
  Eigen::VectorXd q = robot::groupValues(left, start);
  through.path = {q, q};
  for (double s = -1.0; s <= 1.0; s += 0.25) {
    Eigen::VectorXd x = q;
    x[0] += s;
    through.path.push_back(x);
  }
  bool any_contact = false;
  for (std::size_t i = 0; i + 1 < through.path.size(); ++i) {
    arm_planning::ArmPlanner check(collision, left.name, start, settings);
    any_contact = any_contact || !check.checkMotion(through.path[i], through.path[i + 1], settings.certify_resolution);
  }
  ASSERT_TRUE(any_contact) << "the sweep should touch something";
  const auto why = motions.certify({through});
  ASSERT_TRUE(why.has_value());
  {
    EXPECT_EQ(why->action, Action::Certify);
    EXPECT_EQ(why->cause, Cause::Grazes);
    EXPECT_DOUBLE_EQ(why->value, settings.certify_resolution);
  }
}
