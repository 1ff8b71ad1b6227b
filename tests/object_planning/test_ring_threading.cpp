// Threading coordinates of the ring: construction, inversion, and the key configurations a
// person placed (scripts/place_key_configurations.py builds them the same way in Python).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tangle/object_planning/KeyConfigurations.h"
#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/plugins/split_ring/RingThreading.h"
#include "tangle/scene/SceneLoader.h"

namespace tangle::object_planning {
namespace {

const std::filesystem::path kDir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";
constexpr double kR = 0.035;

double poseError(const geometry::Pose& a, const geometry::Pose& b) {
  return (a.translation() - b.translation()).norm() +
         kR * Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

TEST(RingThreading, CrossesThePlaneWhereAsked) {
  const Eigen::Vector2d a(-0.033, -0.006), b(0.033, -0.006);
  for (double tilt : {0.3, std::numbers::pi / 2, -std::numbers::pi / 2, 2.5}) {
    const double between = ringAngleBetween(a, b, kR);
    const geometry::Pose p = ringThrough(a, b, kR, tilt, between);
    // The gap (+x) is at b, and a lies on the ring's circle, in the plane z = 0.
    EXPECT_NEAR((p * Eigen::Vector3d(kR, 0, 0) - Eigen::Vector3d(b.x(), b.y(), 0)).norm(), 0.0, 1e-12);
    const Eigen::Vector3d at_a = p * Eigen::Vector3d(kR * std::cos(-between), kR * std::sin(-between), 0);
    EXPECT_NEAR((at_a - Eigen::Vector3d(a.x(), a.y(), 0)).norm(), 0.0, 1e-12);
    // Turned over: the same circle, the other way round.
    const geometry::Pose q = ringThrough(a, b, kR, tilt, between, true);
    EXPECT_NEAR((q.translation() - p.translation()).norm(), 0.0, 1e-12);
    EXPECT_NEAR(q.linear().col(2).dot(p.linear().col(2)), -1.0, 1e-12);
    EXPECT_NEAR(q.linear().col(0).dot(p.linear().col(0)), 1.0, 1e-12);
  }
  EXPECT_THROW((void)ringThrough(a, a + Eigen::Vector2d(0.08, 0), kR, 0, 0), std::invalid_argument);
}

TEST(RingThreading, InvertsEveryThreadedKeyConfiguration) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const auto& ring = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  const RingThreading threading(*scene, ring);
  ASSERT_FALSE(threading.empty());
  const auto keys = loadKeyConfigurations(kDir / "key_configurations.yaml", *scene);
  int threaded = 0;
  for (const auto& pair : keys.pairs) {
    for (const auto& pose : {pair.start, pair.goal}) {
      const auto t = threading.threading(pose);
      if (!t) continue;
      ++threaded;
      EXPECT_LT(poseError(threading.pose(*t), pose), 1e-9) << pair.start_label << " / " << pair.goal_label;
    }
  }
  EXPECT_GT(threaded, 40);  // hooked, through both holes, swinging, lifting: most of the file
}

TEST(RingThreading, KnowsWhereTheGapIs) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const auto& ring = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  const RingThreading threading(*scene, ring);
  // CenterHook's swing: one crossing in hole A, the other on the card with the gap there.
  const Eigen::Vector2d a(-0.033, -0.006), b = a + 0.066 * Eigen::Vector2d(std::cos(0.5), std::sin(0.5));
  const auto t = threading.threading(ringThrough(a, b, kR, 1.48, ringAngleBetween(a, b, kR)));
  ASSERT_TRUE(t);
  EXPECT_EQ(threading.gapAt(*t), (t->a - b).norm() < 1e-9 ? 0 : 1);
  EXPECT_EQ(threading.gapAt(*threading.threading(ringThrough(a, b, kR, 1.48, 1.0))), -1);
  // A ring far from the card does not thread it.
  geometry::Pose away = geometry::Pose::Identity();
  away.translation() = Eigen::Vector3d(0, 0, 0.2);
  EXPECT_FALSE(threading.threading(away));
}

TEST(RingThreading, SamplesAreOftenFreeAndAlwaysThreaded) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const auto& ring = std::get<collision::SplitRing>(scene->object.shape.shape).params;
  const RingThreading threading(*scene, ring);
  ObjectSpace space(*scene, Obstacles::Fixtures);
  std::mt19937 rng(5);
  int free = 0;
  for (int i = 0; i < 400; ++i) {
    const geometry::Pose p = threading.sample(rng);
    EXPECT_TRUE(threading.threading(p).has_value());
    free += space.isValid(p);
  }
  // Uniform poses near the card are free about half the time but almost never threaded;
  // these are all threaded, and a good share of them free.
  EXPECT_GT(free, 80);
}

}  // namespace
}  // namespace tangle::object_planning
