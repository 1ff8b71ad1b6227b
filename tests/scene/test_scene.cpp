// The bundled ring-and-card scene: its passages are real, its problems load.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <numbers>
#include <random>

#include "../TempDir.h"
#include "tangle/collision/MotionCheck.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const std::filesystem::path kScene = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card/scene.yaml";

struct BundledScene : ::testing::Test {
  std::shared_ptr<const scene::Scene> scene = scene::loadScene(kScene);
  scene::ObjectWorld ow = scene::buildObjectWorld(*scene);

  bool freeAt(const geometry::Pose& pose) {
    ow.world->setPose(ow.object, pose);
    return !ow.world->firstContact(ow.object).has_value();
  }
};

std::vector<Eigen::Vector3d> directions(int random_count, unsigned seed) {
  std::vector<Eigen::Vector3d> dirs;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x != 0 || y != 0 || z != 0) dirs.push_back(Eigen::Vector3d(x, y, z).normalized());
  std::mt19937 rng(seed);
  std::normal_distribution<double> n;
  for (int i = 0; i < random_count; ++i) dirs.push_back(Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  return dirs;
}

}  // namespace

TEST_F(BundledScene, BundledSceneLoads) {
  EXPECT_EQ(scene->name, "ring_card");
  EXPECT_EQ(scene->reference_frame, "card");
  ASSERT_NE(scene->findObstacle("card"), nullptr);
  EXPECT_TRUE(scene->findObstacle("card")->fixture);
  ASSERT_NE(scene->findObstacle("table"), nullptr);
  ASSERT_TRUE(std::holds_alternative<collision::SplitRing>(scene->object.shape.shape));
  EXPECT_NEAR(std::get<collision::SplitRing>(scene->object.shape.shape).params.major_radius, 0.035, 1e-12);
  EXPECT_GE(scene->poses.size(), 8u);
}

TEST_F(BundledScene, EveryNamedPoseIsCollisionFree) {
  for (const auto& [name, named] : scene->poses) EXPECT_TRUE(freeAt(scene->worldPose(name))) << name;
}

// The hooked ring is linked with the card: no straight translation takes it off.
TEST_F(BundledScene, HookedRingIsFreeAndEveryStraightMoveOutCollides) {
  for (const char* pose : {"hooked_a", "hooked_b", "hooked_a_flipped", "center_hook", "center_hook_flipped"}) {
    const geometry::Pose start = scene->worldPose(pose);
    ASSERT_TRUE(freeAt(start)) << pose;
    for (const auto& d : directions(200, 5)) {
      const geometry::Pose out = geometry::makePose(start.translation() + 0.15 * d, geometry::orientationOf(start));
      EXPECT_FALSE(collision::checkMotion(*ow.world, ow.object, start, out).valid)
          << pose << " escapes along " << d.transpose();
    }
  }
}

TEST_F(BundledScene, HookedRingCanMoveALittle) {
  // Not jammed: lifting the ring off the bottom of the hole is valid.
  const geometry::Pose start = scene->worldPose("hooked_a");
  const geometry::Pose up =
      geometry::makePose(start.translation() + Eigen::Vector3d(0, 0, 0.003), geometry::orientationOf(start));
  EXPECT_TRUE(collision::checkMotion(*ow.world, ow.object, start, up).valid);
}

TEST_F(BundledScene, RingThroughBothHolesIsValidAndLinked) {
  const geometry::Pose p = scene->worldPose("center_hook");
  EXPECT_TRUE(freeAt(p));
  // Crossing the card's plane inside both holes: the ring's wire passes hole A and hole B.
  const geometry::Pose card = scene->findObstacle("card")->pose;
  const geometry::Pose in_card = card.inverse() * p;
  int crossings_a = 0, crossings_b = 0;
  const auto& ring = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  for (int i = 0; i < 3600; ++i) {
    const double phi = ring.gap_angle / 2 + (2 * std::numbers::pi - ring.gap_angle) * i / 3600.0;
    const double phi2 = ring.gap_angle / 2 + (2 * std::numbers::pi - ring.gap_angle) * (i + 1) / 3600.0;
    const Eigen::Vector3d a =
        in_card * Eigen::Vector3d(ring.major_radius * std::cos(phi), ring.major_radius * std::sin(phi), 0);
    const Eigen::Vector3d b =
        in_card * Eigen::Vector3d(ring.major_radius * std::cos(phi2), ring.major_radius * std::sin(phi2), 0);
    if ((a.z() > 0) != (b.z() > 0)) {
      const double x = a.x();
      if (std::abs(x + 0.035) < 0.012) ++crossings_a;
      if (std::abs(x - 0.035) < 0.012) ++crossings_b;
    }
  }
  EXPECT_EQ(crossings_a, 1);
  EXPECT_EQ(crossings_b, 1);
}

TEST(Problems, TheFourPaperProblemsLoad) {
  const auto dir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";
  for (const char* name : {"takeout", "flip_reinsert", "change_hole", "center_hook"}) {
    const scene::Problem p = scene::loadProblem(dir / (std::string(name) + ".yaml"));
    EXPECT_EQ(p.name, name);
    EXPECT_GT(p.time_limit, 0);
    EXPECT_FALSE(p.start.isApprox(p.goal)) << name;
    EXPECT_EQ(p.robot_start.state, "home");
  }
}

// The scene's declaration picks its contact tests: with `contact_tests: [split_ring_plate]` the
// ring-card pair is decided exactly; the same scene without it is served by the general table
// (FCL's meshes) and still answers the scene's named poses and its linked ring the same way.
TEST(SceneContactTests, TheDeclaredPluginDecidesAndTheGeneralTestsServeWithoutIt) {
  const auto declared = scene::loadScene(kScene);
  ASSERT_EQ(declared->contact_plugins, std::vector<std::string>{"split_ring_plate"});
  const auto& ring = declared->object.shape.shape;
  const auto& card = declared->findObstacle("card")->shape.shape;
  const geometry::Pose hooked = declared->worldPose("hooked_a"), card_pose = declared->findObstacle("card")->pose;
  EXPECT_EQ(declared->contact_tests->test(ring, hooked, 0.04, card, card_pose, 0.1), collision::ExactContact::Free);

  std::ifstream in(kScene);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("contact_tests: [split_ring_plate]\n");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, std::string("contact_tests: [split_ring_plate]\n").size());
  const test::TempDir dir;
  std::ofstream(dir / "scene.yaml") << text;
  const auto plain = scene::loadScene(dir / "scene.yaml");
  EXPECT_TRUE(plain->contact_plugins.empty());
  EXPECT_EQ(plain->contact_tests, collision::defaultContactTests());
  EXPECT_EQ(plain->contact_tests->test(ring, hooked, 0.04, card, card_pose, 0.1), collision::ExactContact::Unknown);
  auto world = scene::buildObjectWorld(*plain);
  for (const auto& [name, named] : plain->poses) {
    world.world->setPose(world.object, plain->worldPose(name));
    EXPECT_FALSE(world.world->firstContact(world.object).has_value()) << name;
  }
  const geometry::Pose up =
      geometry::makePose(hooked.translation() + Eigen::Vector3d(0, 0, 0.15), geometry::orientationOf(hooked));
  EXPECT_FALSE(collision::checkMotion(*world.world, world.object, hooked, up).valid);
}
