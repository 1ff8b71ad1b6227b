// Backend-agnostic tests of the CollisionWorld interface, run against each backend.
#include <fcl/fcl.h>
#include <gtest/gtest.h>

#include <functional>
#include <numbers>
#include <random>

#include "tangle/collision/CollisionWorld.h"
#include "tangle/collision/ContactTests.h"
#include "tangle/collision/MotionCheck.h"
#include "tangle/geometry/HoledPlate.h"
#include "tangle/geometry/ProceduralMeshes.h"
#include "tangle/geometry/SplitRing.h"

using namespace tangle;
using namespace tangle::collision;
using geometry::makePose;
using geometry::Pose;

namespace {

Pose at(double x, double y, double z) { return makePose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond::Identity()); }
Pose turned(double x, double y, double z, double angle, const Eigen::Vector3d& axis) {
  return makePose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())));
}

Shape meshShape(geometry::TriangleMesh mesh) {
  return Mesh{std::make_shared<const geometry::TriangleMesh>(std::move(mesh))};
}

using Factory = std::function<std::unique_ptr<CollisionWorld>()>;

class CollisionWorldTest : public ::testing::TestWithParam<Factory> {
 protected:
  std::unique_ptr<CollisionWorld> world = GetParam()();
};

}  // namespace

TEST_P(CollisionWorldTest, PrimitivePairs) {
  const BodyId box = world->addBody("box", Box{{0.2, 0.2, 0.2}}, at(0, 0, 0));
  const BodyId sphere = world->addBody("sphere", Sphere{0.05}, at(0.14, 0, 0));
  const BodyId capsule = world->addBody("capsule", Capsule{0.02, 0.2}, at(0.5, 0, 0));
  const BodyId cylinder = world->addBody("cylinder", Cylinder{0.03, 0.1}, at(0.5, 0, 0.2));
  EXPECT_TRUE(world->collide(box, sphere));  // 0.14 - 0.05 < 0.1
  world->setPose(sphere, at(0.16, 0, 0));
  EXPECT_FALSE(world->collide(box, sphere));
  EXPECT_FALSE(world->collide(capsule, cylinder));  // capsule top at 0.12, cylinder bottom at 0.15
  world->setPose(capsule, at(0.5, 0, 0.09));        // capsule top at 0.21
  EXPECT_TRUE(world->collide(capsule, cylinder));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  world->setPose(capsule, turned(0.5, 0, 0.12, std::numbers::pi / 2, x));  // lying along y, z in [0.10, 0.14]
  EXPECT_FALSE(world->collide(capsule, cylinder));
  world->setPose(capsule, turned(0.5, 0, 0.14, std::numbers::pi / 2, x));  // z in [0.12, 0.16]
  EXPECT_TRUE(world->collide(capsule, cylinder));
}

TEST_P(CollisionWorldTest, MeshAgainstPrimitivesAndMesh) {
  const BodyId card = world->addBody("card", meshShape(geometry::makeCard({})), at(0, 0, 0));
  const BodyId probe = world->addBody("probe", Sphere{0.005}, at(-0.035, 0, 0));  // in hole A's middle
  EXPECT_FALSE(world->collide(card, probe));
  world->setPose(probe, at(0, 0, 0));  // on the bridge
  EXPECT_TRUE(world->collide(card, probe));
  const BodyId ring = world->addBody("ring", meshShape(geometry::makeRing({})), at(0, 0, 0.1));
  EXPECT_FALSE(world->collide(card, ring));
  world->setPose(ring, at(0, 0, 0.0));  // lying in the card's plane
  EXPECT_TRUE(world->collide(card, ring));
}

