// Level 2's steps on TakeOut's object path: one follow (a grasp dragged from the handover
// state on) and one handover (the free arm's transit, approach and grasp, the old arm's release,
// retreat and tuck), as the search does them.
#include <benchmark/benchmark.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

// TakeOut's path, the space, and the first hold: the longest-following grasp at the start.
struct Level2 {
  scene::Problem problem = scene::loadProblem(kSource / "problems/ring_card/takeout.yaml");
  std::shared_ptr<const robot::RobotModel> model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  manipulation::GraspSet grasps = manipulation::loadGraspSet(problem.scene->object.grasps_file);
  manipulation::ManipulationSettings settings;
  plan::PlanStats stats;
  std::vector<geometry::Pose> path;
  std::unique_ptr<manipulation::SearchSpace> space;
  manipulation::Candidate first_grasp;  // the first hold's grasp from the start,
  manipulation::SearchNode first;       // that hold ...
  manipulation::Candidate handover;     // ... and a take-over from it that plans

  Level2() {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    auto roadmap =
        std::make_shared<const object_planning::Roadmap>(object_planning::loadRoadmap(problem.scene->roadmap_file));
    object_planning::RoadmapQuery query(roadmap, *problem.scene);
    const geometry::Pose frame = query.fullSpace().frame();
    const auto r =
        query.query(frame.inverse(Eigen::Isometry) * problem.start, frame.inverse(Eigen::Isometry) * problem.goal);
    if (!r.success()) throw std::runtime_error("TakeOut has no object path: " + r.reason);
    for (const auto& p : r.dense) path.push_back(frame * p);
    space = manipulation::makeHandoverSpace(model, problem, grasps, path, settings, stats);
    // As the search does: first grasps longest first, then a take-over at the last followed
    // state or an earlier one.
    const manipulation::SearchNode root;
    std::vector<manipulation::Candidate> firsts;
    for (int arm = 0; arm < 2; ++arm)
      for (std::size_t g = 0; g < grasps.grasps.size(); ++g)
        if (const auto n = space->followLength(root, arm, g, 0); n > 0) firsts.push_back({arm, g, 0, n});
    std::sort(firsts.begin(), firsts.end(), [](const auto& a, const auto& b) { return a.reach > b.reach; });
    for (const auto& f : firsts) {
      const auto taken = space->takeOver(root, f);
      if (!taken.node) continue;
      first = {*taken.node, f.arm, f.grasp, 0, f.reach};
      first_grasp = f;
      if (const auto c = takeOverFrom(first)) {
        handover = *c;
        return;
      }
    }
    throw std::runtime_error("TakeOut: no first grasp with a handover that plans");
  }

  std::optional<manipulation::Candidate> takeOverFrom(const manipulation::SearchNode& node) {
    const std::size_t last = node.reach - 1;
    for (std::size_t at :
         {last, last - (last - node.at) / 4, last - (last - node.at) / 2, last - 3 * (last - node.at) / 4}) {
      if (at == 0 || space->checkLetGo(node, at)) continue;
      std::vector<manipulation::Candidate> cs;
      for (std::size_t g = 0; g < grasps.grasps.size(); ++g)
        if (const auto n = space->followLength(node, 1 - node.arm, g, at); at + n > node.reach)
          cs.push_back({1 - node.arm, g, at, at + n});
      std::sort(cs.begin(), cs.end(), [](const auto& a, const auto& b) { return a.reach > b.reach; });
      for (const auto& c : cs)
        if (space->takeOver(node, c).node) return c;
    }
    return std::nullopt;
  }
};

Level2& level2() {
  static Level2 l;
  return l;
}

// The follow of the first hold's grasp from the start to where it stops (the first state's
// global IK, then warm IK and collision at every state), in a fresh space each time (a space
// measures each follow once).
void BM_Follow_OneGrasp(benchmark::State& state) {
  auto& l = level2();
  std::size_t states = 0;
  for (auto _ : state) {
    state.PauseTiming();
    plan::PlanStats stats;
    auto space = manipulation::makeHandoverSpace(l.model, l.problem, l.grasps, l.path, l.settings, stats);
    state.ResumeTiming();
    states += space->followLength(manipulation::SearchNode{}, l.first.arm, l.first.grasp, 0);
  }
  state.counters["states_followed"] =
      benchmark::Counter(static_cast<double>(states), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Follow_OneGrasp)->Iterations(20)->Unit(benchmark::kMillisecond);

// One take-over in a fresh space each time, as the search meets it: the first hold taken and
// the candidate's follow measured first (not timed), then the handover's arm plans (timed; a
// space keeps what it planned, so the same take-over again would be answered from it).
void BM_Handover(benchmark::State& state) {
  auto& l = level2();
  const auto& c = l.handover;
  std::vector<double> ms;
  std::size_t planned = 0;
  for (auto _ : state) {
    state.PauseTiming();
    plan::PlanStats stats;
    auto space = manipulation::makeHandoverSpace(l.model, l.problem, l.grasps, l.path, l.settings, stats);
    const manipulation::SearchNode root;
    (void)space->followLength(root, l.first_grasp.arm, l.first_grasp.grasp, 0);
    const auto taken = space->takeOver(root, l.first_grasp);
    if (!taken.node) throw std::runtime_error("TakeOut: the first hold does not plan in a fresh space");
    const manipulation::SearchNode first{*taken.node, l.first.arm, l.first.grasp, 0, l.first.reach};
    (void)space->followLength(first, c.arm, c.grasp, c.at);
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    planned += space->takeOver(first, c).node.has_value();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["median_ms"] = ms[ms.size() / 2];
  state.counters["success_percent"] = 100.0 * static_cast<double>(planned) / static_cast<double>(ms.size());
}
BENCHMARK(BM_Handover)->Iterations(20)->Unit(benchmark::kMillisecond);

}  // namespace
