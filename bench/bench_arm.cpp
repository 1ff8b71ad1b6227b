// Arm planning between random valid right-arm configurations whose tool is within 30 cm of
// the card (ring hooked, left arm tucked), and whole-robot collision checks.
#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>

#include "tangle/arm_planning/RandomArmStates.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

struct Setup {
  std::shared_ptr<const robot::RobotModel> model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  std::shared_ptr<const scene::Scene> scene = scene::loadScene(kSource / "problems/ring_card/scene.yaml");
  robot::RobotCollision collision{model, *scene, scene->worldPose("hooked_a")};
  Eigen::VectorXd rest = model->withState("tucked", model->neutral());
};

void BM_ArmPlanning_AroundCard(benchmark::State& state) {
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
  Setup s;
  arm_planning::ArmPlanner planner(s.collision, "right_arm", s.rest);
  const auto states =
      arm_planning::randomStatesNear(planner, *s.model, s.rest, s.scene->referencePose().translation(), 0.3, 80, 11);
  std::vector<double> ms;
  std::size_t i = 0, solved = 0;
  for (auto _ : state) {
    const std::size_t k = (2 * i++) % states.size();
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = planner.plan(states[k], states[k + 1]);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    solved += r.success();
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["success_percent"] = 100.0 * static_cast<double>(solved) / static_cast<double>(ms.size());
}
BENCHMARK(BM_ArmPlanning_AroundCard)->Iterations(40)->Unit(benchmark::kMillisecond);

void BM_RobotCollisionCheck(benchmark::State& state) {
  Setup s;
  arm_planning::ArmPlanner planner(s.collision, "right_arm", s.rest);
  const auto states =
      arm_planning::randomStatesNear(planner, *s.model, s.rest, s.scene->referencePose().translation(), 0.3, 64, 12);
  Eigen::VectorXd full = s.rest;
  std::size_t i = 0;
  for (auto _ : state) {
    robot::setGroupValues(planner.group(), states[i++ % states.size()], full);
    benchmark::DoNotOptimize(s.collision.isValid(full));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_RobotCollisionCheck);

}  // namespace