TEST_P(CollisionWorldTest, AllowedMatrixAndEnabledFlags) {
  const BodyId a = world->addBody("a", Sphere{0.1}, at(0, 0, 0));
  const BodyId b = world->addBody("b", Sphere{0.1}, at(0.1, 0, 0));
  const BodyId c = world->addBody("c", Box{{0.1, 0.1, 0.1}}, at(1, 0, 0));
  ASSERT_TRUE(world->firstContact().has_value());
  EXPECT_EQ(world->firstContact(a)->b, b);
  AllowedCollisionMatrix acm;
  acm.setAllowed("a", "b");
  world->applyAllowedCollisionMatrix(acm);
  EXPECT_TRUE(world->allowed(a, b));
  EXPECT_FALSE(world->firstContact().has_value());
  EXPECT_TRUE(world->collide(a, b)) << "collide() ignores the matrix";
  acm.setAllowed("a", "b", false);
  world->applyAllowedCollisionMatrix(acm);
  EXPECT_TRUE(world->firstContact().has_value());
  world->setEnabled(b, false);
  EXPECT_FALSE(world->firstContact().has_value());
  world->setEnabled(b, true);
  world->setPose(c, at(0.1, 0, 0));
  acm.setAllowedAll("b");
  world->applyAllowedCollisionMatrix(acm);
  ASSERT_TRUE(world->firstContact().has_value());
  EXPECT_EQ(world->firstContact()->b, c);  // a-c still forbidden
}

// Static bodies (obstacles) are never checked against each other, but against every moving
// body; 10,000 overlapping static boxes and one moving sphere: the one contact is the sphere's.
TEST_P(CollisionWorldTest, StaticBodiesMeetOnlyMovingOnes) {
  std::vector<BodyId> boxes;
  for (int i = 0; i < 10000; ++i) {
    boxes.push_back(
        world->addBody("box" + std::to_string(i), Box{{0.02, 0.02, 0.02}}, at(0.01 * (i % 100), 0.01 * (i / 100), 0)));
    world->setStatic(boxes.back(), true);
  }
  EXPECT_TRUE(world->allowed(boxes[0], boxes[1]));
  EXPECT_FALSE(world->firstContact().has_value()) << "overlapping static boxes are no contact";
  const BodyId probe = world->addBody("probe", Sphere{0.005}, at(0.5, 0.5, 0.5));
  EXPECT_FALSE(world->firstContact().has_value());
  world->setPose(probe, at(0.505, 0.505, 0));
  ASSERT_TRUE(world->firstContact().has_value());
  EXPECT_EQ(world->firstContact()->b, probe);
  EXPECT_TRUE(world->firstContact(probe).has_value());
  const auto copy = world->clone();
  EXPECT_TRUE(copy->allowed(boxes[0], boxes[1]));
  ASSERT_TRUE(copy->firstContact().has_value());
  EXPECT_EQ(copy->firstContact()->b, probe);
  world->setStatic(boxes[0], false);  // moving again: it meets its static neighbours
  EXPECT_FALSE(world->allowed(boxes[0], boxes[1]));
  EXPECT_EQ(world->firstContact()->a, boxes[0]);
}

TEST_P(CollisionWorldTest, DistanceBetweenSpheresAndBoxes) {
  const BodyId a = world->addBody("a", Sphere{0.1}, at(0, 0, 0));
  const BodyId b = world->addBody("b", Sphere{0.2}, at(1, 0, 0));
  EXPECT_NEAR(world->distance(a, b).distance, 0.7, 1e-6);
  const BodyId box = world->addBody("box", Box{{0.2, 0.2, 0.2}}, at(0, 0.5, 0));
  EXPECT_NEAR(world->distance(a, box).distance, 0.3, 1e-6);
  const BodyId card = world->addBody("card", meshShape(geometry::makeCard({})), at(0, 0, 0.5));
  const BodyId sphere = world->addBody("probe", Sphere{0.01}, at(0, 0, 0.5 + 0.05));
  EXPECT_NEAR(world->distance(card, sphere).distance, 0.05 - 0.002 - 0.01, 1e-6);
}

