// The stored roadmap: components, files, provenance, GrowRoadmap's decisions, queries.
#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "../TempDir.h"
#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/KeyConfigurations.h"
#include "tangle/object_planning/PathCheck.h"
#include "tangle/object_planning/RoadmapQuery.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;
using namespace tangle::object_planning;

namespace {

// OMPL's info lines would drown the test output.
const bool kQuietOmpl = [] {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  return true;
}();

const std::filesystem::path kDir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card";
const char* kProblems[] = {"takeout", "flip_reinsert", "change_hole", "center_hook"};

std::filesystem::path tempFile(const std::string& name) {
  static const test::TempDir dir("tangle_roadmap_tests");  // this process's own, removed at exit
  return dir / name;
}

geometry::Pose at(double x, double y, double z) {
  return geometry::makePose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond::Identity());
}

Roadmap twoComponents() {
  Roadmap r(RoadmapProvenance{"abc", {{"card", geometry::Pose::Identity()}}, "card", 0.002, 0.0375, ""});
  for (int i = 0; i < 5; ++i) r.addVertex(at(0.01 * i, 0, 0), i == 0 ? "first" : "");
  r.addEdge(0, 1, 0.01);
  r.addEdge(1, 2, 0.01);
  r.addEdge(3, 4, 0.01);
  return r;
}

}  // namespace

TEST(Roadmap, ComponentsAreKeptIncrementally) {
  Roadmap r = twoComponents();
  EXPECT_EQ(r.componentSizes(), (std::vector<std::size_t>{3, 2}));
  EXPECT_TRUE(r.sameComponent(0, 2));
  EXPECT_FALSE(r.sameComponent(0, 3));
  EXPECT_FALSE(r.addEdge(0, 1, 0.01)) << "no duplicate edges";
  r.addEdge(2, 3, 0.01);
  EXPECT_EQ(r.componentSizes(), (std::vector<std::size_t>{5}));
  r.removeEdgesIf([](const RoadmapEdge& e) { return e.a == 2 && e.b == 3; });
  EXPECT_EQ(r.componentSizes(), (std::vector<std::size_t>{3, 2}));
}

// Components read from several threads at once (a const roadmap shares): each answers as a
// breadth-first search does, after edges added in the order that makes the deepest trees.
TEST(Roadmap, ComponentsReadFromManyThreadsAgreeWithASearch) {
  Roadmap r;
  const std::size_t n = 2000;
  for (std::size_t v = 0; v < n; ++v) r.addVertex(geometry::Pose::Identity());
  std::mt19937 rng(11);
  for (std::size_t v = n - 1; v > 1; --v)  // chains from the top down, every tenth pair left apart
    if (v % 10 != 0) r.addEdge(v, v - 1, 1.0);
  for (int k = 0; k < 300; ++k) r.addEdge(rng() % n, rng() % n, 1.0);
  std::vector<std::size_t> label(n, SIZE_MAX);
  std::size_t labels = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (label[s] != SIZE_MAX) continue;
    std::vector<std::size_t> open{s};
    label[s] = labels;
    while (!open.empty()) {
      const std::size_t u = open.back();
      open.pop_back();
      for (const auto& [v, e] : r.adjacent(u))
        if (label[v] == SIZE_MAX) label[v] = labels, open.push_back(v);
    }
    ++labels;
  }
  const Roadmap& shared = r;
  std::vector<std::size_t> wrong(4, 0);
  std::vector<std::thread> readers;
  for (std::size_t t = 0; t < 4; ++t)
    readers.emplace_back([&, t] {
      std::mt19937 pick(static_cast<std::uint32_t>(t));
      for (int k = 0; k < 20000; ++k) {
        const std::size_t a = pick() % n, b = pick() % n;
        wrong[t] += shared.sameComponent(a, b) != (label[a] == label[b]);
      }
    });
  for (auto& t : readers) t.join();
  for (std::size_t t = 0; t < 4; ++t) EXPECT_EQ(wrong[t], 0u) << "thread " << t;
  EXPECT_EQ(r.componentSizes().size(), labels);
}

TEST(Roadmap, StoredAndReloadedKeepsItsComponents) {
  const Roadmap r = twoComponents();
  const auto file = tempFile("two.json");
  saveRoadmap(r, file);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  // Components are recomputed on load, never read: a file claiming one component is ignored.
  nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  j["components"] = {5};
  std::ofstream(file) << j.dump();
  const Roadmap back = loadRoadmap(file);
  EXPECT_EQ(back.vertices().size(), 5u);
  EXPECT_EQ(back.edges().size(), 3u);
  EXPECT_EQ(back.componentSizes(), (std::vector<std::size_t>{3, 2}));
  EXPECT_FALSE(back.sameComponent(0, 4));
  EXPECT_EQ(back.vertices()[0].label, "first");
  EXPECT_EQ(back.provenance().fixtures.size(), 1u);
  EXPECT_TRUE(back.vertices()[4].pose.isApprox(r.vertices()[4].pose, 1e-12));
}

