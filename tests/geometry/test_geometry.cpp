#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <thread>

#include "../TempDir.h"
#include "tangle/geometry/HoledPlate.h"
#include "tangle/geometry/MeshDistance.h"
#include "tangle/geometry/MeshIO.h"
#include "tangle/geometry/MeshSampling.h"
#include "tangle/geometry/Pose.h"
#include "tangle/geometry/ProceduralMeshes.h"
#include "tangle/geometry/SplitRing.h"
#include "tangle/geometry/Support.h"

using namespace tangle::geometry;
constexpr double kPi = std::numbers::pi;

namespace {
std::filesystem::path tempDir() {
  static const tangle::test::TempDir dir("tangle_geometry");  // this process's own, removed at exit
  const auto sub = dir / ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::create_directories(sub);
  return sub;
}
}  // namespace

TEST(Pose, InterpolationHitsEndpointsAndHalfway) {
  const Pose a = poseFromXyzWxyz({0, 0, 0}, {1, 0, 0, 0});
  const Pose b =
      makePose(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ())));
  EXPECT_TRUE(interpolate(a, b, 0).isApprox(a));
  EXPECT_TRUE(interpolate(a, b, 1).isApprox(b));
  const Pose m = interpolate(a, b, 0.5);
  EXPECT_TRUE(m.translation().isApprox(Eigen::Vector3d(0.5, 1, 1.5)));
  EXPECT_NEAR(rotationAngle(a, m), kPi / 4, 1e-12);
  EXPECT_NEAR(maxPointDisplacement(a, b, 0.1), std::sqrt(14.0) + 0.1 * kPi / 2, 1e-12);
}

TEST(Pose, OrientationIsCanonical) {
  const Pose p = poseFromXyzWxyz({0, 0, 0}, {-0.5, 0.5, 0.5, 0.5});  // same rotation as (0.5, -0.5, -0.5, -0.5)
  const auto q = orientationOf(p);
  EXPECT_GE(q.w(), 0.0);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
}

TEST(Ring, ClosedConsistentWithExpectedVolume) {
  RingParams p;
  const TriangleMesh ring = makeRing(p);
  const MeshCheck check = checkMesh(ring);
  EXPECT_TRUE(check.closed) << check.reason;
  EXPECT_TRUE(check.consistent) << check.reason;
  // Volume of the torus part, scaled by the inscribed-polygon area of the wire section.
  const double arc = 2 * kPi - p.gap_angle;
  const double polygon = 0.5 * p.minor_segments * std::sin(2 * kPi / p.minor_segments) / kPi;
  const double expected = kPi * p.minor_radius * p.minor_radius * polygon * p.major_radius * arc;
  EXPECT_NEAR(signedVolume(ring), expected, 0.03 * expected);
  EXPECT_NEAR(boundingRadius(ring), p.major_radius + p.minor_radius, 1e-9);
}

TEST(Ring, GapIsEmpty) {
  RingParams p;
  const TriangleMesh ring = makeRing(p);
  for (const auto& v : ring.vertices) {
    const double phi = std::atan2(v.y(), v.x());
    EXPECT_GE(std::abs(phi), p.gap_angle / 2 - 1e-9) << "vertex inside the missing arc";
  }
}

