// The builder's samplers: what each promises, and the general set serving objects that are
// not a split ring.
#include <gtest/gtest.h>

#include <fstream>

#include "../TempDir.h"
#include "tangle/geometry/ProceduralMeshes.h"
#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/plugins/split_ring/RingThreading.h"
#include "tangle/plugins/split_ring/SplitRingSampling.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;
using namespace tangle::object_planning;

namespace {

const std::filesystem::path kDir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";
const std::filesystem::path kKeychain = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/keychain";

geometry::Pose at(double x, double y, double z, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return geometry::makePose({x, y, z}, q);
}

// A peg (a capsule of 10.8 mm radius, 72 mm long) and a card with one hole of 12 mm: the peg
// passes only nearly aligned with the hole's axis, 1.2 mm of play. Nothing here is a split ring.
std::shared_ptr<const scene::Scene> pegScene(const test::TempDir& dir) {
  std::ofstream(dir / "scene.yaml") << R"(format: tangle-scene
version: 1
name: peg_card
reference_frame: card
obstacles:
  - name: card
    fixture: true
    shape: {type: card, width: 0.16, height: 0.08, thickness: 0.004, holes: [{center: [-0.035, 0.0], radius: 0.012}]}
object:
  name: peg
  shape: {type: capsule, radius: 0.0108, length: 0.05}
)";
  return scene::loadScene(dir / "scene.yaml");
}

const Eigen::Quaterniond kLying(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()));

AutoBuildReport build(Roadmap& r, const scene::Scene& scene, ObjectSpace& space, const ServeRequest& request,
                      const AutoBuildSettings& settings) {
  const scene::Scene padded = withPaddedObject(scene, settings.certify_padding);
  ObjectSpace certify(padded, Obstacles::Fixtures);
  return buildRoadmapAutomatically(r, space, certify, scene, {request}, settings);
}

Roadmap emptyRoadmap(const scene::Scene& scene, ObjectSpace& space) {
  return Roadmap(RoadmapProvenance{geometryFingerprint(scene, space.settings().resolution), fixturePoses(scene),
                                   scene.reference_frame, space.settings().resolution, space.objectRadius(), ""});
}

}  // namespace