TEST(Roadmap, AttachedVerticesKeepTheirFrameThroughAFile) {
  Roadmap r = twoComponents();
  r.attach(3, "table", at(0.1, 0.2, 0.3));
  r.moveVertex(4, at(0.5, 0, 0));
  EXPECT_NEAR(r.edges()[2].length, 0.47, 1e-12);  // the edge 3-4 follows the move
  const auto file = tempFile("attached.json");
  saveRoadmap(r, file);
  const Roadmap back = loadRoadmap(file);
  EXPECT_EQ(back.vertices()[3].frame, "table");
  EXPECT_TRUE(back.vertices()[3].local.isApprox(at(0.1, 0.2, 0.3), 1e-12));
  EXPECT_TRUE(back.vertices()[2].frame.empty());
  // A frame without its pose there is refused, naming the field.
  nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
  j["vertices"][3].erase("local");
  std::ofstream(file) << j.dump();
  try {
    (void)loadRoadmap(file);
    FAIL();
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("vertices[3].local"), std::string::npos) << e.what();
  }
}

TEST(Roadmap, BundledRoadmapIsOneComponent) {
  const Roadmap r = loadRoadmap(kDir / "roadmap.json");
  ASSERT_FALSE(r.vertices().empty());
  EXPECT_EQ(r.componentSizes().size(), 1u);
  EXPECT_LE(r.vertices().size(), 167u) << "the paper used 167 vertices";
}

// The stored edges were checked at 2 mm by the exact test; each must also pass the
// independent check (FCL meshes at 0.5 mm) in the fixtures' geometry they were grown in.
TEST(Roadmap, EveryBundledEdgePassesTheIndependentCheck) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const Roadmap r = loadRoadmap(kDir / "roadmap.json");
  auto fixtures_only = std::make_shared<scene::Scene>(*scene);
  std::erase_if(fixtures_only->obstacles, [](const scene::Obstacle& o) { return !o.fixture; });
  const geometry::Pose frame = scene->referencePose();
  std::size_t failed = 0;
  for (const auto& e : r.edges()) {
    const auto check =
        checkObjectPath(*fixtures_only, {frame * r.vertices()[e.a].pose, frame * r.vertices()[e.b].pose});
    if (!check.valid) {
      ++failed;
      ADD_FAILURE() << "edge " << e.a << " - " << e.b << ": " << check.reason;
    }
  }
  EXPECT_EQ(failed, 0u) << "of " << r.edges().size();
}

TEST(Roadmap, FailedWriteLeavesTheOldFile) {
  const auto file = tempFile("keep.json");
  saveRoadmap(twoComponents(), file);
  const auto before = std::filesystem::file_size(file);
  EXPECT_THROW(saveRoadmap(twoComponents(), tempFile("no/such/dir/x.json")), std::runtime_error);
  EXPECT_EQ(std::filesystem::file_size(file), before);
}

TEST(Roadmap, BadFilesGiveOneClearError) {
  const auto good = tempFile("good.json");
  saveRoadmap(twoComponents(), good);
  std::string text;
  {
    std::ifstream in(good);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  struct Case {
    const char* name;
    std::string text;
    const char* expect;
  };
  nlohmann::json j = nlohmann::json::parse(text);
  auto edited = [&](auto edit) {
    nlohmann::json copy = j;
    edit(copy);
    return copy.dump();
  };
  const std::vector<Case> cases = {
      {"truncated", text.substr(0, text.size() / 2), "not valid JSON"},
      {"empty", "", "not valid JSON"},
      {"wrong_format", edited([](auto& x) { x["format"] = "something"; }), "tangle-roadmap"},
      {"wrong_version", edited([](auto& x) { x["version"] = 99; }), "reads version 1"},
      {"dangling_edge", edited([](auto& x) {
         x["edges"].push_back({0, 77, 0.1});
       }),
       "does not exist"},
      {"bad_pose", edited([](auto& x) {
         x["vertices"][1]["pose"] = {1, 2};
       }),
       "vertices[1].pose"},
      {"not_unit", edited([](auto& x) { x["vertices"][2]["pose"][3] = 3.0; }), "norm 1"},
      {"text_number", edited([](auto& x) { x["vertices"][0]["pose"][0] = "nan"; }), "expected a number"},
      {"negative_length", edited([](auto& x) { x["edges"][0][2] = -1.0; }), "negative length"},
  };
  for (const auto& c : cases) {
    const auto file = tempFile(std::string(c.name) + ".json");
    std::ofstream(file) << c.text;
    try {
      (void)loadRoadmap(file);
      ADD_FAILURE() << c.name << ": loaded";
    } catch (const scene::SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(file.filename().string()), std::string::npos) << c.name;
    }
  }
  EXPECT_THROW((void)loadRoadmap(tempFile("missing.json")), scene::SceneError);
}

