// A user's own task, written from docs/scene-format.md in a new folder, and run only through
// the command line, as a user would: a mesh object (a hexagonal pencil, written here as an
// OBJ file) through a hole of a card, its grasps generated for the robot's hand, its roadmap
// built with no person, then planned and validated. No code knows about pencils.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "../TempDir.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

int run(const std::string& args) {
  const std::string cmd = std::string(TANGLE_CLI) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// 8 mm across the flats, 100 mm long, along its z; vertices 30 degrees off its x axis.
void writePencil(const std::filesystem::path& file) {
  std::ofstream out(file);
  out << "# a hexagonal pencil, 8 mm across flats, 100 mm long, along z\n";
  const double a = 0.008 / std::sqrt(3.0), half = 0.05;
  for (double z : {-half, half})
    for (int k = 0; k < 6; ++k) {
      const double t = std::numbers::pi / 6 + k * std::numbers::pi / 3;
      out << "v " << a * std::cos(t) << " " << a * std::sin(t) << " " << z << "\n";
    }
  out << "v 0 0 " << -half << "\nv 0 0 " << half << "\n";
  for (int k = 0; k < 6; ++k) {
    const int k2 = (k + 1) % 6;
    out << "f " << k + 1 << " " << k2 + 1 << " " << k2 + 7 << "\n";
    out << "f " << k + 1 << " " << k2 + 7 << " " << k + 7 << "\n";
    out << "f 13 " << k2 + 1 << " " << k + 1 << "\n";
    out << "f 14 " << k + 7 << " " << k2 + 7 << "\n";
  }
}

void writeTask(const test::TempDir& dir) {
  writePencil(dir / "pencil.obj");
  std::ofstream(dir / "scene.yaml") << R"(format: tangle-scene
version: 1
name: pencil_card
robot: pr2_dual_arm
reference_frame: card
roadmap: roadmap.json
obstacles:
  - name: card
    fixture: true
    shape: {type: card, width: 0.16, height: 0.08, thickness: 0.004, holes: [{center: [-0.035, 0.0], radius: 0.012}, {center: [0.035, 0.0], radius: 0.012}]}
    pose: {position: [0.50, 0.0, 1.050], orientation: [0.5, 0.5, 0.5, 0.5]}
  - name: post
    fixture: true
    shape: {type: box, size: [0.004, 0.016, 0.29]}
    pose: {position: [0.50, 0.0, 0.865]}
  - name: table
    shape: {type: box, size: [0.60, 1.00, 0.04]}
    pose: {position: [0.65, 0.0, 0.70]}
object:
  name: pencil
  grasps: pencil_grasps.yaml
  shape: {type: mesh, file: pencil.obj}
poses:
  in_hole_a: {position: [-0.035, -0.007, 0.0], orientation: [1, 0, 0, 0]}
  in_hole_b: {position: [0.035, -0.007, 0.0], orientation: [1, 0, 0, 0]}
  table_right: {frame: table, position: [-0.29, -0.20, 0.0243], orientation: [0.70711, 0.0, 0.70711, 0.0]}
)";
  std::ofstream(dir / "take_out.yaml")
      << "format: tangle-problem\nversion: 1\nname: take_out\nscene: scene.yaml\n"
         "start: in_hole_a\ngoal: table_right\nrobot_start: {state: home}\ntime_limit: 120\n";
  std::ofstream(dir / "change_hole.yaml")
      << "format: tangle-problem\nversion: 1\nname: change_hole\nscene: scene.yaml\n"
         "start: in_hole_a\ngoal: in_hole_b\nrobot_start: {state: home}\ntime_limit: 120\n";
  std::ofstream(dir / "manifest.yaml") << "format: tangle-problem-class\nversion: 1\nname: pencil_card\n"
                                          "description: a pencil through a card's hole\nscene: scene.yaml\n"
                                          "problems: [take_out.yaml, change_hole.yaml]\n";
}

}  // namespace