// The samplers are what the scene declares (sampling: {plugin: ...}), its parameters read from
// the declaration and checked against the plug-in's; a scene that declares none, a split ring
// or not, gets the general ones.
TEST(PassageSamplers, TheChoiceIsWhatTheSceneDeclares) {
  const auto ring_scene = scene::loadScene(kDir / "scene.yaml");
  ASSERT_TRUE(ring_scene->sampling.has_value());
  EXPECT_EQ(ring_scene->sampling->plugin, "split_ring_threading");
  AutoBuildSettings settings;
  EXPECT_EQ(choosePassageSampling(*ring_scene, settings).name, "split ring threading plates");
  settings.sampling = "general";
  EXPECT_EQ(choosePassageSampling(*ring_scene, settings).name, "general");
  settings.sampling = "bogus";
  EXPECT_THROW((void)choosePassageSampling(*ring_scene, settings), std::invalid_argument);
  test::TempDir dir;
  const auto peg = pegScene(dir);
  EXPECT_EQ(choosePassageSampling(*peg, AutoBuildSettings{}).name, "general");
  EXPECT_THROW((void)ringPassageSampling(*peg, {}, {}), std::invalid_argument);
  // A plate (the key) on a fixed split ring (the key ring): the same threading, seen from the plate.
  const auto keychain = scene::loadScene(kKeychain / "scene.yaml");
  EXPECT_EQ(choosePassageSampling(*keychain, AutoBuildSettings{}).name, "plate threaded on a fixed split ring");

  // The same ring scene without the declaration: the general samplers.
  auto undeclared = *ring_scene;
  undeclared.sampling.reset();
  EXPECT_EQ(choosePassageSampling(undeclared, AutoBuildSettings{}).name, "general");

  // Parameters: the declared values over the defaults (a share of 0 leaves that sampler's draws
  // to uniform sampling), unknown names and values out of range refused, naming them.
  auto declared = *ring_scene;
  declared.sampling->parameters["crossing"] = 0.0;
  const auto with = choosePassageSampling(declared, AutoBuildSettings{});
  double shares = 0.0;
  for (const auto& w : with.samplers) shares += w.share;
  const auto base = choosePassageSampling(*ring_scene, AutoBuildSettings{});
  double base_shares = 0.0;
  for (const auto& w : base.samplers) base_shares += w.share;
  EXPECT_NEAR(base_shares - shares, RingSamplerShares{}.crossing, 1e-12);
  auto message = [](const scene::Scene& scene, const AutoBuildSettings& s) {
    try {
      (void)choosePassageSampling(scene, s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  declared.sampling->parameters["wobble"] = 0.1;
  EXPECT_NE(message(declared, {}).find("no parameter 'wobble'"), std::string::npos) << message(declared, {});
  declared.sampling->parameters.erase("wobble");
  AutoBuildSettings over;
  over.sampler_parameters["straddle"] = 1.5;
  EXPECT_NE(message(declared, over).find("--sampler-param straddle"), std::string::npos) << message(declared, over);
  declared.sampling->plugin = "moebius";
  EXPECT_NE(message(declared, {}).find("no sampler plug-in named 'moebius'"), std::string::npos);
  EXPECT_NE(message(declared, {}).find("scene.yaml:"), std::string::npos) << "the message names the file";
  EXPECT_NE(message(*peg, over).find("declares no sampler plug-in"), std::string::npos);
}

// With the ring fixed and the plate moving, the samplers draw the ring against the plate: every
// crossing sample has the ring's centreline through the plate's plane; many are free and on the
// ring (its centreline through the hole), far more than uniform poses near the ring; a walk
// from the hang keeps the key on the ring while it stays free.
TEST(PassageSamplers, APlateOnAFixedRingIsSampledInThreadingCoordinates) {
  const auto scene = scene::loadScene(kKeychain / "scene.yaml");
  ObjectSpace space(*scene, Obstacles::Fixtures);
  const auto& ring_fixture = *scene->findObstacle("keyring");
  const geometry::Pose ring_pose = scene->referencePose().inverse(Eigen::Isometry) * ring_fixture.pose;
  const RingThreading against_plate(
      std::get<collision::SplitRing>(ring_fixture.shape.shape).params,
      {{geometry::Pose::Identity(), std::get<collision::HoledPlate>(scene->object.shape.shape).params}});
  auto ringInPlate = [&](const geometry::Pose& object) {
    return geometry::Pose(object.inverse(Eigen::Isometry) * ring_pose);
  };
  // On the ring: its centreline passes through the plate's hole.
  const auto& hole = std::get<collision::HoledPlate>(scene->object.shape.shape).params.holes.at(0);
  auto onTheRing = [&](const geometry::Pose& object) {
    const auto t = against_plate.threading(ringInPlate(object));
    return t && ((t->a - hole.center).norm() < hole.radius || (t->b - hole.center).norm() < hole.radius);
  };
  const auto sampling = ringPassageSampling(*scene, {}, {});
  const PoseSampler* crossing = nullptr;
  for (const auto& w : sampling.samplers)
    if (std::string(w.sampler->name()) == "crossing") crossing = w.sampler.get();
  ASSERT_NE(crossing, nullptr);
  Roadmap r = emptyRoadmap(*scene, space);
  const geometry::Pose hung = scene->referencePose().inverse(Eigen::Isometry) * scene->worldPose("hung");
  ASSERT_TRUE(space.isValid(hung));
  r.addVertex(hung);
  const SamplingContext context{r, space, [] { return std::size_t{0}; }};
  std::mt19937 rng(5);
  int free = 0, uniform_free = 0;
  const auto uniform = uniformSampler();
  for (int i = 0; i < 2000; ++i) {
    const auto pose = crossing->sample(rng, context);
    ASSERT_TRUE(pose.has_value());
    ASSERT_TRUE(against_plate.threading(ringInPlate(*pose)).has_value())
        << "sample " << i << " does not cross the plate's plane";
    free += space.isValid(*pose) && onTheRing(*pose) ? 1 : 0;
    // Uniform poses within the ring's reach, for comparison.
    geometry::Pose near = *uniform->sample(rng, context);
    std::uniform_real_distribution<double> within(-0.03, 0.03);
    near.translation() = ring_pose.translation() + Eigen::Vector3d(within(rng), within(rng), within(rng));
    uniform_free += space.isValid(near) && onTheRing(near) ? 1 : 0;
  }
  EXPECT_GT(free, 100) << "of 2000 crossing samples";
  EXPECT_GT(free, 5 * std::max(uniform_free, 1))
      << "free on the ring: crossing " << free << ", uniform near the ring " << uniform_free;
  int steps = 0;
  for (int walk = 0; walk < 50; ++walk) {
    const WalkStep step = sampling.walk->start(hung, rng);
    geometry::Pose at = hung;
    for (int k = 0; k < 30; ++k) {
      const auto next = step(at);
      if (!next || !space.isValid(*next)) break;
      EXPECT_TRUE(onTheRing(*next)) << "a free walk step off the ring";
      EXPECT_LT((next->translation() - at.translation()).norm(), 0.02) << "a walk step is small";
      at = *next;
      ++steps;
    }
  }
  EXPECT_GT(steps, 100) << "free walk steps from the hang";
}

// Each sampler's poses are what it says: the Gaussian's and the contact sampler's are free,
// the contact sampler's near a fixture, the bridge's free between two colliding poses.
TEST(PassageSamplers, SamplesKeepTheirPromises) {
  test::TempDir dir;
  const auto scene = pegScene(dir);
  ObjectSpace space(*scene, Obstacles::Fixtures);
  Roadmap r = emptyRoadmap(*scene, space);
  r.addVertex(at(0, 0, -0.05));
  const SamplingContext context{r, space, [] { return std::size_t{0}; }};
  SamplerScales scales;
  std::mt19937 rng(11);
  auto world = collision::makeFclCollisionWorld();
  const auto card = world->addBody("card", scene->obstacles[0].shape.shape, geometry::Pose::Identity());
  const auto peg = world->addBody("peg", scene->object.shape.shape, geometry::Pose::Identity());
  auto distanceToCard = [&](const geometry::Pose& pose) {
    world->setPose(peg, pose);
    return world->distance(peg, card).distance;
  };
  for (const auto& sampler :
       {gaussianSampler(*scene, scales), contactSampler(*scene, scales), bridgeSampler(*scene, scales)}) {
    int drawn = 0;
    for (int i = 0; i < 100000 && drawn < 20; ++i) {
      const auto pose = sampler->sample(rng, context);
      if (!pose) continue;
      ++drawn;
      ASSERT_TRUE(space.isValid(*pose)) << sampler->name();
      if (std::string(sampler->name()) == "contact") {
        EXPECT_LT(distanceToCard(*pose), (scales.retraction_steps + 2) * scales.contact_gap)
            << "a contact sample far from the card";
      }
    }
    EXPECT_EQ(drawn, 20) << sampler->name() << " drew too few poses";
  }
  // The perturbation moves the builder's vertex by about the sigmas.
  const auto step = perturbSampler(scales)->sample(rng, context);
  ASSERT_TRUE(step.has_value());
  EXPECT_LT((step->translation() - r.vertices()[0].pose.translation()).norm(), 0.5);
}

// The general samplers thread the peg through the hole: from lying in front of the card to
// lying behind it, where the straight motion hits the card. Then the query answers with a
// path the independent check passes.
TEST(PassageSamplers, TheGeneralSetThreadsAPegThroughAHole) {
  test::TempDir dir;
  const auto scene = pegScene(dir);
  ObjectSpace space(*scene, Obstacles::Fixtures);
  const ServeRequest request{"through", at(-0.035, 0, -0.06, kLying), at(-0.035, 0, 0.06, kLying)};
  ASSERT_TRUE(space.isValid(request.start) && space.isValid(request.goal));
  ASSERT_FALSE(space.checkMotion(request.start, request.goal).valid);
  Roadmap r = emptyRoadmap(*scene, space);
  AutoBuildSettings settings;
  settings.time_limit = 120;
  settings.seed = 1;
  const auto report = build(r, *scene, space, request, settings);
  EXPECT_EQ(report.sampling, "general");
  ASSERT_TRUE(report.served) << "not served in " << report.time_s << " s";
  RoadmapQuery q(std::make_shared<const Roadmap>(r), *scene);
  const auto path = q.query(request.start, request.goal);
  ASSERT_TRUE(path.success()) << path.reason;
  std::vector<geometry::Pose> world;
  for (const auto& p : path.waypoints) world.push_back(q.fullSpace().frame() * p);
  EXPECT_TRUE(checkObjectPath(*scene, world).valid);
}

// The general set alone (no threading coordinates) also serves a ring request around the card.
TEST(PassageSamplers, TheGeneralSetServesTheRingAroundTheCard) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  ObjectSpace space(*scene, Obstacles::Fixtures);
  Roadmap r = emptyRoadmap(*scene, space);
  AutoBuildSettings settings;
  settings.sampling = "general";
  settings.time_limit = 60;
  settings.seed = 3;
  const auto report = build(r, *scene, space, {"around", at(0, 0, -0.06), at(0, 0, 0.06)}, settings);
  EXPECT_EQ(report.sampling, "general");
  EXPECT_TRUE(report.served) << "not served in " << report.time_s << " s";
}

TEST(PassageSamplers, SharesOverOneAreRefused) {
  test::TempDir dir;
  const auto scene = pegScene(dir);
  ObjectSpace space(*scene, Obstacles::Fixtures);
  Roadmap r = emptyRoadmap(*scene, space);
  AutoBuildSettings settings;
  settings.general.contact = 0.9;
  try {
    (void)build(r, *scene, space, {"x", at(0, 0, -0.06), at(0, 0, 0.06)}, settings);
    FAIL() << "shares of 1.6 were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("add up to"), std::string::npos) << e.what();
  }
}

// A padded object is larger by the padding all round, whatever its kind.
TEST(PassageSamplers, PaddingGrowsEveryKindOfObject) {
  const auto ring_scene = scene::loadScene(kDir / "scene.yaml");
  const std::vector<collision::Shape> shapes = {
      collision::Box{{0.02, 0.03, 0.04}},
      collision::Sphere{0.02},
      collision::Cylinder{0.01, 0.05},
      collision::Capsule{0.01, 0.05},
      collision::Mesh{std::make_shared<const geometry::TriangleMesh>(geometry::makeSphere(0.02, 48))},
      collision::makeSplitRing({}),
      collision::makeHoledPlate({})};
  const double pad = 0.001;
  std::mt19937 rng(3);
  for (const auto& shape : shapes) {
    scene::Scene s = *ring_scene;
    s.object.shape.shape = shape;
    const scene::Scene padded = withPaddedObject(s, pad);
    // Points on the original surface lie about `pad` inside the padded one.
    const geometry::SurfacePoints surface(*collision::surfaceMesh(shape), geometry::Pose::Identity());
    for (int i = 0; i < 50; ++i) {
      const auto [p, n] = surface.sample(rng);
      const double d = collision::signedDistance(padded.object.shape.shape, p);
      EXPECT_LT(d, -0.7 * pad) << collision::kindName(shape);
      EXPECT_GT(d, -1.8 * pad) << collision::kindName(shape);
    }
  }
  EXPECT_THROW((void)withPaddedObject(*ring_scene, -1e-3), std::invalid_argument);
  EXPECT_THROW((void)withPaddedObject(*ring_scene, std::nan("")), std::invalid_argument);
}