// The scene with its card `thickness` thick and moved `dz` along the world's z (without its stand).
std::shared_ptr<scene::Scene> withCard(const scene::Scene& scene, double thickness, double dz) {
  auto out = std::make_shared<scene::Scene>(scene);
  for (auto& o : out->obstacles)
    if (o.name == "card") {
      auto params = std::get<collision::HoledPlate>(o.shape.shape).params;
      params.thickness = thickness;
      o.shape.shape = collision::makeHoledPlate(params);
      o.pose.translation().z() += dz;
    }
  return out;
}

TEST(Roadmap, StaleRoadmapIsRefused) {
  auto roadmap = std::make_shared<const Roadmap>(loadRoadmap(kDir / "roadmap.json"));
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  EXPECT_NO_THROW(RoadmapQuery(roadmap, *scene));
  // Other geometry: a thicker card.
  const auto thick = withCard(*scene, 0.005, 0.0);
  try {
    RoadmapQuery q(roadmap, *thick);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("validated against other geometry"), std::string::npos) << e.what();
  }
  // The card moved without its stand: the fixtures no longer sit as they did.
  auto moved = std::make_shared<scene::Scene>(*scene);
  for (auto& o : moved->obstacles)
    if (o.name == "card") o.pose.translation().z() += 0.01;
  try {
    RoadmapQuery q(roadmap, *moved);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stale"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("post"), std::string::npos) << e.what();
  }
  // Revalidation against the new geometry makes it usable again (what fails is dropped).
  Roadmap copy = *roadmap;
  ObjectSpace space(*moved, Obstacles::Fixtures);
  const auto report = revalidate(copy, space, *moved);
  EXPECT_LT(copy.vertices().size() + report.vertices_dropped, roadmap->vertices().size() + 1);
  EXPECT_NO_THROW(RoadmapQuery(std::make_shared<const Roadmap>(copy), *moved));
}

// Where a roadmap is loaded with a scene, changed fixtures are revalidated in memory: the
// stored roadmap and its file are left as they are, and the note says what was dropped.
TEST(Roadmap, AChangedFixtureIsRevalidatedInMemoryAndAnotherObjectRefused) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const auto stored = std::make_shared<const Roadmap>(loadRoadmap(kDir / "roadmap.json"));
  const auto same = fitRoadmap(stored, *scene);
  EXPECT_FALSE(same.revalidated);
  EXPECT_EQ(same.roadmap, stored);  // nothing copied
  EXPECT_EQ(same.note("roadmap.json"), "");
  // The card thicker and moved without its stand: a fixture's shape and pose both changed.
  const auto changed = withCard(*scene, 0.012, 0.004);
  const auto fitted = fitRoadmap(stored, *changed);
  ASSERT_TRUE(fitted.revalidated);
  EXPECT_NE(fitted.roadmap, stored);
  EXPECT_EQ(fitted.roadmap->vertices().size() + fitted.dropped.vertices_dropped, stored->vertices().size());
  EXPECT_GT(fitted.dropped.vertices_dropped + fitted.dropped.edges_dropped, 0u);  // a thicker card cuts some
  EXPECT_EQ(stored->provenance().fingerprint, loadRoadmap(kDir / "roadmap.json").provenance().fingerprint);
  EXPECT_EQ(roadmapStaleness(*fitted.roadmap, *changed), "");
  EXPECT_NO_THROW(RoadmapQuery(fitted.roadmap, *changed));
  const std::string note = fitted.note("roadmap.json");
  EXPECT_NE(note.find("revalidated in memory"), std::string::npos) << note;
  EXPECT_NE(note.find("dropped " + std::to_string(fitted.dropped.vertices_dropped) + " vertices"), std::string::npos)
      << note;
  // Another object (a thicker ring) is refused: no revalidation makes this its roadmap.
  auto other = std::make_shared<scene::Scene>(*scene);
  auto ring = std::get<collision::SplitRing>(other->object.shape.shape).params;
  ring.minor_radius = 0.004;
  other->object.shape.shape = collision::makeSplitRing(ring);
  ASSERT_FALSE(stored->provenance().object.empty());
  EXPECT_TRUE(roadmapOfAnotherObject(*stored, *other));
  EXPECT_THROW((void)fitRoadmap(stored, *other), std::invalid_argument);
  try {
    (void)loadRoadmapFor(kDir / "roadmap.json", *other);
    FAIL() << "accepted";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("another object"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("roadmap.json"), std::string::npos) << e.what();
  }
}

