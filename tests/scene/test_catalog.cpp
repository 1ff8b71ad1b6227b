// Problems and robots found from their folders: the bundled class manifest, names and paths
// resolved, a user's own class folder, robots named in scenes and problems, package:// URIs,
// and the robot requirements of level 2 refused at load with one line naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "../TempDir.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/AtomicFile.h"
#include "tangle/util/DataPaths.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

void write(const std::filesystem::path& file, const std::string& text) { std::ofstream(file) << text; }

std::string errorOf(auto&& f) {
  try {
    f();
  } catch (const scene::SceneError& e) {
    return e.what();
  }
  return "no error";
}

// A class folder with a copy of the bundled scene (its files by absolute path) and two problems.
void writeClass(const std::filesystem::path& folder, const std::string& name, const std::string& problem_name) {
  std::filesystem::create_directories(folder);
  const auto ring = kSource / "problems/ring_card";
  write(folder / "scene.yaml",
        "format: tangle-scene\nversion: 1\nname: copy\nrobot: pr2_dual_arm\nreference_frame: card\nroadmap: " +
            (ring / "roadmap.json").string() +
            "\nobstacles:\n  - name: card\n    fixture: true\n    shape: {type: card, width: 0.16, height: 0.08, "
            "thickness: 0.004,"
            " holes: [{center: [-0.035, 0.0], radius: 0.012}, {center: [0.035, 0.0], radius: 0.012}]}\n"
            "    pose: {position: [0.50, 0.0, 1.050], orientation: [0.5, 0.5, 0.5, 0.5]}\n"
            "object:\n  name: ring\n  grasps: " +
            (ring / "ring_grasps.yaml").string() +
            "\n  shape: {type: ring, major_radius: 0.035, minor_radius: 0.0025, gap_angle: 0.2618}\n");
  write(folder / "a.yaml", "format: tangle-problem\nversion: 1\nname: " + problem_name +
                               "\nscene: scene.yaml\nstart: {position: [0, 0, 0.1]}\ngoal: {position: [0, 0, 0.2]}\n");
  write(folder / "manifest.yaml",
        "format: tangle-problem-class\nversion: 1\nname: " + name + "\nscene: scene.yaml\nproblems: [a.yaml]\n");
}

}  // namespace

TEST(Catalog, TheBundledClassesListTheirProblems) {
  const auto classes = scene::discoverProblemClasses(kSource / "problems");
  ASSERT_FALSE(classes.empty());
  std::size_t problems = 0;
  for (const auto& c : classes) {
    EXPECT_FALSE(c.problems.empty()) << c.name;
    for (const auto& p : c.problems) {
      EXPECT_TRUE(std::filesystem::exists(p.file)) << p.file;
      EXPECT_EQ(p.problem_class, c.name);
      EXPECT_NO_THROW((void)scene::loadProblem(p.file)) << p.file;
      ++problems;
    }
  }
  EXPECT_GE(problems, 4u);
  const auto ring = std::find_if(classes.begin(), classes.end(), [](const auto& c) { return c.name == "ring_card"; });
  ASSERT_NE(ring, classes.end());
  ASSERT_EQ(ring->problems.size(), 5u);  // the paper's four and center_hook_slide
  ASSERT_TRUE(ring->problems[0].reference.has_value());
  EXPECT_DOUBLE_EQ(ring->problems[0].reference->time_mean_s, 85.6);
  EXPECT_EQ(ring->changed_scenes.size(), 20u);
}

TEST(Catalog, ResolvesNamesQualifiedNamesAndPaths) {
  const auto classes = scene::discoverProblemClasses(kSource / "problems");
  const auto takeout = kSource / "problems/ring_card/takeout.yaml";
  EXPECT_TRUE(std::filesystem::equivalent(scene::resolveProblemFile("takeout", classes), takeout));
  EXPECT_TRUE(std::filesystem::equivalent(scene::resolveProblemFile("ring_card/takeout", classes), takeout));
  EXPECT_TRUE(std::filesystem::equivalent(scene::resolveProblemFile(takeout.string(), classes), takeout));
  const auto e = errorOf([&] { (void)scene::resolveProblemFile("nowhere", classes); });
  EXPECT_NE(e.find("nowhere"), std::string::npos) << e;
  EXPECT_NE(e.find("takeout"), std::string::npos) << e;  // the known ones are listed
}

TEST(Catalog, AUsersOwnClassFolderAndAnAmbiguousName) {
  test::TempDir dir("tangle_catalog");
  writeClass(dir / "first", "first", "same");
  writeClass(dir / "second", "second", "same");
  const auto classes = scene::discoverProblemClasses(dir.path());
  ASSERT_EQ(classes.size(), 2u);
  EXPECT_EQ(classes[0].name, "first");
  const auto e = errorOf([&] { (void)scene::resolveProblemFile("same", classes); });
  EXPECT_NE(e.find("first/same"), std::string::npos) << e;
  EXPECT_NE(e.find("second/same"), std::string::npos) << e;
  EXPECT_TRUE(std::filesystem::equivalent(scene::resolveProblemFile("second/same", classes), dir / "second/a.yaml"));
  const auto c = scene::classOfScene(dir / "second/scene.yaml", classes);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->name, "second");
}

