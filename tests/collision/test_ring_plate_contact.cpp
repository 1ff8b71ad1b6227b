// The exact ring-plate test against FCL's mesh-mesh test, and the plate's distance function.
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "tangle/collision/CollisionWorld.h"
#include "tangle/plugins/split_ring/RingPlateContact.h"

using namespace tangle;
using namespace tangle::collision;

TEST(PlateSignedDistance, KnownPoints) {
  const geometry::CardParams card;  // 160 x 80 x 4 mm, holes r 12 mm at x = +-35 mm
  EXPECT_NEAR(geometry::signedDistance(card, {0, 0, 0.01}), 0.008, 1e-12);    // above the bridge
  EXPECT_NEAR(geometry::signedDistance(card, {0, 0, 0}), -0.002, 1e-12);      // inside, nearest face
  EXPECT_NEAR(geometry::signedDistance(card, {-0.035, 0, 0}), 0.012, 1e-12);  // hole centre
  EXPECT_NEAR(geometry::signedDistance(card, {-0.035, 0, 0.003}), std::hypot(0.012, 0.001), 1e-12);  // over the rim
  EXPECT_NEAR(geometry::signedDistance(card, {0.1, 0, 0}), 0.02, 1e-12);  // beyond the short edge
  EXPECT_NEAR(geometry::signedDistance(card, {0.09, 0.05, 0.012}), std::sqrt(0.01 * 0.01 * 3), 1e-12);  // corner
}

namespace {

// Poses whose ring centre is within a few centimetres of the card: every kind of contact.
std::vector<geometry::Pose> posesNearCard(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<geometry::Pose> poses;
  for (int i = 0; i < count; ++i)
    poses.push_back(
        geometry::makePose(Eigen::Vector3d(0.09 * u(rng), 0.06 * u(rng), 0.04 * u(rng)),
                           Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized())));
  return poses;
}

// Smallest distance from the true ring (torus segment) to the plate, sampled densely:
// used to show that disagreements are contacts within the meshes' faceting tolerance.
double ringClearance(const geometry::RingParams& ring, const geometry::Pose& pose, const geometry::CardParams& card) {
  double best = 1e9;
  const double phi0 = ring.gap_angle / 2, arc = 2 * std::numbers::pi - ring.gap_angle;
  for (int i = 0; i <= 20000; ++i) {
    const double phi = phi0 + arc * i / 20000.0;
    const Eigen::Vector3d c =
        pose * Eigen::Vector3d(ring.major_radius * std::cos(phi), ring.major_radius * std::sin(phi), 0);
    best = std::min(best, geometry::signedDistance(card, c) - ring.minor_radius);
  }
  return best;
}

}  // namespace

TEST(RingPlateContact, AgreesWithFclMeshTestUpToFaceting) {
  const geometry::RingParams ring;
  const geometry::CardParams card;
  auto exact = makeFclCollisionWorld();  // SplitRing x HoledPlate: the exact path
  const BodyId er = exact->addBody("ring", makeSplitRing(ring), geometry::Pose::Identity());
  const BodyId ec = exact->addBody("card", makeHoledPlate(card), geometry::Pose::Identity());
  auto meshes = makeFclCollisionWorld();  // the same meshes as plain Mesh shapes: FCL only
  const BodyId mr = meshes->addBody("ring", Mesh{makeSplitRing(ring).mesh}, geometry::Pose::Identity());
  const BodyId mc = meshes->addBody("card", Mesh{makeHoledPlate(card).mesh}, geometry::Pose::Identity());

  int disagreements = 0, unknown = 0, collisions = 0;
  const auto poses = posesNearCard(42, 20000);
  for (const auto& pose : poses) {
    exact->setPose(er, pose);
    meshes->setPose(mr, pose);
    const bool a = exact->collide(er, ec);
    const bool b = meshes->collide(mr, mc);
    collisions += a;
    unknown += ringPlateContact(ring, pose, card, geometry::Pose::Identity()) == ExactContact::Unknown;
    if (a != b) {
      ++disagreements;
      // The mesh is inscribed in the true ring (12-gon wire: 0.085 mm inside) and its holes
      // are inscribed polygons too: only grazing contacts may differ.
      EXPECT_LT(std::abs(ringClearance(ring, pose, card)), 0.0002) << "exact " << a << " mesh " << b;
    }
  }
  EXPECT_GT(collisions, 5000);
  EXPECT_LT(disagreements, 200) << "more than 1 % of the poses disagree";
  EXPECT_LT(unknown, 400) << "the mesh fallback should be rare";
  std::printf("[ stats    ] %d poses: %d in collision, %d disagree with FCL's meshes, %d sent to FCL\n",
              static_cast<int>(poses.size()), collisions, disagreements, unknown);
}