// Each vertex says where it came from, and a file keeps it.
TEST(Roadmap, VertexSourcesAreKeptInTheFile) {
  Roadmap r(RoadmapProvenance{"abc", {}, "card", 0.002, 0.0375, "def"});
  r.addVertex(geometry::Pose::Identity(), "key", VertexSource::Person);
  r.addVertex(geometry::Pose::Identity(), {}, VertexSource::Builder);
  r.addVertex(geometry::Pose::Identity());
  test::TempDir dir("tangle_roadmap_sources");
  saveRoadmap(r, dir / "r.json");
  const auto back = loadRoadmap(dir / "r.json");
  EXPECT_EQ(back.vertices()[0].source, VertexSource::Person);
  EXPECT_EQ(back.vertices()[1].source, VertexSource::Builder);
  EXPECT_EQ(back.vertices()[2].source, VertexSource::Unrecorded);
  EXPECT_EQ(back.provenance().object, "def");
  std::ifstream in(dir / "r.json");
  auto j = nlohmann::json::parse(in);
  j["vertices"][0]["source"] = "alien";
  std::ofstream(dir / "bad.json") << j.dump();
  try {
    (void)loadRoadmap(dir / "bad.json");
    FAIL() << "accepted";
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("vertices[0].source"), std::string::npos) << e.what();
  }
}

TEST(GrowRoadmap, FollowsAlgorithmOne) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  ObjectSpace space(*scene, Obstacles::Fixtures);
  Roadmap r(RoadmapProvenance{geometryFingerprint(*scene, 0.002), fixturePoses(*scene), "card", 0.002,
                              space.objectRadius(), ""});
  GrowSettings settings;
  settings.planner_time = 2.0;
  const auto keys = loadKeyConfigurations(kDir / "key_configurations.yaml", *scene);
  auto pose = [&](const std::string& name) {
    for (const auto& p : keys.pairs) {
      if (p.start_label == name) return p.start;
      if (p.goal_label == name) return p.goal;
    }
    throw std::logic_error(name);
  };
  // Empty roadmap: the pair is added and linked (a straight motion joins them).
  auto first = growRoadmap(r, space, pose("hooked_a"), pose("a_gap_up"), settings);
  EXPECT_TRUE(first.added);
  EXPECT_TRUE(first.connected);
  EXPECT_EQ(first.components, (std::vector<std::size_t>{2}));
  // A pair whose ends both link to that component: discarded, nothing added.
  auto second = growRoadmap(r, space, pose("a_gap_up"), pose("a_slide_1"), settings);
  EXPECT_FALSE(second.added);
  EXPECT_EQ(second.vertices_added, 0u);
  EXPECT_EQ(r.vertices().size(), 2u);
  // A pair far away: added as a second component.
  auto third = growRoadmap(r, space, pose("b_front"), pose("above_table_left"), settings);
  EXPECT_TRUE(third.added);
  EXPECT_EQ(third.components.size(), 2u);
  // `keep` adds a pair that would be discarded.
  auto kept = growRoadmap(r, space, pose("a_gap_up"), pose("a_slide_1"), settings, "", "", true);
  EXPECT_TRUE(kept.added);
  // A start in collision is misuse.
  EXPECT_THROW(growRoadmap(r, space,
                           scene->referencePose().inverse(Eigen::Isometry) * scene->worldPose("hooked_a") *
                               geometry::makePose(Eigen::Vector3d(0, 0.035, 0), Eigen::Quaterniond::Identity()),
                           pose("a_gap_up"), settings),
               std::invalid_argument);
}