// The enclosing mesh holds the ring: no point of any facet lies inside the true wire (the
// plain mesh's facets do, by up to 0.13 mm for the bundled ring), and it is still closed.
TEST(Ring, TheEnclosingMeshHoldsTheRing) {
  RingParams p;
  auto deepest = [&](const TriangleMesh& mesh) {
    double worst = std::numeric_limits<double>::infinity();  // least distance outside the wire
    for (const auto& t : mesh.triangles)
      for (int a = 0; a <= 10; ++a)
        for (int b = 0; a + b <= 10; ++b) {
          const Eigen::Vector3d x = mesh.vertices[t[0]] + (mesh.vertices[t[1]] - mesh.vertices[t[0]]) * (a / 10.0) +
                                    (mesh.vertices[t[2]] - mesh.vertices[t[0]]) * (b / 10.0);
          if (std::abs(std::atan2(x.y(), x.x())) < p.gap_angle / 2 + 1e-6) continue;  // the caps: planes of the cut
          worst = std::min(worst, std::hypot(std::hypot(x.x(), x.y()) - p.major_radius, x.z()) - p.minor_radius);
        }
    return worst;
  };
  const TriangleMesh plain = makeRing(p), enclosing = makeRing(p, true);
  EXPECT_LT(deepest(plain), -5e-5);
  EXPECT_GE(deepest(enclosing), -1e-12);
  EXPECT_LT(boundingRadius(enclosing), p.major_radius + p.minor_radius + 2e-4);  // and not much bigger
  const MeshCheck check = checkMesh(enclosing);
  EXPECT_TRUE(check.closed && check.consistent) << check.reason;
}

TEST(Ring, ZeroGapIsAClosedTorus) {
  RingParams p;
  p.gap_angle = 0.0;
  const MeshCheck check = checkMesh(makeRing(p));
  EXPECT_TRUE(check.closed && check.consistent) << check.reason;
}

TEST(Ring, RejectsBadParameters) {
  RingParams p;
  p.minor_radius = p.major_radius * 2;
  EXPECT_THROW(makeRing(p), std::invalid_argument);
  p = {};
  p.gap_angle = -0.1;
  EXPECT_THROW(makeRing(p), std::invalid_argument);
}

TEST(Card, ClosedConsistentWithHolesCutOut) {
  CardParams p;
  const TriangleMesh card = makeCard(p);
  const MeshCheck check = checkMesh(card);
  EXPECT_TRUE(check.closed) << check.reason;
  EXPECT_TRUE(check.consistent) << check.reason;
  const double expected = p.thickness * (p.width * p.height - 2 * kPi * 0.012 * 0.012);
  EXPECT_NEAR(signedVolume(card), expected, 0.01 * expected);
  const auto [lo, hi] = bounds(card);
  EXPECT_TRUE(lo.isApprox(Eigen::Vector3d(-0.08, -0.04, -0.002)));
  EXPECT_TRUE(hi.isApprox(Eigen::Vector3d(0.08, 0.04, 0.002)));
}

TEST(Card, AsymmetricHolesStayWatertight) {
  CardParams p;
  p.holes = {{{-0.05, 0.01}, 0.01}, {{0.0, -0.005}, 0.015}, {{0.055, 0.0}, 0.008}};
  const MeshCheck check = checkMesh(makeCard(p));
  EXPECT_TRUE(check.closed && check.consistent) << check.reason;
}

TEST(Card, RejectsHoleOutsideCard) {
  CardParams p;
  p.holes = {{{0.075, 0.0}, 0.012}};
  EXPECT_THROW(makeCard(p), std::invalid_argument);
}

TEST(Box, ClosedConsistentVolume) {
  const TriangleMesh box = makeBox({0.1, 0.2, 0.3});
  const MeshCheck check = checkMesh(box);
  EXPECT_TRUE(check.closed && check.consistent) << check.reason;
  EXPECT_NEAR(signedVolume(box), 0.006, 1e-12);
}

TEST(MeshCheck, DetectsHoleAndFlippedTriangle) {
  TriangleMesh box = makeBox({1, 1, 1});
  TriangleMesh open = box;
  open.triangles.pop_back();
  EXPECT_FALSE(checkMesh(open).closed);
  TriangleMesh flipped = box;
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  const MeshCheck check = checkMesh(flipped);
  EXPECT_TRUE(check.closed);
  EXPECT_FALSE(check.consistent);
}