TEST(RingPlateContact, CardEdgeSitsInTheGapOnlyWhenAligned) {
  // The narrow passage: the card's short edge poked 3 mm into the ring's missing arc.
  // Ring x (the gap) points at the card (-x), the ring's tangent at the gap along the
  // card's thickness (z), so the 4 mm card sits between the 9.1 mm-apart end caps.
  const geometry::RingParams ring;
  const geometry::CardParams card;
  auto world = makeFclCollisionWorld();
  const BodyId r = world->addBody("ring", makeSplitRing(ring), geometry::Pose::Identity());
  const BodyId c = world->addBody("card", makeHoledPlate(card), geometry::Pose::Identity());
  geometry::Pose pose = geometry::Pose::Identity();
  pose.linear() << -1, 0, 0, 0, 0, 1, 0, 1, 0;  // columns: ring x -> -x, ring y -> z, ring z -> y
  pose.translation() = Eigen::Vector3d(0.08 - 0.003 + ring.major_radius, 0.0, 0.0);
  world->setPose(r, pose);
  EXPECT_FALSE(world->collide(r, c)) << "aligned: the card passes the gap";
  for (double shift : {0.0025, -0.0025}) {
    geometry::Pose moved = pose;
    moved.translation().z() += shift;  // toward one end cap
    world->setPose(r, moved);
    EXPECT_TRUE(world->collide(r, c)) << "shifted by " << shift;
  }
  geometry::Pose turned = pose;
  turned.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()).toRotationMatrix() * pose.linear();
  world->setPose(r, turned);
  EXPECT_TRUE(world->collide(r, c)) << "turned 34 deg: the card no longer fits the gap";
}

// A ring called more than `margin` from the plate stays clear of it however it moves by less
// than that: every pose shifted by up to the margin (translation, and a turn about its centre
// that moves no ring point farther) is free by the exact test; the test is not vacuous.
TEST(RingPlateContact, SeparatedRingsStayFreeWithinTheMargin) {
  const geometry::RingParams ring;
  const geometry::CardParams card;
  const geometry::Pose plate = geometry::Pose::Identity();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double margin = 0.003;
  const double reach = ring.major_radius + ring.minor_radius;  // a turn of w moves no ring point more than w * reach
  int separated = 0, near = 0;
  for (const auto& pose : posesNearCard(31, 3000)) {
    if (!ringPlateSeparated(ring, pose, card, plate, margin)) {
      ++near;
      continue;
    }
    ++separated;
    EXPECT_GT(ringClearance(ring, pose, card), margin * 0.999);
    for (int k = 0; k < 5; ++k) {
      const Eigen::Vector3d shift = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 0.5 * margin;
      const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      geometry::Pose moved = pose;
      moved.translation() += shift;
      moved.linear() = Eigen::AngleAxisd(0.49 * margin / reach, axis) * pose.linear();
      EXPECT_NE(ringPlateContact(ring, moved, card, plate), ExactContact::Collision);
    }
  }
  EXPECT_GT(separated, 300);
  EXPECT_GT(near, 300);
}