TEST_P(CollisionWorldTest, NamesAndCloneKeepOwnPoses) {
  const BodyId a = world->addBody("a", Sphere{0.1}, at(0, 0, 0));
  world->addBody("b", Sphere{0.1}, at(0.15, 0, 0));
  EXPECT_THROW(world->addBody("a", Sphere{0.1}, at(0, 0, 0)), std::invalid_argument);
  EXPECT_EQ(world->require("b"), 1u);
  EXPECT_THROW((void)world->require("zzz"), std::out_of_range);
  auto copy = world->clone();
  copy->setPose(a, at(-1, 0, 0));
  EXPECT_TRUE(world->firstContact().has_value());
  EXPECT_FALSE(copy->firstContact().has_value());
  EXPECT_EQ(copy->name(1), "b");
}

TEST(MotionCheckOrder, VisitsEveryStateOnceEndFirst) {
  for (std::size_t n : {1u, 2u, 3u, 7u, 8u, 33u, 100u}) {
    std::vector<int> seen(n + 1, 0);
    std::vector<double> order;
    const auto result = checkDiscretized(n, [&](double t) {
      ++seen[static_cast<std::size_t>(std::lround(t * static_cast<double>(n)))];
      order.push_back(t);
      return false;
    });
    EXPECT_TRUE(result.valid);
    EXPECT_EQ(result.states_checked, n);
    EXPECT_EQ(seen[0], 0) << "the start is not checked";
    for (std::size_t k = 1; k <= n; ++k) EXPECT_EQ(seen[k], 1) << "n=" << n << " k=" << k;
    EXPECT_DOUBLE_EQ(order.front(), 1.0);
  }
}

// Thin features must not be tunnelled at the default resolution: a fast motion clean
// through them must be reported as invalid, whatever the offset of the discretisation.
TEST_P(CollisionWorldTest, NoTunnellingThroughFourMillimetrePlate) {
  world->addBody("plate", Box{{0.5, 0.5, 0.004}}, at(0, 0, 0));
  const BodyId grain = world->addBody("grain", Sphere{0.0001}, at(0, 0, 1));  // almost a point
  const BodyId rod = world->addBody("rod", Capsule{0.0005, 0.2}, at(0, 0, 1));
  MotionCheckSettings settings;  // default resolution
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(0.0, 0.01);
  for (int i = 0; i < 200; ++i) {
    const double z0 = 0.3 + offset(rng), z1 = -0.3 - offset(rng);
    const double x = offset(rng) * 10 - 0.05;
    EXPECT_FALSE(checkMotion(*world, grain, at(x, 0, z0), at(x, 0.01, z1), settings).valid) << i;
  }
  // A thin rod lying almost flat, tilting while it drops through the plate: its ends move
  // by rotation as well as translation.
  const double flat = std::numbers::pi / 2;
  world->setEnabled(grain, false);
  for (int i = 0; i < 50; ++i) {
    const double shift = offset(rng);
    const Pose from = turned(0, 0, 0.03 + shift, flat - 0.2, Eigen::Vector3d::UnitY());
    const Pose to = turned(0, 0, -0.03 - shift, flat + 0.2, Eigen::Vector3d::UnitY());
    world->setPose(rod, from);
    ASSERT_FALSE(world->firstContact(rod).has_value());
    EXPECT_FALSE(checkMotion(*world, rod, from, to, settings).valid) << i;
  }
}

TEST_P(CollisionWorldTest, NoTunnellingThroughFiveMillimetreWire) {
  // The ring's wire (2.5 mm radius) as an obstacle, and a thin plate moving through it.
  world->addBody("wire", Cylinder{0.0025, 0.5}, turned(0, 0, 0, std::numbers::pi / 2, Eigen::Vector3d::UnitX()));
  const BodyId plate = world->addBody("plate", Box{{0.05, 0.05, 0.0002}}, at(0, 0, 0.2));
  const BodyId grain = world->addBody("grain", Sphere{0.0001}, at(0, 0, 0.2));
  world->setEnabled(grain, false);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(-0.002, 0.002);
  for (int i = 0; i < 200; ++i) {
    const double x = offset(rng);
    EXPECT_FALSE(checkMotion(*world, plate, at(x, 0, 0.2), at(x + offset(rng), 0, -0.2)).valid) << i;
  }
  world->setEnabled(plate, false);
  world->setEnabled(grain, true);
  for (int i = 0; i < 200; ++i) {
    const double x = offset(rng) * 0.5;  // through the wire's core
    EXPECT_FALSE(checkMotion(*world, grain, at(x, 0, 0.2 + offset(rng)), at(x, 0, -0.2)).valid) << i;
  }
}