TEST(MeshOrientation, TurnsFlippedAndInwardTrianglesAndSaysSo) {
  const TriangleMesh ring = makeRing(RingParams{});
  // Every third triangle flipped, then the whole mesh inward: both come back outward.
  TriangleMesh scrambled = ring;
  for (std::size_t t = 0; t < scrambled.triangles.size(); t += 3)
    std::swap(scrambled.triangles[t][1], scrambled.triangles[t][2]);
  TriangleMesh inward = ring;
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  for (TriangleMesh* m : {&scrambled, &inward}) {
    const auto report = orientMesh(*m);
    EXPECT_GT(report.turned, 0u);
    EXPECT_FALSE(report.open);
    EXPECT_NE(report.summary().find("turned to face outward"), std::string::npos);
    const auto check = checkMesh(*m);
    EXPECT_TRUE(check.closed && check.consistent) << check.reason;
    EXPECT_NEAR(signedVolume(*m), signedVolume(ring), 1e-12);
  }
  // A mesh wound right is left as it is; an open one is said to be open.
  TriangleMesh right = ring;
  EXPECT_EQ(orientMesh(right).turned, 0u);
  EXPECT_EQ(orientMesh(right).summary(), "");
  EXPECT_EQ(right.triangles, ring.triangles);
  TriangleMesh open = makeBox({1, 1, 1});
  open.triangles.pop_back();
  std::swap(open.triangles[0][1], open.triangles[0][2]);
  const auto report = orientMesh(open);
  EXPECT_TRUE(report.open);
  EXPECT_TRUE(checkMesh(open).consistent || !checkMesh(open).closed);
}

TEST(MeshDistance, AgreesWithTheBruteForceAnswerNearAndFarFromTheSurface) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double spread;  // how far the query points scatter about surface points [m]
  };
  const std::vector<Case> cases = {{"ring", makeRing(RingParams{}), 0.004},
                                   {"box", makeBox({0.1, 0.02, 0.05}), 0.01},
                                   {"capsule", makeCapsule(0.01, 0.05, 24), 0.006},
                                   {"card", makeCard(CardParams{}), 0.003}};
  for (const auto& c : cases) {
    const MeshDistance fast(c.mesh);
    ASSERT_NE(MeshDistance::of(c.mesh), nullptr) << c.name;
    const SurfacePoints surface(c.mesh, Pose::Identity());
    int inside = 0;
    for (int i = 0; i < 4000; ++i) {
      const Eigen::Vector3d p = surface.sample(rng).first + c.spread * Eigen::Vector3d(n(rng), n(rng), n(rng));
      const double want = signedDistanceByParity(c.mesh, p), got = fast.signedDistance(p);
      inside += want < 0;
      EXPECT_NEAR(std::abs(got), std::abs(want), 1e-12) << c.name << " at " << p.transpose();
      if (std::abs(want) > 1e-9) {
        EXPECT_EQ(got < 0, want < 0) << c.name << " at " << p.transpose() << ": " << got << " vs " << want;
      }
    }
    EXPECT_GT(inside, 200) << c.name;  // the points fell on both sides
    EXPECT_GT(fast.signedDistance(Eigen::Vector3d(1, 1, 1)), 0.5) << c.name;
  }
  // Open or inward-wound meshes have none (signedDistance then answers by brute force).
  TriangleMesh open = makeBox({1, 1, 1});
  open.triangles.pop_back();
  EXPECT_EQ(MeshDistance::of(open), nullptr);
  EXPECT_THROW(MeshDistance{open}, std::invalid_argument);
  TriangleMesh inward = makeBox({1, 1, 1});
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_EQ(MeshDistance::of(inward), nullptr);
  EXPECT_NEAR(signedDistance(inward, Eigen::Vector3d::Zero()), -0.5, 1e-12);
}