// Classes outside the tree: a folder of classes from --problems, a class folder itself from
// $TANGLE_PROBLEM_PATH, both before the bundled ones; a class name taken earlier is left out
// and said; a problem name two classes share is named class/problem; a copied class's scene
// finds its class wherever it lies.
TEST(Catalog, ClassesOnTheSearchPathAreFoundByName) {
  test::TempDir dir("tangle_catalog");
  writeClass(dir / "mine/hooks", "hooks", "takeout");        // shares a bundled problem's name
  writeClass(dir / "mine/again", "ring_card", "other");      // a bundled class's name, from --problems
  writeClass(dir / "elsewhere", "elsewhere", "unique_one");  // a class folder named on the path itself
  ASSERT_EQ(setenv("TANGLE_PROBLEM_PATH", (dir / "elsewhere").c_str(), 1), 0);
  const auto path = scene::problemSearchPath({dir / "mine"});
  ASSERT_EQ(path.size(), 3u);
  EXPECT_EQ(path[0], dir / "mine");
  EXPECT_EQ(path[1], dir / "elsewhere");
  std::vector<scene::SceneError> unreadable;
  const auto classes = scene::problemClassesOnPath({dir / "mine"}, &unreadable);
  unsetenv("TANGLE_PROBLEM_PATH");
  std::vector<std::string> names;
  for (const auto& c : classes) names.push_back(c.name);
  EXPECT_EQ(std::count(names.begin(), names.end(), "ring_card"), 1);
  EXPECT_NE(std::find(names.begin(), names.end(), "hooks"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "elsewhere"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "keychain"), names.end());  // the bundled ones follow
  // The first ring_card on the path is the user's; the bundled one is left out and said.
  const auto first = std::find(names.begin(), names.end(), "ring_card") - names.begin();
  EXPECT_EQ(classes[static_cast<std::size_t>(first)].folder, dir / "mine/again");
  ASSERT_EQ(unreadable.size(), 1u);
  EXPECT_NE(std::string(unreadable[0].what()).find("is taken by"), std::string::npos) << unreadable[0].what();
  EXPECT_TRUE(std::filesystem::equivalent(scene::resolveProblemFile("unique_one", classes), dir / "elsewhere/a.yaml"));
  EXPECT_TRUE(
      std::filesystem::equivalent(scene::resolveProblemFile("hooks/takeout", classes), dir / "mine/hooks/a.yaml"));
  // Only the user's ring_card is on this path, so takeout is hooks' alone here; with the
  // bundled class too, the name is shared and both qualified names are offered.
  auto with_bundled = classes;
  for (const auto& c : scene::bundledProblemClasses())
    if (c.name == "ring_card") with_bundled.push_back(c);
  const auto e = errorOf([&] { (void)scene::resolveProblemFile("takeout", with_bundled); });
  EXPECT_NE(e.find("hooks/takeout"), std::string::npos) << e;
  EXPECT_NE(e.find("ring_card/takeout"), std::string::npos) << e;
  // A class copied anywhere: its scene finds it beside itself, on no path.
  std::filesystem::copy(dir / "elsewhere", dir / "copied", std::filesystem::copy_options::recursive);
  const auto found = scene::findClassOfScene(dir / "copied/scene.yaml", classes);
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(found->folder, dir / "copied");
  EXPECT_FALSE(scene::findClassOfScene(dir / "nowhere/scene.yaml", classes).has_value());
  // The command line: listed from TANGLE_PROBLEM_PATH, checked by name from --problems.
  auto status = [](const std::string& cmd, const std::string& out = "/dev/null") {
    const int s = std::system((cmd + " > " + out + " 2>/dev/null").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  const std::string cli = TANGLE_CLI;
  const auto listed = dir / "listed.json";
  EXPECT_EQ(
      status("TANGLE_PROBLEM_PATH=" + (dir / "elsewhere").string() + " " + cli + " problems --json", listed.string()),
      0);
  std::ifstream in(listed);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"unique_one\""), std::string::npos) << text.substr(0, 400);
  EXPECT_EQ(status(cli + " --problems " + (dir / "mine").string() + " scene check hooks/takeout"), 0);
  EXPECT_EQ(status(cli + " scene check hooks/takeout"), 2);  // not on the path without it
  EXPECT_EQ(status(cli + " --problems " + (dir / "no_such_folder").string() + " problems"), 2);
}