TEST_P(CollisionWorldTest, RingCannotTunnelThroughCard) {
  const BodyId card = world->addBody("card", meshShape(geometry::makeCard({})), at(0, 0, 0));
  (void)card;
  const BodyId ring = world->addBody("ring", meshShape(geometry::makeRing({})), at(0, 0, 0.1));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int i = 0; i < 100; ++i) {
    // The ring flat over the card's solid middle, moving straight through it, turning a little.
    const Pose from = turned(0.01 * u(rng), 0.02 * u(rng), 0.06, 0.3 * u(rng), Eigen::Vector3d(u(rng), u(rng), 5));
    const Pose to = turned(0.01 * u(rng), 0.02 * u(rng), -0.06, 0.3 * u(rng), Eigen::Vector3d(u(rng), u(rng), 5));
    world->setPose(ring, from);
    if (world->firstContact(ring)) continue;
    world->setPose(ring, to);
    if (world->firstContact(ring)) continue;
    ++checked;
    EXPECT_FALSE(checkMotion(*world, ring, from, to).valid) << i;
  }
  EXPECT_GT(checked, 80);
}

TEST_P(CollisionWorldTest, CoarseResolutionDoesTunnel) {
  // The control experiment: the same plate motion at 5 cm resolution is missed, which is
  // what makes the default resolution matter.
  world->addBody("plate", Box{{0.5, 0.5, 0.004}}, at(0, 0, 0));
  const BodyId grain = world->addBody("grain", Sphere{0.0001}, at(0, 0, 1));
  EXPECT_TRUE(checkMotion(*world, grain, at(0, 0, 0.075), at(0, 0, -0.075), {0.05}).valid);
  EXPECT_FALSE(checkMotion(*world, grain, at(0, 0, 0.075), at(0, 0, -0.075)).valid);
}

TEST(JointMotion, ResolutionBoundsEveryJoint) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(3), b(3);
  b << 0.1, -0.5, 0.2;
  double largest_step = 0;
  Eigen::VectorXd previous = a;
  std::vector<Eigen::VectorXd> states;
  const auto result = checkJointMotion(a, b, 0.01, [&](const Eigen::VectorXd& q) {
    states.push_back(q);
    return false;
  });
  EXPECT_TRUE(result.valid);
  EXPECT_EQ(states.size(), 50u);
  std::sort(states.begin(), states.end(), [](const auto& x, const auto& y) { return x[1] > y[1]; });
  for (const auto& q : states) {
    largest_step = std::max(largest_step, (q - previous).cwiseAbs().maxCoeff());
    previous = q;
  }
  EXPECT_LE(largest_step, 0.01 + 1e-12);
  // An invalid band in the middle is found.
  const auto hit = checkJointMotion(a, b, 0.01, [](const Eigen::VectorXd& q) { return q[1] < -0.24 && q[1] > -0.26; });
  EXPECT_FALSE(hit.valid);
  EXPECT_NEAR(hit.invalid_at, 0.5, 0.03);
}

INSTANTIATE_TEST_SUITE_P(Fcl, CollisionWorldTest,
                         ::testing::Values(Factory([] { return makeFclCollisionWorld(); }), Factory([] {
                                             return makeFclCollisionWorld(std::make_shared<ContactTests>());
                                           })));

namespace {
ExactContact alwaysTouching(const Shape&, const geometry::Pose&, const Shape&, const geometry::Pose&) noexcept {
  return ExactContact::Collision;
}
double farAway(const Shape&, const Eigen::Vector3d&) noexcept { return 1e9; }
}  // namespace

