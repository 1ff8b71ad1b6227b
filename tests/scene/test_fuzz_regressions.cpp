// Inputs the fuzzers (fuzz/) once crashed on, replayed through the loaders of the normal build:
// each loads or is one scene::SceneError, nothing else.
#include <gtest/gtest.h>

#include "tangle/object_planning/Roadmap.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {
const std::filesystem::path kRegressions = std::filesystem::path(TANGLE_SOURCE_DIR) / "fuzz/regressions";

template <class Load>
std::size_t replay(const std::string& target, Load load) {
  std::size_t n = 0;
  if (!std::filesystem::exists(kRegressions / target)) return 0;
  for (const auto& e : std::filesystem::directory_iterator(kRegressions / target)) {
    ++n;
    try {
      load(e.path());
    } catch (const scene::SceneError&) {
    } catch (const std::exception& ex) {
      ADD_FAILURE() << e.path() << ": not a SceneError: " << ex.what();
    }
  }
  return n;
}
}  // namespace

TEST(FuzzRegressions, RoadmapInputsAreSceneErrors) {
  EXPECT_GE(replay("roadmap", [](const auto& f) { object_planning::loadRoadmap(f); }), 1u);
}

TEST(FuzzRegressions, PlanInputsAreSceneErrors) {
  EXPECT_GE(replay("plan", [](const auto& f) { plan::loadPlan(f); }), 1u);
}

TEST(FuzzRegressions, SceneInputsAreSceneErrors) {
  // Each is tried as a scene and as a problem (the fuzz target does both).
  EXPECT_GE(replay("scene", [](const auto& f) { scene::loadScene(f); }), 1u);
  EXPECT_GE(replay("scene", [](const auto& f) { scene::loadProblem(f); }), 1u);
}

TEST(FuzzRegressions, RobotInputsAreSceneErrors) {
  // Each is an SRDF for the bundled URDF, read and asked for its arms as the fuzz target does.
  const auto robots = std::filesystem::path(TANGLE_SOURCE_DIR) / "robots";
  EXPECT_GE(replay("robot",
                   [&](const auto& f) {
                     const auto model = robot::RobotModel::load(robots / "pr2_dual_arm.urdf", f);
                     (void)robot::grippingArms(*model);
                     robot::requireGrippingArms(*model, "tucked");
                   }),
            1u);
}