class BundledQueries : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledQueries, EveryProblemSolvesAndThePathPassesTheIndependentCheck) {
  const std::string scene_file = GetParam();
  auto roadmap = std::make_shared<const Roadmap>(loadRoadmap(kDir / "roadmap.json"));
  for (const char* name : kProblems) {
    const auto problem = scene::loadProblem(kDir / (std::string(name) + ".yaml"),
                                            scene_file.empty() ? std::filesystem::path() : kDir / scene_file);
    RoadmapQuery q(roadmap, *problem.scene);
    const geometry::Pose to_frame = q.fullSpace().frame().inverse(Eigen::Isometry);
    const auto r = q.query(to_frame * problem.start, to_frame * problem.goal);
    ASSERT_TRUE(r.success()) << name << " in " << scene_file << ": " << r.reason;
    EXPECT_TRUE(r.waypoints.front().isApprox(to_frame * problem.start, 1e-9));
    EXPECT_TRUE(r.waypoints.back().isApprox(to_frame * problem.goal, 1e-9));
    std::vector<geometry::Pose> world;
    for (const auto& p : r.waypoints) world.push_back(q.fullSpace().frame() * p);
    const auto check = checkObjectPath(*problem.scene, world);
    EXPECT_TRUE(check.valid) << name << " in " << scene_file << ": " << check.reason;
    // The dense path steps no more than the resolution.
    for (std::size_t i = 1; i < r.dense.size(); ++i)
      EXPECT_LE(q.fullSpace().distance(r.dense[i - 1], r.dense[i]), 0.002 + 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, BundledQueries,
                         ::testing::Values("", "changed/card_moved.yaml", "changed/card_turned.yaml",
                                           "changed/extra_obstacle.yaml", "changed/card_away_10.yaml",
                                           "changed/card_up_10.yaml", "changed/card_turned_-45.yaml",
                                           "changed/card_tilted_back_15.yaml", "changed/table_up_5.yaml",
                                           "changed/box_arm_path.yaml"));

// The pillar in front of hole A blocks every stored route (a vertex inside it): the query
// plans a certified detour around the blocked stretch rather than answering no_path.
// A query in world poses answers as one in the reference frame, its poses mapped: every bundled
// ring-card problem, also with poses to route around (given in the world to the one, in the
// reference frame to the other), and in a scene where the card stands elsewhere.
TEST(RoadmapQuery, InTheWorldAnswersAsInTheReferenceFrame) {
  auto roadmap = std::make_shared<const Roadmap>(loadRoadmap(kDir / "roadmap.json"));
  for (const std::string scene_file : {"", "changed/card_moved.yaml"}) {
    for (const char* name : kProblems) {
      const auto problem = scene::loadProblem(kDir / (std::string(name) + ".yaml"),
                                              scene_file.empty() ? std::filesystem::path() : kDir / scene_file);
      for (bool avoiding : {false, true}) {
        RoadmapQuery in_frame(roadmap, *problem.scene), in_world(roadmap, *problem.scene);
        const geometry::Pose frame = in_frame.fullSpace().frame(), to_frame = frame.inverse(Eigen::Isometry);
        QuerySettings local, world;
        if (avoiding) {
          const geometry::Pose middle = geometry::interpolate(problem.start, problem.goal, 0.5);
          world.avoid = {middle};
          local.avoid = {to_frame * middle};
        }
        const auto a = in_frame.query(stopsIn(to_frame, problem), local);
        const auto b = in_world.queryInWorld(problem, world);
        ASSERT_EQ(a.status, b.status) << name << " " << scene_file;
        ASSERT_EQ(a.waypoints.size(), b.waypoints.size()) << name;
        ASSERT_EQ(a.dense.size(), b.dense.size()) << name;
        for (std::size_t i = 0; i < a.dense.size(); ++i)
          EXPECT_TRUE(b.dense[i].isApprox(frame * a.dense[i], 1e-12)) << name << " state " << i;
        for (std::size_t i = 0; i < a.waypoints.size(); ++i)
          EXPECT_TRUE(b.waypoints[i].isApprox(frame * a.waypoints[i], 1e-12)) << name;
        EXPECT_DOUBLE_EQ(a.length, b.length);
        if (b.success()) {
          EXPECT_TRUE(b.dense.front().isApprox(problem.start, 1e-9)) << name;
          EXPECT_TRUE(b.dense.back().isApprox(problem.goal, 1e-9)) << name;
        }
      }
    }
  }
}

TEST(RoadmapQuery, ADetourAroundAStretchThatBlocksEveryRoute) {
  const auto problem = scene::loadProblem(kDir / "takeout.yaml", kDir / "changed/pillar_front.yaml");
  RoadmapQuery q(std::make_shared<const Roadmap>(loadRoadmap(problem.scene->roadmap_file)), *problem.scene);
  const geometry::Pose to_frame = q.fullSpace().frame().inverse(Eigen::Isometry);
  QuerySettings settings;
  settings.max_bridges = 0;
  settings.grow_time = 0;
  EXPECT_EQ(q.query(to_frame * problem.start, to_frame * problem.goal, settings).status, QueryStatus::NoPath);
  q.forget();
  settings = {};
  settings.time_limit = 60;  // what is planned, not how fast: the detour's planner under the sanitizers
  settings.bridge_time = 30;
  const auto r = q.query(to_frame * problem.start, to_frame * problem.goal, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_GE(r.bridges_planned, 1u);
}

// With no detour planned (bridges off), the query grows the roadmap in the changed scene
// with the automatic builder: a path that passes the independent check, the grown roadmap
// serving the next query, the stored one untouched and back after forget().
TEST(RoadmapQuery, GrowsTheRoadmapInTheSceneWhenEveryRouteIsBlocked) {
  const auto problem = scene::loadProblem(kDir / "takeout.yaml", kDir / "changed/pillar_front.yaml");
  auto stored = std::make_shared<const Roadmap>(loadRoadmap(problem.scene->roadmap_file));
  const std::size_t vertices = stored->vertices().size(), edges = stored->edges().size();
  RoadmapQuery q(stored, *problem.scene);
  const geometry::Pose to_frame = q.fullSpace().frame().inverse(Eigen::Isometry);
  QuerySettings settings;
  settings.max_bridges = 0;
  settings.grow_time = 300;  // what is grown, not how fast (sanitizers)
  settings.seed = 3;
  const auto r = q.query(to_frame * problem.start, to_frame * problem.goal, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_TRUE(r.grew);
  EXPECT_GT(r.vertices_grown, 0u);
  EXPECT_GT(q.roadmap().vertices().size(), vertices);
  std::vector<geometry::Pose> world;
  for (const auto& p : r.waypoints) world.push_back(q.fullSpace().frame() * p);
  const auto check = checkObjectPath(*problem.scene, world);
  EXPECT_TRUE(check.valid) << check.reason;
  // The next query searches the grown roadmap: no growing again.
  const auto again = q.query(to_frame * problem.start, to_frame * problem.goal, settings);
  ASSERT_TRUE(again.success()) << again.reason;
  EXPECT_FALSE(again.grew);
  EXPECT_EQ(stored->vertices().size(), vertices);
  EXPECT_EQ(stored->edges().size(), edges);
  q.forget();
  EXPECT_EQ(q.roadmap().vertices().size(), vertices);
  settings.grow_time = 0;
  EXPECT_EQ(q.query(to_frame * problem.start, to_frame * problem.goal, settings).status, QueryStatus::NoPath);
}

// A start that reaches no vertex by a straight motion (here: none is near enough, the radius
// made tiny; in a replan, a state deep in a passage) is linked by a planned, certified motion.
TEST(RoadmapQuery, AStartNoStraightMotionLinksIsLinkedByAPlannedOne) {
  const auto problem = scene::loadProblem(kDir / "takeout.yaml");
  auto roadmap = std::make_shared<const Roadmap>(loadRoadmap(problem.scene->roadmap_file));
  RoadmapQuery q(roadmap, *problem.scene);
  const geometry::Pose to_frame = q.fullSpace().frame().inverse(Eigen::Isometry);
  // Half-way along a stored edge (free: the scene is the one it was stored for).
  const auto& e = roadmap->edges().at(roadmap->edges().size() / 2);
  const geometry::Pose start = geometry::interpolate(roadmap->vertices()[e.a].pose, roadmap->vertices()[e.b].pose, 0.5);
  ASSERT_GT(roadmap->distance(start, roadmap->vertices()[e.a].pose), 0.002);
  QuerySettings settings;
  settings.connect_radius = settings.max_connect_radius = 0.001;
  settings.link_iterations = 0;
  settings.grow_time = 0;
  const auto unlinked = q.query(start, to_frame * problem.goal, settings);
  EXPECT_EQ(unlinked.status, QueryStatus::StartNotLinked) << unlinked.reason;
  q.forget();
  settings.link_iterations = 3000;
  settings.link_time = 30;  // what is planned, not how fast (sanitizers)
  settings.time_limit = 120;
  const auto r = q.query(start, to_frame * problem.goal, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_GE(r.links_planned, 1u);
  EXPECT_TRUE(r.waypoints.front().isApprox(start, 1e-12));
  EXPECT_TRUE(r.waypoints.back().isApprox(to_frame * problem.goal, 1e-12));
  std::vector<geometry::Pose> world;
  for (const auto& p : r.waypoints) world.push_back(q.fullSpace().frame() * p);
  const auto check = checkObjectPath(*problem.scene, world);
  EXPECT_TRUE(check.valid) << check.reason;
}

// A goal on the table and the way down to it are attached to the table's frame: with the
// card moved, the path still ends straight down onto the goal (not diagonally from where
// the card's frame would have put the pose above it).
TEST(RoadmapQuery, VerticesAttachedToTheTableFollowIt) {
  for (const char* scene_file : {"changed/card_moved.yaml", "changed/card_turned_45.yaml"}) {
    const auto problem = scene::loadProblem(kDir / "takeout.yaml", kDir / scene_file);
    auto roadmap = std::make_shared<const Roadmap>(loadRoadmap(problem.scene->roadmap_file));
    std::size_t attached = 0;
    for (const auto& v : roadmap->vertices()) attached += v.frame == "table";
    EXPECT_GE(attached, 4u) << "the bundled roadmap's table vertices";
    RoadmapQuery q(roadmap, *problem.scene);
    const geometry::Pose frame = q.fullSpace().frame(), to_frame = frame.inverse(Eigen::Isometry);
    const auto r = q.query(to_frame * problem.start, to_frame * problem.goal);
    ASSERT_TRUE(r.success()) << scene_file << ": " << r.reason;
    ASSERT_GE(r.waypoints.size(), 3u);
    const geometry::Pose goal = frame * r.waypoints.back(), before = frame * r.waypoints[r.waypoints.size() - 2];
    const Eigen::Vector3d down = goal.translation() - before.translation();
    EXPECT_NEAR(down.head<2>().norm(), 0.0, 1e-9) << scene_file << ": the last motion is straight down";
    EXPECT_NEAR(down.z(), -0.05, 1e-9) << scene_file;
    EXPECT_TRUE(checkObjectPath(*problem.scene, {before, goal}).valid);
  }
}

TEST(RoadmapQuery, AFrameTheSceneLacksIsRefused) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  Roadmap r = loadRoadmap(kDir / "roadmap.json");
  r.attach(0, "shelf", geometry::Pose::Identity());
  try {
    RoadmapQuery q(std::make_shared<const Roadmap>(r), *scene);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'shelf'"), std::string::npos) << e.what();
  }
}

TEST(KeyConfigurations, PosesInAnotherFrameAttachTheirVertices) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const auto keys = loadKeyConfigurations(kDir / "key_configurations.yaml", *scene);
  bool seen = false;
  for (const auto& pair : keys.pairs)
    if (pair.start_label == "over_table_right" && pair.goal_label == "table_right") {
      seen = true;
      EXPECT_EQ(pair.start_frame, "table");
      EXPECT_EQ(pair.goal_frame, "table");
      // local in the table's frame, the pose itself in the card's
      const geometry::Pose world = scene->framePose("table") * pair.goal_local;
      EXPECT_TRUE(world.isApprox(scene->worldPose("table_right"), 1e-9));
      EXPECT_TRUE((scene->referencePose() * pair.goal).isApprox(world, 1e-9));
    } else if (pair.start_label == "hooked_a") {
      EXPECT_TRUE(pair.start_frame.empty()) << "the reference frame's poses are not attached";
    }
  EXPECT_TRUE(seen);
}

TEST(RoadmapQuery, InvalidStartIsAValueNotAnException) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  RoadmapQuery q(std::make_shared<const Roadmap>(loadRoadmap(kDir / "roadmap.json")), *scene);
  const auto r = q.query(geometry::Pose::Identity(), at(0, 0, -0.1));  // centred in the card
  EXPECT_EQ(r.status, QueryStatus::InvalidStart);
  EXPECT_NE(r.reason.find("card"), std::string::npos);
}

TEST(PathCheck, FindsACollisionTheMotionHides) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const geometry::Pose card = scene->referencePose();
  // Straight through the card's middle: the check names the card.
  const auto r = checkObjectPath(*scene, {card * at(0, 0, -0.06), card * at(0, 0, 0.06)});
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.obstacle, "card");
}

