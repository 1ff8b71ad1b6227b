// Collision micro-benchmarks: ring against the card (the object level's inner loop).
// Run: make bench   (or build/bench/tangle_bench --benchmark_filter=Ring)
#include <benchmark/benchmark.h>

#include <random>

#include "tangle/collision/MotionCheck.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kScene = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card/scene.yaml";

// Random ring poses whose centre lies within 6 cm of the card's centre: the broad phase
// cannot reject them, so the narrow phase (OBBRSS trees) does the work.
std::vector<geometry::Pose> posesNearCard(const scene::Scene& scene, std::size_t count) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<geometry::Pose> poses;
  const geometry::Pose card = scene.referencePose();
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d p(0.08 * u(rng), 0.05 * u(rng), 0.04 * u(rng));
    const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
    poses.push_back(card * geometry::makePose(p, q));
  }
  return poses;
}

// The timed loop: one pose, one first-contact query of the object (4096 poses, cycled).
void checkPoses(benchmark::State& state, scene::ObjectWorld& ow, const std::vector<geometry::Pose>& poses) {
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    ow.world->setPose(ow.object, poses[i++ % poses.size()]);
    const bool hit = ow.world->firstContact(ow.object).has_value();
    hits += hit;
    benchmark::DoNotOptimize(hit);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
  state.counters["collision_share"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
}

void BM_RingVsCard_RandomNearCard(benchmark::State& state) {
  const auto scene = scene::loadScene(kScene);
  auto ow = scene::buildObjectWorld(*scene, scene::ObstacleSet::FixturesOnly);
  checkPoses(state, ow, posesNearCard(*scene, 4096));
}
BENCHMARK(BM_RingVsCard_RandomNearCard);

// Poses inside the hook (the ring hanging through hole A, jittered by up to 2 mm and 3 deg):
// the hardest case for the trees, near contact everywhere.
void BM_RingVsCard_NearContactInHook(benchmark::State& state) {
  const auto scene = scene::loadScene(kScene);
  auto ow = scene::buildObjectWorld(*scene, scene::ObstacleSet::FixturesOnly);
  const geometry::Pose hooked = scene->worldPose("hooked_a");
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<geometry::Pose> poses;
  for (int k = 0; k < 4096; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    poses.push_back(geometry::makePose(
        hooked.translation() + 0.002 * Eigen::Vector3d(u(rng), u(rng), u(rng)),
        Eigen::Quaterniond(hooked.rotation()) * Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * u(rng), axis))));
  }
  checkPoses(state, ow, poses);
}
BENCHMARK(BM_RingVsCard_NearContactInHook);

// The whole scene (card, post, table) for a ring anywhere in the workspace above the table.
void BM_RingVsScene_Workspace(benchmark::State& state) {
  const auto scene = scene::loadScene(kScene);
  auto ow = scene::buildObjectWorld(*scene);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<geometry::Pose> poses;
  for (int k = 0; k < 4096; ++k)
    poses.push_back(
        geometry::makePose(Eigen::Vector3d(0.55 + 0.2 * u(rng), 0.25 * u(rng), 0.85 + 0.12 * u(rng)),
                           Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())));
  std::size_t i = 0;
  for (auto _ : state) {
    ow.world->setPose(ow.object, poses[i++ & 4095]);
    benchmark::DoNotOptimize(ow.world->firstContact(ow.object));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_RingVsScene_Workspace);

// One straight 5 cm, 30 degree motion check at the default 2 mm resolution.
void BM_RingMotionCheck_5cm(benchmark::State& state) {
  const auto scene = scene::loadScene(kScene);
  auto ow = scene::buildObjectWorld(*scene, scene::ObstacleSet::FixturesOnly);
  const geometry::Pose card = scene->referencePose();
  const geometry::Pose from = card * geometry::makePose(Eigen::Vector3d(0, 0, -0.06), Eigen::Quaterniond::Identity());
  const geometry::Pose to =
      card * geometry::makePose(Eigen::Vector3d(0.05, 0, -0.06),
                                Eigen::Quaterniond(Eigen::AngleAxisd(0.52, Eigen::Vector3d::UnitZ())));
  std::size_t states = 0;
  for (auto _ : state) {
    const auto r = collision::checkMotion(*ow.world, ow.object, from, to);
    states = r.states_checked;
    benchmark::DoNotOptimize(r.valid);
  }
  state.counters["states"] = static_cast<double>(states);
}
BENCHMARK(BM_RingMotionCheck_5cm);

}  // namespace
