// Stored-roadmap query, per problem (the roadmap loaded once, as a user's session would).
#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kDir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";

void BM_RoadmapQuery(benchmark::State& state, const char* name) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto problem = scene::loadProblem(kDir / (std::string(name) + ".yaml"));
  auto roadmap =
      std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
  object_planning::RoadmapQuery query(roadmap, *problem.scene);
  const geometry::Pose to_frame = query.fullSpace().frame().inverse(Eigen::Isometry);
  const geometry::Pose start = to_frame * problem.start, goal = to_frame * problem.goal;
  std::uint32_t seed = 1;
  for (auto _ : state) {
    query.forget();  // every query starts from the stored roadmap alone
    object_planning::QuerySettings settings;
    settings.seed = seed++;
    const auto r = query.query(start, goal, settings);
    if (!r.success()) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r.length);
  }
}
BENCHMARK_CAPTURE(BM_RoadmapQuery, takeout, "takeout")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RoadmapQuery, flip_reinsert, "flip_reinsert")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RoadmapQuery, change_hole, "change_hole")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RoadmapQuery, center_hook, "center_hook")->Unit(benchmark::kMillisecond);

}  // namespace