TEST(KeyConfigurations, BadPairIsNamed) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  const auto file = tempFile("keys.yaml");
  std::ofstream(file) << "format: tangle-key-configurations\nversion: 1\npairs:\n  - [hooked_a, nowhere]\n";
  try {
    (void)loadKeyConfigurations(file, *scene);
    FAIL();
  } catch (const scene::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("no pose named 'nowhere'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keys.yaml:4"), std::string::npos) << e.what();
  }
}

TEST(AutoBuilder, ServesARequestTheStraightMotionCannot) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  ObjectSpace space(*scene, Obstacles::Fixtures);
  Roadmap r(RoadmapProvenance{geometryFingerprint(*scene, 0.002), fixturePoses(*scene), "card", 0.002,
                              space.objectRadius(), ""});
  // In front of the card's middle to behind it: the card is in the way.
  const geometry::Pose front = at(0, 0, -0.06), back = at(0, 0, 0.06);
  ASSERT_TRUE(space.isValid(front) && space.isValid(back));
  ASSERT_FALSE(space.checkMotion(front, back).valid);
  AutoBuildSettings settings;
  settings.time_limit = 30;
  settings.seed = 3;
  const scene::Scene padded = withPaddedObject(*scene, settings.certify_padding);
  ObjectSpace certify(padded, Obstacles::Fixtures);
  const auto report = buildRoadmapAutomatically(r, space, certify, *scene, {{"around", front, back}}, settings);
  ASSERT_TRUE(report.served) << "not served in " << report.time_s << " s";
  EXPECT_LT(report.time_s, 30.0);
  // The built roadmap answers the query in the geometry it was built for (the fixtures: the
  // builder samples against them alone, and its planner bridges depend on time), and the path
  // passes the independent check there.
  auto fixtures_only = std::make_shared<scene::Scene>(*scene);
  std::erase_if(fixtures_only->obstacles, [](const scene::Obstacle& o) { return !o.fixture; });
  std::erase_if(fixtures_only->poses, [&](const auto& named) {
    return named.second.frame != "world" && fixtures_only->findObstacle(named.second.frame) == nullptr;
  });
  RoadmapQuery q(std::make_shared<const Roadmap>(r), *fixtures_only);
  const auto path = q.query(front, back);
  ASSERT_TRUE(path.success()) << path.reason;
  std::vector<geometry::Pose> world;
  for (const auto& p : path.waypoints) world.push_back(q.fullSpace().frame() * p);
  EXPECT_TRUE(checkObjectPath(*fixtures_only, world).valid);
}