// The table decides the pairs it has an entry for, in either order of the bodies; the
// others go to FCL. Two spheres 1 mm apart whose boxes overlap: FCL says free.
TEST(ContactTests, ARegisteredPairTestDecidesThePairInBothOrders) {
  auto tests = std::make_shared<ContactTests>();
  tests->addPairTest(shapeKind<Sphere>(), shapeKind<Box>(), alwaysTouching);
  auto world = makeFclCollisionWorld(tests);
  const BodyId s = world->addBody("s", Sphere{0.05}, makePose({0, 0, 0}, Eigen::Quaterniond::Identity()));
  const BodyId t = world->addBody("t", Sphere{0.05}, makePose({0.101, 0, 0}, Eigen::Quaterniond::Identity()));
  const BodyId b =
      world->addBody("b", Box{{0.1, 0.1, 0.1}}, makePose({0.0, 0.0, 0.09}, Eigen::Quaterniond::Identity()));
  EXPECT_FALSE(world->collide(s, t));          // no entry: FCL
  EXPECT_TRUE(world->collide(s, b));           // the entry, sphere first
  EXPECT_TRUE(world->collide(b, s));           // the entry, box first
  EXPECT_TRUE(world->clone()->collide(b, s));  // clones share the table
  // A distance bound that proves every body far away makes every pair free.
  auto far = std::make_shared<ContactTests>();
  far->addDistanceBound(shapeKind<Box>(), farAway);
  auto free_world = makeFclCollisionWorld(far);
  const BodyId fs = free_world->addBody("s", Sphere{0.05}, makePose({0, 0, 0}, Eigen::Quaterniond::Identity()));
  const BodyId fb = free_world->addBody("b", Box{{0.1, 0.1, 0.1}}, makePose({0, 0, 0}, Eigen::Quaterniond::Identity()));
  EXPECT_FALSE(free_world->collide(fs, fb));
  EXPECT_THROW(makeFclCollisionWorld(nullptr), std::invalid_argument);
  EXPECT_THROW(tests->addPairTest(kShapeKinds, 0, alwaysTouching), std::invalid_argument);
}

// The split_ring_plate plug-in's table decides the ring-plate pair, the general table leaves it
// to FCL: the ring through a hole is free by the exact test and by FCL's meshes alike, and the
// plug-in changes no answer there.
TEST(ContactTests, TheRingPlatePluginDecidesThePairTheGeneralTableDoesNot) {
  const geometry::RingParams ring;
  const geometry::CardParams card;
  const geometry::Pose through =
      makePose({card.holes[0].center.x() - ring.major_radius, 0, 0},
               Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitX())));
  const auto with_plugin = contactTestsWith({"split_ring_plate"});
  for (const auto& tests :
       {with_plugin, defaultContactTests(), std::shared_ptr<const ContactTests>(std::make_shared<ContactTests>())}) {
    auto world = makeFclCollisionWorld(tests);
    const BodyId r = world->addBody("ring", makeSplitRing(ring), through);
    const BodyId c = world->addBody("card", makeHoledPlate(card), geometry::Pose::Identity());
    EXPECT_FALSE(world->collide(r, c));
    world->setPose(r,
                   makePose({0, 0, 0}, Eigen::Quaterniond::Identity()));  // the ring's wire through the card's bridge
    EXPECT_TRUE(world->collide(r, c));
  }
  const auto ring_shape = makeSplitRing(ring);
  const auto card_shape = makeHoledPlate(card);
  EXPECT_NE(with_plugin->test(ring_shape, through, 0.04, card_shape, geometry::Pose::Identity(), 0.1),
            ExactContact::Unknown);
  EXPECT_EQ(defaultContactTests()->test(ring_shape, through, 0.04, card_shape, geometry::Pose::Identity(), 0.1),
            ExactContact::Unknown);
  EXPECT_EQ(contactTestsWith({}), defaultContactTests());
  try {
    (void)contactTestsWith({"split_ring_plate", "no_such_plugin"});
    ADD_FAILURE() << "an unknown plug-in was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'no_such_plugin' (known: split_ring_plate)"), std::string::npos) << e.what();
  }
}