TEST(Catalog, ABadManifestNamesItsFile) {
  test::TempDir dir("tangle_catalog");
  writeClass(dir / "c", "c", "p");
  write(dir / "c/manifest.yaml",
        "format: tangle-problem-class\nversion: 1\nname: c\nscene: scene.yaml\nproblems: [missing.yaml]\n");
  const auto e = errorOf([&] { (void)scene::discoverProblemClasses(dir.path()); });
  EXPECT_NE(e.find("manifest.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("missing.yaml"), std::string::npos) << e;
  // Asked to go on: the broken class is left out and said, the good one found.
  writeClass(dir / "d", "d", "q");
  std::vector<scene::SceneError> unreadable;
  const auto classes = scene::discoverProblemClasses(dir.path(), &unreadable);
  ASSERT_EQ(classes.size(), 1u);
  EXPECT_EQ(classes[0].name, "d");
  ASSERT_EQ(unreadable.size(), 1u);
  EXPECT_NE(std::string(unreadable[0].what()).find("missing.yaml"), std::string::npos);
  EXPECT_TRUE(std::filesystem::equivalent(scene::resolveProblemFile("q", classes), dir / "d/a.yaml"));
}

TEST(Robots, BundledRobotsAreFoundAndNamedInScenesAndProblems) {
  const auto robots = scene::discoverRobots(kSource / "robots");
  std::vector<std::string> names;
  for (const auto& r : robots) names.push_back(r.name);
  EXPECT_EQ(names, (std::vector<std::string>{"panda_dual_arm", "pr2_dual_arm", "pr2_one_arm"}));  // sorted
  test::TempDir dir("tangle_catalog");
  writeClass(dir / "c", "c", "p");
  const auto problem = scene::loadProblem(dir / "c/a.yaml");
  ASSERT_TRUE(problem.scene->robot.has_value());
  EXPECT_EQ(problem.scene->robot->urdf.filename(), "pr2_dual_arm.urdf");
  EXPECT_EQ(scene::robotFor(problem).urdf.filename(), "pr2_dual_arm.urdf");
  // An unknown robot, in the scene or as the override, is one error naming it.
  std::string text;
  {
    std::ifstream in(dir / "c/scene.yaml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("robot: pr2_dual_arm"), 19, "robot: no_such_bot");
  write(dir / "c/scene.yaml", text);
  const auto e = errorOf([&] { (void)scene::loadProblem(dir / "c/a.yaml"); });
  EXPECT_NE(e.find("scene.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_bot"), std::string::npos) << e;
  EXPECT_NE(e.find("pr2_dual_arm"), std::string::npos) << e;  // the known ones
  const auto bundled = scene::loadProblem(kSource / "problems/ring_card/takeout.yaml");
  const auto e2 = errorOf([&] { (void)scene::robotFor(bundled, "no_such_bot"); });
  EXPECT_NE(e2.find("--robot"), std::string::npos) << e2;
}

TEST(Robots, PackageUrisResolveAgainstTheSearchPath) {
  test::TempDir dir("tangle_package");
  std::filesystem::create_directories(dir / "my_robot/meshes");
  std::filesystem::copy_file(std::filesystem::path(TANGLE_TEST_DATA) / "tetrahedron.dae",
                             dir / "my_robot/meshes/tetra.dae");
  const std::vector<std::filesystem::path> search{dir.path()};
  EXPECT_EQ(util::resolvePackageUri("package://my_robot/meshes/tetra.dae", search), dir / "my_robot/meshes/tetra.dae");
  EXPECT_TRUE(util::resolvePackageUri("package://other/meshes/tetra.dae", search).empty());
  EXPECT_TRUE(util::resolvePackageUri("package://my_robot/", search).empty());
  EXPECT_TRUE(util::resolvePackageUri("file:///etc/hosts", search).empty());
  // Confined to the package: no step out of it, even to a file that exists.
  EXPECT_THROW(util::resolvePackageUri("package://my_robot/../my_robot/meshes/tetra.dae", search),
               std::invalid_argument);
  EXPECT_THROW(util::resolvePackageUri("package://my_robot/meshes/../../../../etc/hostname", search),
               std::invalid_argument);
  EXPECT_THROW(util::resolvePackageUri("package://my_robot//etc/hostname", search), std::invalid_argument);
  // Through the robot loader: a URDF whose link mesh is a package:// URI, found by TANGLE_PACKAGE_PATH.
  std::filesystem::create_directories(dir / "description");  // not beside the package: only the search path finds it
  write(
      dir / "description/r.urdf",
      R"(<robot name="r"><link name="base"><collision><geometry><mesh filename="package://my_robot/meshes/tetra.dae"/></geometry></collision></link></robot>)");
  write(dir / "description/r.srdf", R"(<robot name="r"></robot>)");
  ::setenv("TANGLE_PACKAGE_PATH", dir.path().c_str(), 1);
  const auto model = robot::RobotModel::load(dir / "description/r.urdf", dir / "description/r.srdf");
  ::unsetenv("TANGLE_PACKAGE_PATH");
  ASSERT_EQ(model->links().size(), 1u);
  EXPECT_EQ(model->links()[0].collision.size(), 1u);
  const auto e =
      errorOf([&] { (void)robot::RobotModel::load(dir / "description/r.urdf", dir / "description/r.srdf"); });
  EXPECT_NE(e.find("package://my_robot"), std::string::npos) << e;
  EXPECT_NE(e.find("TANGLE_PACKAGE_PATH"), std::string::npos) << e;
}

TEST(Robots, LevelTwoNeedsAGrippingArmAndWithTwoARestState) {
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  EXPECT_NO_THROW(robot::requireGrippingArms(*model, "tucked"));
  auto e = errorOf([&] { robot::requireGrippingArms(*model, "folded"); });
  EXPECT_NE(e.find("pr2_dual_arm.srdf"), std::string::npos) << e;
  EXPECT_NE(e.find("folded"), std::string::npos) << e;
  EXPECT_NE(e.find("tucked"), std::string::npos) << e;               // the known states
  e = errorOf([&] { robot::requireGrippingArms(*model, "open"); });  // a gripper's state: sets no arm joint
  EXPECT_NE(e.find("every arm joint"), std::string::npos) << e;
  // One end effector: a one-armed robot, which needs no rest state; none: refused naming the SRDF.
  test::TempDir dir("tangle_robot");
  std::ifstream in(kSource / "robots/pr2_dual_arm.srdf");
  std::string srdf((std::istreambuf_iterator<char>(in)), {});
  const auto at = srdf.find("  <end_effector name=\"left_hand\"");
  srdf.erase(at, srdf.find('\n', at) - at);
  write(dir / "one_arm.srdf", srdf);
  const auto one = robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", dir / "one_arm.srdf");
  EXPECT_NO_THROW(robot::requireGrippingArms(*one, "folded"));
  const auto right = srdf.find("  <end_effector name=\"right_hand\"");
  srdf.erase(right, srdf.find('\n', right) - right);
  write(dir / "no_arm.srdf", srdf);
  const auto none = robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", dir / "no_arm.srdf");
  e = errorOf([&] { robot::requireGrippingArms(*none, "tucked"); });
  EXPECT_NE(e.find("no_arm.srdf"), std::string::npos) << e;
  EXPECT_NE(e.find("no arm with an end effector"), std::string::npos) << e;
}

TEST(AtomicFile, APlantedSymlinkIsNeverFollowedAndNothingIsLeftOnError) {
  test::TempDir dir("tangle_atomic");
  write(dir / "victim", "precious");
  std::filesystem::create_symlink(dir / "victim", dir / "out.json.tmp");  // the old fixed temporary name
  util::writeFileAtomically(dir / "out.json", "new");
  std::ifstream victim(dir / "victim");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(victim)), {}), "precious");
  EXPECT_FALSE(std::filesystem::is_symlink(dir / "out.json"));
  std::ifstream out(dir / "out.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(out)), {}), "new");
  // A file in a folder that does not exist: an error, and no temporary file anywhere.
  EXPECT_THROW(util::writeFileAtomically(dir / "no/such/out.json", "x"), std::runtime_error);
  EXPECT_THROW(util::writeFileAtomically(dir.path(), "x"), std::runtime_error);  // a folder
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
  EXPECT_EQ(files, 3u);  // victim, the symlink, out.json
}

TEST(AtomicFile, AStaleTemporaryFileOfAKilledWriteIsRemovedByTheNextWrite) {
  test::TempDir dir("tangle_atomic_stale");
  const auto old_time = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
  write(dir / "roadmap.json.Ab3xZ9.tmp", std::string(1000, 'x'));  // a write killed an hour ago
  std::filesystem::last_write_time(dir / "roadmap.json.Ab3xZ9.tmp", old_time);
  write(dir / "roadmap.json.Qq1111.tmp", "in progress");  // another write, just begun
  write(dir / "other.json.Ab3xZ9.tmp", "another file's");
  std::filesystem::last_write_time(dir / "other.json.Ab3xZ9.tmp", old_time);
  write(dir / "roadmap.json.notes.tmp", "not a temporary name");
  std::filesystem::last_write_time(dir / "roadmap.json.notes.tmp", old_time);
  util::writeFileAtomically(dir / "roadmap.json", "new");
  EXPECT_FALSE(std::filesystem::exists(dir / "roadmap.json.Ab3xZ9.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "roadmap.json.Qq1111.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "other.json.Ab3xZ9.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "roadmap.json.notes.tmp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "roadmap.json"));
}