TEST(AutoBuilder, AnEndInCollisionIsNamed) {
  const auto scene = scene::loadScene(kDir / "scene.yaml");
  ObjectSpace space(*scene, Obstacles::Fixtures);
  AutoBuildSettings settings;
  const scene::Scene padded = withPaddedObject(*scene, settings.certify_padding);
  ObjectSpace certify(padded, Obstacles::Fixtures);
  Roadmap r(RoadmapProvenance{geometryFingerprint(*scene, 0.002), fixturePoses(*scene), "card", 0.002,
                              space.objectRadius(), ""});
  try {
    (void)buildRoadmapAutomatically(r, space, certify, *scene, {{"bad", at(0, 0, -0.06), at(0, 0, 0)}}, settings);
    FAIL() << "a goal in the card was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the goal of 'bad' is in collision with 'card'"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(r.vertices().empty()) << "nothing added before the check";
}

// A real problem from nothing but its start and goal (TakeOut: hooked on hole A -> on the
// table), in the whole scene; then every edge the builder kept passes the independent check
// (FCL meshes at 0.5 mm, not the exact test the builder uses), and the query answers.
TEST(AutoBuilder, ServesTakeOutWithEveryEdgeCertified) {
  const auto problem = scene::loadProblem(kDir / "takeout.yaml");
  const auto& scene = *problem.scene;
  ObjectSpace space(scene, Obstacles::All);
  const geometry::Pose to_frame = space.frame().inverse(Eigen::Isometry);
  Roadmap r(RoadmapProvenance{geometryFingerprint(scene, 0.002), fixturePoses(scene), "card", 0.002,
                              space.objectRadius(), ""});
  AutoBuildSettings settings;
  settings.time_limit = 240;  // a few seconds in Release; room for the sanitizers
  settings.seed = 1;
  const scene::Scene padded = withPaddedObject(scene, settings.certify_padding);
  ObjectSpace certify(padded, Obstacles::All);
  const auto report = buildRoadmapAutomatically(
      r, space, certify, scene, {{"takeout", to_frame * problem.start, to_frame * problem.goal}}, settings);
  ASSERT_TRUE(report.served) << "not served in " << report.time_s << " s";
  ASSERT_GT(r.edges().size(), 10u);
  std::size_t failed = 0;
  for (const auto& e : r.edges()) {
    const std::vector<geometry::Pose> segment{space.frame() * r.vertices()[e.a].pose,
                                              space.frame() * r.vertices()[e.b].pose};
    const auto check = checkObjectPath(scene, segment);
    if (!check.valid) {
      ++failed;
      ADD_FAILURE() << "edge " << e.a << " - " << e.b << " (" << e.length << " m): " << check.reason;
    }
  }
  EXPECT_EQ(failed, 0u) << "of " << r.edges().size() << " edges";
  RoadmapQuery q(std::make_shared<const Roadmap>(r), scene);
  const auto path = q.query(to_frame * problem.start, to_frame * problem.goal);
  ASSERT_TRUE(path.success()) << path.reason;
  std::vector<geometry::Pose> world;
  for (const auto& p : path.waypoints) world.push_back(q.fullSpace().frame() * p);
  EXPECT_TRUE(checkObjectPath(scene, world).valid);
}

// CenterHook as the paper poses it: the ring is taken out, flipped and reinserted. Over seeds
// 1-20 every object path passes its via pose and somewhere has the whole ring off the card
// (its centre farther from the card's plane than the ring's outer radius); the path of
// center_hook_slide (no via) keeps the ring on the card for some seeds.
TEST(RoadmapQuery, CenterHookTakesTheRingOffTheCardForEverySeed) {
  const auto problem = scene::loadProblem(kDir / "center_hook.yaml");
  const auto slide = scene::loadProblem(kDir / "center_hook_slide.yaml");
  ASSERT_EQ(problem.via.size(), 1u);
  auto roadmap = std::make_shared<const Roadmap>(loadRoadmap(kDir / "roadmap.json"));
  RoadmapQuery query(roadmap, *problem.scene);
  const geometry::Pose to_card = problem.scene->referencePose().inverse(Eigen::Isometry);
  const double outer = 0.035 + 0.0025;
  auto leavesTheCard = [&](const QueryResult& r) {
    return std::any_of(r.dense.begin(), r.dense.end(),
                       [&](const geometry::Pose& p) { return std::abs(p.translation().z()) > outer; });
  };
  std::size_t slide_stays = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    QuerySettings s;
    s.seed = seed;
    s.time_limit = 60;
    const auto r = query.query(stopsIn(to_card, problem), s);
    ASSERT_TRUE(r.success()) << seed << ": " << r.reason;
    EXPECT_TRUE(leavesTheCard(r)) << "seed " << seed;
    const geometry::Pose via = to_card * problem.via.front();
    EXPECT_TRUE(std::any_of(r.waypoints.begin(), r.waypoints.end(), [&](const geometry::Pose& w) {
      return w.isApprox(via, 1e-12);
    })) << seed;
    const auto rs = query.query(stopsIn(to_card, slide), s);
    ASSERT_TRUE(rs.success()) << seed << ": " << rs.reason;
    slide_stays += leavesTheCard(rs) ? 0 : 1;
  }
  EXPECT_GT(slide_stays, 0u) << "center_hook_slide never slides: the via would not matter";
}