// The FCL backend's primitive-against-mesh test (its own box for the primitive, not FCL's fit)
// and its primitive pairs (apart when their own boxes are) answer as fcl::collide does: every
// primitive kind against the card and the ring meshes and against each other, at random poses
// around them, many touching and many not.
TEST(FclCollisionWorld, PrimitivesAgainstMeshesAndPrimitivesAnswerAsFclCollide) {
  const auto card = std::make_shared<const geometry::TriangleMesh>(geometry::makeCard({}));
  const auto ring = std::make_shared<const geometry::TriangleMesh>(geometry::makeRing({}));
  auto bvh = [](const geometry::TriangleMesh& m) {
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> triangles;
    for (const auto& t : m.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(m.vertices.size()));
    model->addSubModel(m.vertices, triangles);
    model->endModel();
    model->computeLocalAABB();
    return model;
  };
  const std::vector<std::pair<Shape, std::shared_ptr<fcl::CollisionGeometryd>>> primitives{
      {Box{{0.03, 0.01, 0.05}}, std::make_shared<fcl::Boxd>(0.03, 0.01, 0.05)},
      {Sphere{0.012}, std::make_shared<fcl::Sphered>(0.012)},
      {Cylinder{0.008, 0.06}, std::make_shared<fcl::Cylinderd>(0.008, 0.06)},
      {Capsule{0.006, 0.04}, std::make_shared<fcl::Capsuled>(0.006, 0.04)}};
  // fcl::collide's own answer for the two objects placed at the two poses.
  auto fclAnswer = [](fcl::CollisionObjectd& a, const Pose& pa, fcl::CollisionObjectd& b, const Pose& pb) {
    a.setTransform(pa.rotation(), pa.translation());
    b.setTransform(pb.rotation(), pb.translation());
    a.computeAABB();
    b.computeAABB();
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&a, &b, request, result);
    return result.isCollision();
  };
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> coord(-0.07, 0.07), angle(-std::numbers::pi, std::numbers::pi);
  int touching = 0, apart = 0;
  for (const auto& mesh : {card, ring}) {
    const auto reference = bvh(*mesh);
    for (const auto& [shape, fcl_shape] : primitives) {
      auto world = makeFclCollisionWorld();
      const BodyId m = world->addBody("mesh", meshShape(*mesh), at(0.01, -0.02, 0.03));
      const BodyId p = world->addBody("primitive", shape, at(0, 0, 0));
      fcl::CollisionObjectd om(reference), op(fcl_shape);
      for (int trial = 0; trial < 300; ++trial) {
        const Pose mesh_pose =
            turned(coord(rng), coord(rng), coord(rng), angle(rng), Eigen::Vector3d(coord(rng), coord(rng), 1.0));
        const Pose pose = turned(coord(rng) * 0.6, coord(rng) * 0.6, coord(rng) * 0.3, angle(rng),
                                 Eigen::Vector3d(1.0, coord(rng), coord(rng)));
        world->setPose(m, mesh_pose);
        world->setPose(p, mesh_pose * pose);
        const bool expected = fclAnswer(om, mesh_pose, op, mesh_pose * pose);
        EXPECT_EQ(world->collide(m, p), expected) << kindName(shape) << " trial " << trial;
        EXPECT_EQ(world->collide(p, m), expected) << kindName(shape) << " trial " << trial;
        (expected ? touching : apart) += 1;
      }
    }
  }
  for (std::size_t i = 0; i < primitives.size(); ++i)
    for (std::size_t j = i; j < primitives.size(); ++j) {
      auto world = makeFclCollisionWorld();
      const BodyId a = world->addBody("a", primitives[i].first, at(0, 0, 0));
      const BodyId b = world->addBody("b", primitives[j].first, at(0, 0, 0));
      fcl::CollisionObjectd oa(primitives[i].second), ob(primitives[j].second);
      for (int trial = 0; trial < 300; ++trial) {
        const Pose pa = turned(coord(rng) * 0.3, coord(rng) * 0.3, coord(rng) * 0.3, angle(rng),
                               Eigen::Vector3d(coord(rng), 1.0, coord(rng)));
        const Pose pb = turned(coord(rng) * 0.3, coord(rng) * 0.3, coord(rng) * 0.3, angle(rng),
                               Eigen::Vector3d(1.0, coord(rng), coord(rng)));
        world->setPose(a, pa);
        world->setPose(b, pb);
        const bool expected = fclAnswer(oa, pa, ob, pb);
        EXPECT_EQ(world->collide(a, b), expected)
            << kindName(primitives[i].first) << "-" << kindName(primitives[j].first) << " trial " << trial;
        (expected ? touching : apart) += 1;
      }
    }
  EXPECT_GT(touching, 1000);
  EXPECT_GT(apart, 1000);
}