TEST(MeshIO, StlAndObjRoundTrip) {
  const auto dir = tempDir();
  const TriangleMesh ring = makeRing({});
  for (const char* name : {"ring.stl", "ring.obj"}) {
    const auto file = dir / name;
    saveMesh(ring, file);
    const TriangleMesh back = loadMesh(file);
    EXPECT_EQ(back.triangles.size(), ring.triangles.size()) << name;
    const MeshCheck check = checkMesh(back);
    EXPECT_TRUE(check.closed && check.consistent) << name << ": " << check.reason;
    EXPECT_NEAR(signedVolume(back), signedVolume(ring), 1e-3 * signedVolume(ring)) << name;
    EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  }
  std::filesystem::remove_all(dir);
}

TEST(MeshIO, LoadsColladaWithScale) {
  const auto file = std::filesystem::path(TANGLE_TEST_DATA) / "tetrahedron.dae";
  const TriangleMesh mesh = loadMesh(file, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(mesh.triangles.size(), 4u);
  EXPECT_EQ(mesh.vertices.size(), 4u);
  const auto [lo, hi] = bounds(mesh);
  EXPECT_NEAR(hi.x(), 2.0, 1e-6);
  EXPECT_TRUE(checkMesh(mesh).closed);
}

// A number in a mesh file that is not finite, or absurdly large, never reaches the collision
// checks (a NaN vertex made a pose inside an obstacle read as free): the load fails naming the
// file and the vertex.
TEST(MeshIO, VerticesThatAreNotFiniteOrFarOffAreRefused) {
  const tangle::test::TempDir dir;
  for (const std::string bad : {"nan nan nan", "0.01 inf 0", "1e300 0 0", "2000 0 0"}) {
    SCOPED_TRACE(bad);
    const auto file = dir / "bad.stl";
    std::ofstream(file) << "solid bad\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.01 0 0\nvertex " << bad
                        << "\nendloop\nendfacet\nendsolid bad\n";
    try {
      (void)loadMesh(file);
      ADD_FAILURE() << "loaded";
    } catch (const MeshIOError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.stl"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("must be finite and within 1000 m"), std::string::npos) << e.what();
    }
  }
  // A file in millimetres scaled to metres is fine.
  const auto mm = dir / "mm.stl";
  std::ofstream(mm) << "solid mm\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2000 0 0\nvertex 0 2000 "
                       "0\nendloop\nendfacet\nendsolid mm\n";
  EXPECT_NO_THROW((void)loadMesh(mm, Eigen::Vector3d::Constant(0.001)));
}

TEST(MeshIO, ErrorsNameTheFile) {
  const auto dir = tempDir();
  try {
    loadMesh(dir / "missing.stl");
    FAIL();
  } catch (const MeshIOError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.stl"), std::string::npos);
  }
  const auto junk = dir / "junk.stl";
  std::ofstream(junk) << "this is not a mesh";
  EXPECT_THROW(loadMesh(junk), MeshIOError);
  EXPECT_THROW(saveMesh(makeBox({1, 1, 1}), dir / "box.ply"), MeshIOError);
  std::filesystem::remove_all(dir);
}

TEST(MeshIO, AFolderAHugeFileAndADegenerateMeshAreRefusedNamingTheFile) {
  const tangle::test::TempDir dir;
  auto message = [](const std::filesystem::path& file) {
    try {
      (void)loadMesh(file);
    } catch (const MeshIOError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  std::filesystem::create_directory(dir / "folder.stl");
  EXPECT_NE(message(dir / "folder.stl").find("folder.stl is a folder"), std::string::npos);
  // Only the size is looked at before reading: a sparse file of 65 MiB is refused at once.
  const auto huge = dir / "huge.stl";
  std::ofstream(huge).close();
  std::filesystem::resize_file(huge, kMaxMeshFileBytes + 1);
  EXPECT_NE(message(huge).find("huge.stl is 65 MiB, more than the 64 MiB"), std::string::npos) << message(huge);
  // One triangle whose corners are one point: nothing left once the vertices are welded.
  const auto point = dir / "point.stl";
  std::ofstream(point) << "solid p\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 0 0 0\n"
                          "endloop\nendfacet\nendsolid p\n";
  EXPECT_NE(message(point).find("point.stl holds no triangles of three distinct vertices"), std::string::npos)
      << message(point);
}

// The primitives' surface meshes are closed, outward-wound and near their true volume.
TEST(PrimitiveMeshes, AreClosedOutwardAndNearTheirVolume) {
  struct Case {
    const char* name;
    TriangleMesh mesh;
    double volume;
  };
  const double pi = std::numbers::pi;
  const std::vector<Case> cases = {
      {"cylinder", makeCylinder(0.02, 0.1), pi * 0.02 * 0.02 * 0.1},
      {"sphere", makeSphere(0.03), 4.0 / 3 * pi * 0.03 * 0.03 * 0.03},
      {"capsule", makeCapsule(0.01, 0.05), pi * 0.01 * 0.01 * 0.05 + 4.0 / 3 * pi * 1e-6},
  };
  for (const auto& c : cases) {
    const auto check = checkMesh(c.mesh);
    EXPECT_TRUE(check.closed && check.consistent) << c.name << ": " << check.reason;
    // Inscribed polygons: a little less than the true volume, never more.
    EXPECT_LT(signedVolume(c.mesh), c.volume) << c.name;
    EXPECT_GT(signedVolume(c.mesh), 0.97 * c.volume) << c.name;
  }
  EXPECT_THROW((void)makeCylinder(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW((void)makeCapsule(0.01, std::nan("")), std::invalid_argument);
}

TEST(MeshSampling, RaysHitTheNearFaceAndSurfacePointsLieOnTheSurface) {
  const auto box = makeBox({0.1, 0.2, 0.3});
  const auto hit = castRay(box, {-1, 0, 0}, {1, 0, 0});
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->distance, 0.95, 1e-12);
  EXPECT_NEAR(hit->normal.x(), -1.0, 1e-12);
  // From inside, the ray leaves through the far face.
  const auto out = castRay(box, {0, 0, 0}, {0, 0, 1});
  ASSERT_TRUE(out.has_value());
  EXPECT_NEAR(out->distance, 0.15, 1e-12);
  EXPECT_NEAR(out->normal.z(), 1.0, 1e-12);
  EXPECT_FALSE(castRay(box, {-1, 0, 0}, {-1, 0, 0}).has_value());

  const Pose pose = makePose({0.5, 0, 0}, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())));
  const SurfacePoints points(box, pose);
  EXPECT_NEAR(points.area(), 2 * (0.1 * 0.2 + 0.1 * 0.3 + 0.2 * 0.3), 1e-12);
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const auto [p, n] = points.sample(rng);
    const Eigen::Vector3d local = pose.inverse(Eigen::Isometry) * p;
    EXPECT_NEAR(signedDistance(box, local), 0.0, 1e-9);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    // Outward: a step along the normal leaves the box.
    EXPECT_GT(signedDistance(box, pose.inverse(Eigen::Isometry) * (p + 1e-3 * n)), 0.0);
  }
  // Offsetting a box's vertices along their normals grows it (corners move diagonally).
  const auto grown = offsetAlongNormals(box, 0.001);
  EXPECT_GT(signedVolume(grown), signedVolume(box));
}

TEST(Support, ConvexHullAndDepthInside) {
  const std::vector<Eigen::Vector2d> square{{0, 0}, {1, 0},     {1, 1},
                                            {0, 1}, {0.5, 0.5}, {0.5, 0}};  // an inner and an edge point
  const auto hull = convexHull(square);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(depthInside(hull, {0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(depthInside(hull, {0.9, 0.5}), 0.1, 1e-12);
  EXPECT_LT(depthInside(hull, {1.2, 0.5}), 0.0);
  EXPECT_EQ(depthInside(convexHull({{0, 0}, {1, 1}}), {0.5, 0.5}), -std::numeric_limits<double>::infinity());
}

TEST(Support, ABoxRestsOnATableFaceWithItsCentreOverIt) {
  const auto box = makeBox({0.04, 0.02, 0.01});
  const Eigen::Vector3d com = centreOfMass(box);
  EXPECT_LT(com.norm(), 1e-12);
  // A table 0.6 x 1.0 x 0.04 centred at (0.65, 0, 0.70): its top at 0.72.
  const auto face = topFace("table", {0.6, 1.0, 0.04}, makePose({0.65, 0.0, 0.70}, Eigen::Quaterniond::Identity()));
  ASSERT_TRUE(face.has_value());
  EXPECT_NEAR(face->z, 0.72, 1e-12);
  const Pose on = makePose({0.65, 0.0, 0.72 + 0.005 + 0.0002}, Eigen::Quaterniond::Identity());
  const auto r = restingOn(box, com, on, *face, 1e-3, 5e-4, 2e-3);
  EXPECT_TRUE(r.stable) << r.reason;
  EXPECT_NEAR(r.margin, 0.01, 1e-9);  // the nearer of the half sides, 10 mm
  // Floating 5 cm over it, or with its centre beyond the table's near edge (x = 0.35): not resting.
  EXPECT_FALSE(
      restingOn(box, com, makePose({0.65, 0.0, 0.775}, Eigen::Quaterniond::Identity()), *face, 1e-3, 5e-4, 2e-3)
          .stable);
  const auto over =
      restingOn(box, com, makePose({0.345, 0.0, 0.7252}, Eigen::Quaterniond::Identity()), *face, 1e-3, 5e-4, 2e-3);
  EXPECT_FALSE(over.stable);
  EXPECT_NE(over.reason.find("centre of mass"), std::string::npos) << over.reason;
  // A box standing on its edge (turned 45 deg about x) touches along a line only.
  const Pose edge =
      makePose({0.65, 0.0, 0.72 + 0.0112}, Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 4, Eigen::Vector3d::UnitX())));
  EXPECT_FALSE(restingOn(box, com, edge, *face, 1e-3, 5e-4, 2e-3).stable);
  // A face turned upside down is still a top face (the box's -z side is up then).
  EXPECT_TRUE(topFace("t", {0.6, 1.0, 0.04},
                      makePose({0, 0, 0.7}, Eigen::Quaterniond(Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()))))
                  .has_value());
  EXPECT_FALSE(topFace("t", {0.6, 1.0, 0.04},
                       makePose({0, 0, 0.7}, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))))
                   .has_value());
}