TEST(OwnTask, AMeshObjectFromTheDocsPlansWithGeneratedGraspsAndABuiltRoadmap) {
  test::TempDir dir("tangle_own_task");
  writeTask(dir);
  const std::string scene = (dir / "scene.yaml").string();
  // Level 2 without its grasp file: one clear error, exit 2, before any planning.
  EXPECT_EQ(run("plan " + (dir / "take_out.yaml").string() + " -o " + (dir / "none.json").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "none.json"));

  ASSERT_EQ(run("grasps generate " + scene), 0);
  const auto grasps = manipulation::loadGraspSetFor(*scene::loadScene(scene));
  EXPECT_GE(grasps.grasps.size(), 8u);
  EXPECT_EQ(run("grasps generate " + scene), 2) << "an existing grasp file is replaced only with --force";

  ASSERT_EQ(run("roadmap build " + scene + " -o " + (dir / "roadmap.json").string() + " --seed 1 --time 600"), 0);
  for (const char* problem : {"take_out", "change_hole"}) {
    const std::string plan = (dir / (std::string(problem) + ".json")).string();
    const std::string file = (dir / (std::string(problem) + ".yaml")).string();
    EXPECT_EQ(run("plan " + file + " --seed 1 -o " + plan), 0) << problem;
    EXPECT_EQ(run("validate " + file + " " + plan), 0) << problem;
  }
  // Seed 2 hands the pencil over with the wrists passing close: between two path states
  // they touched (the validator saw it) until following checked the motion between states.
  const std::string plan = (dir / "take_out_2.json").string();
  EXPECT_EQ(run("plan " + (dir / "take_out.yaml").string() + " --seed 2 -o " + plan), 0);
  EXPECT_EQ(run("validate " + (dir / "take_out.yaml").string() + " " + plan), 0);
}

// The keychain class (problems/keychain) loads: its problems check, its
// generated grasps fit the key.
TEST(OwnTask, TheKeychainClassLoadsAndItsGraspsFit) {
  const std::filesystem::path dir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/keychain";
  const auto cls = scene::loadProblemClass(dir);
  ASSERT_EQ(cls.problems.size(), 3u);
  for (const auto& p : cls.problems) {
    const auto problem = scene::loadProblem(p.file);
    EXPECT_EQ(problem.scene->object.name, "key");
  }
  const auto scene = scene::loadScene(dir / "scene.yaml");
  const auto grasps = manipulation::loadGraspSetFor(*scene);
  EXPECT_EQ(grasps.grasps.size(), 32u);
}

// The coat-hanger class (problems/coat_hanger, geometry by scripts/make_coat_hanger.py) loads,
// its generated grasps fit the hanger, and the start is really hooked: the hanger slides along
// the rail between the bracket and the other hanger, but comes neither straight up (the rail
// meets its neck, then the shelf its hook) nor sideways.
TEST(OwnTask, TheCoatHangerClassLoadsAndItsHangerIsHooked) {
  const std::filesystem::path dir = std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/coat_hanger";
  const auto cls = scene::loadProblemClass(dir);
  ASSERT_EQ(cls.problems.size(), 3u);
  for (const auto& p : cls.problems) EXPECT_EQ(scene::loadProblem(p.file).scene->object.name, "hanger");
  const auto scene = scene::loadScene(dir / "scene.yaml");
  EXPECT_EQ(manipulation::loadGraspSetFor(*scene).grasps.size(), 32u);

  object_planning::ObjectSpace space(*scene, object_planning::Obstacles::All);
  const auto& hung = scene->poses.at("hung_a");
  ASSERT_EQ(hung.frame, "rail");
  const geometry::Pose reference = scene->referencePose();
  const auto moved = [&](double x, double y, double z) {
    return geometry::Pose(reference.inverse() * Eigen::Translation3d(x, y, z) * reference * hung.pose);
  };
  EXPECT_TRUE(space.isValid(moved(0, 0, 0)));
  EXPECT_TRUE(space.isValid(moved(-0.05, 0, 0))) << "slides towards the bracket";
  EXPECT_TRUE(space.isValid(moved(0.05, 0, 0))) << "slides towards the other hanger";
  EXPECT_FALSE(space.isValid(moved(-0.09, 0, 0))) << "the bracket";
  EXPECT_FALSE(space.isValid(moved(0.10, 0, 0))) << "the other hanger";
  for (const double up : {0.025, 0.035, 0.06}) EXPECT_FALSE(space.isValid(moved(0, 0, up))) << up;
  for (const double side : {-0.03, 0.03}) EXPECT_FALSE(space.isValid(moved(0, side, 0))) << side;
}
