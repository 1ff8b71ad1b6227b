// Robot kinematics: FK, and IK over 10,000 random reachable poses of the right arm, cold
// (global, from the neutral seed) and warm (local, from a seed 0.05 rad away per joint).
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>

#include "tangle/robot/InverseKinematics.h"

using namespace tangle;
using namespace tangle::robot;

namespace {

const std::filesystem::path kRobots = std::filesystem::path(TANGLE_SOURCE_DIR) / "robots";

struct Samples {
  std::shared_ptr<const RobotModel> model =
      RobotModel::load(kRobots / "pr2_dual_arm.urdf", kRobots / "pr2_dual_arm.srdf");
  const Group& arm = model->group("right_arm");
  std::vector<Eigen::VectorXd> q;           // group values
  std::vector<geometry::Pose> targets;      // reachable: FK of q
  std::vector<Eigen::VectorXd> near_seeds;  // q perturbed by up to 0.05 rad a joint
  Samples() {
    std::mt19937 rng(7);
    for (int i = 0; i < 10000; ++i) {
      Eigen::VectorXd g(7), s(7);
      for (int k = 0; k < 7; ++k) {
        const auto& v = model->variables()[static_cast<std::size_t>(arm.variables[static_cast<std::size_t>(k)])];
        const double lo = v.continuous ? -std::numbers::pi : v.lower, hi = v.continuous ? std::numbers::pi : v.upper;
        g[k] = std::uniform_real_distribution<double>(lo, hi)(rng);
        s[k] = std::clamp(g[k] + std::uniform_real_distribution<double>(-0.05, 0.05)(rng), lo, hi);
      }
      Eigen::VectorXd full = model->neutral();
      setGroupValues(arm, g, full);
      q.push_back(g);
      targets.push_back(tipPose(*model, arm, full));
      near_seeds.push_back(s);
    }
  }
};

const Samples& samples() {
  static Samples s;
  return s;
}

void BM_ForwardKinematics_Arm(benchmark::State& state) {
  const auto& s = samples();
  Eigen::VectorXd full = s.model->neutral();
  std::size_t i = 0;
  for (auto _ : state) {
    setGroupValues(s.arm, s.q[i++ % s.q.size()], full);
    benchmark::DoNotOptimize(tipPose(*s.model, s.arm, full));
  }
}
BENCHMARK(BM_ForwardKinematics_Arm);

void BM_InverseKinematics(benchmark::State& state, bool warm) {
  const auto& s = samples();
  IkSettings settings;
  settings.time_limit = 0.005;  // TRAC-IK's published comparison used 5 ms
  std::size_t i = 0, solved = 0, runs = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % s.targets.size();
    settings.seed = static_cast<std::uint32_t>(k);
    const auto r = warm
                       ? solveIkLocal(*s.model, s.arm, s.targets[k], s.near_seeds[k], settings)
                       : solveIkGlobal(*s.model, s.arm, s.targets[k], groupValues(s.arm, s.model->neutral()), settings);
    solved += r.success();
    ++runs;
  }
  state.counters["success_percent"] = 100.0 * static_cast<double>(solved) / static_cast<double>(runs);
}
BENCHMARK_CAPTURE(BM_InverseKinematics, cold_global, false)->Iterations(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_InverseKinematics, warm_local, true)->Iterations(10000)->Unit(benchmark::kMicrosecond);

}  // namespace