// What is derived from a mesh once (FCL's tree) is made once however many threads ask, shared
// by every later user, kept per type; a copy of the mesh starts without it (it may be changed).
TEST(DerivedCache, MadeOnceForAllThreadsAndNotCopied) {
  TriangleMesh mesh;
  mesh.addTriangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  std::atomic<int> made{0};
  auto make = [&] {
    ++made;
    return std::make_shared<const int>(42);
  };
  std::vector<std::shared_ptr<const int>> got(8);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i) threads.emplace_back([&, i] { got[i] = mesh.derived.get<int>(make); });
  for (auto& t : threads) t.join();
  EXPECT_EQ(made.load(), 1);
  for (const auto& g : got) EXPECT_EQ(g.get(), got.front().get());
  EXPECT_EQ(*mesh.derived.get<double>([] { return std::make_shared<const double>(1.5); }), 1.5)
      << "another type is its own";
  EXPECT_EQ(mesh.derived.get<int>(make).get(), got.front().get());
  EXPECT_EQ(made.load(), 1);
  TriangleMesh copy = mesh;
  copy.vertices[0].x() = 0.5;
  EXPECT_NE(copy.derived.get<int>(make).get(), got.front().get());
  EXPECT_EQ(made.load(), 2);
  copy = mesh;
  EXPECT_NE(copy.derived.get<int>(make).get(), got.front().get()) << "assigned: empty again";
  EXPECT_EQ(made.load(), 3);
}