// The world's boxes are each shape's own box turned with it (tighter than the box of its
// bounding sphere): they still hold the shape, so no pair within a margin is said apart. Every
// kind of shape against every kind, the meshes as planes with holes and rings, 200 random
// poses each: wherever FCL's distance is at most the margin, mayBeWithin says so, also with the
// margin just above that distance; and the boxes do reject pairs that the spheres' would not.
TEST(FclCollisionWorld, TheShapesBoxesHoldThem) {
  const std::vector<std::pair<std::string, Shape>> shapes{{"box", Box{{0.03, 0.01, 0.05}}},
                                                          {"sphere", Sphere{0.012}},
                                                          {"cylinder", Cylinder{0.008, 0.09}},
                                                          {"capsule", Capsule{0.006, 0.04}},
                                                          {"card", meshShape(geometry::makeCard({}))},
                                                          {"ring", meshShape(geometry::makeRing({}))}};
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> coord(-0.08, 0.08), angle(-std::numbers::pi, std::numbers::pi);
  int near = 0, sphere_boxes_only = 0;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = i; j < shapes.size(); ++j) {
      auto world = makeFclCollisionWorld();
      const BodyId a = world->addBody("a", shapes[i].second, at(0, 0, 0));
      const BodyId b = world->addBody("b", shapes[j].second, at(0, 0, 0));
      for (int trial = 0; trial < 200; ++trial) {
        const Pose pa =
            turned(coord(rng), coord(rng), coord(rng), angle(rng), Eigen::Vector3d(coord(rng), 1.0, coord(rng)));
        const Pose pb =
            turned(coord(rng), coord(rng), coord(rng), angle(rng), Eigen::Vector3d(1.0, coord(rng), coord(rng)));
        world->setPose(a, pa);
        world->setPose(b, pb);
        const double d = std::max(0.0, world->distance(a, b).distance);
        const std::string what = shapes[i].first + " and " + shapes[j].first + ", trial " + std::to_string(trial) +
                                 ", " + std::to_string(d) + " m apart";
        EXPECT_TRUE(world->mayBeWithin(a, b, d * 1.0001 + 1e-9)) << what;
        for (double margin : {0.0, 0.002, 0.02})
          if (d <= margin) {
            ++near;
            EXPECT_TRUE(world->mayBeWithin(a, b, margin)) << what << ", margin " << margin;
          }
        // What the box of the bounding sphere would have said (FCL's), for the count.
        const double gap = (pa.translation() - pb.translation()).cwiseAbs().maxCoeff() - world->boundingRadius(a) -
                           world->boundingRadius(b);
        if (gap <= 0.002 && !world->mayBeWithin(a, b, 0.002)) ++sphere_boxes_only;
      }
    }
  EXPECT_GT(near, 500) << "the poses bring many pairs near";
  EXPECT_GT(sphere_boxes_only, 100) << "the shapes' own boxes reject pairs the spheres' boxes keep";
}
