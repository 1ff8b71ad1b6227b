// Bad input beyond the scene and problem files (those are test_bad_input.cpp): plan files,
// grasp files and robot descriptions that are truncated, malformed, of another version or
// hold NaN; each is one scene::SceneError naming the file. Through the command line: exit 2,
// one line, and no output file written. The cases are the table in docs/robustness.md.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../TempDir.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/Text.h"
#include "tangle/validation/PlanRecord.h"

using namespace tangle;

namespace {

const std::filesystem::path kSource(TANGLE_SOURCE_DIR);

std::filesystem::path scratch() {
  static const test::TempDir dir("tangle_bad_files");  // this process's own, removed at exit
  return dir.path();
}

std::string read(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto file = scratch() / name;
  std::ofstream(file) << text;
  return file;
}

// A small valid plan file's text: two waypoints of the bundled robot.
std::string validPlanText() {
  const auto model =
      robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", kSource / "robots/pr2_dual_arm.srdf");
  plan::Plan p;
  p.problem = "takeout";
  p.robot = model->name();
  for (const auto& v : model->variables()) p.variables.push_back(v.name);
  plan::Segment s;
  s.kind = plan::SegmentKind::Transit;
  s.arm = "left_arm";
  s.waypoints = {{0.0, model->neutral(), geometry::Pose::Identity(), {}, {}},
                 {1.0, model->neutral(), geometry::Pose::Identity(), {}, {}}};
  p.segments = {s};
  return plan::toJson(p).dump(1);
}

struct Case {
  std::string name, text, says;
};

// Replaces the first occurrence of `from` in `text`.
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

template <class Load>
void expectOneError(const Case& c, const std::string& ext, Load load) {
  const auto file = write(c.name + ext, c.text);
  try {
    load(file);
    ADD_FAILURE() << c.name << ": loaded";
  } catch (const scene::SceneError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.filename().string()), std::string::npos)
        << c.name << ": the message names the file: " << what;
    EXPECT_NE(what.find(c.says), std::string::npos) << c.name << ": expected '" << c.says << "' in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << c.name << ": one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << c.name << ": not a SceneError: " << e.what();
  }
}

int run(const std::string& args) {
  const int status = std::system((std::string(TANGLE_CLI) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// A scene whose fixture changed shape (the card's stand shortened): the stored roadmap is
// revalidated in memory, said in one line, and the file is left as it is.
TEST(ChangedFixture, TheStoredRoadmapIsRevalidatedInMemory) {
  const auto roadmap = kSource / "problems/ring_card/roadmap.json";
  const auto before = std::filesystem::last_write_time(roadmap);
  const auto log = scratch() / "changed_fixture.txt";
  const std::string cmd = std::string(TANGLE_CLI) + " roadmap query takeout --scene " +
                          (kSource / "problems/ring_card/changed/stand_short_5.yaml").string() + " > " + log.string() +
                          " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("revalidated in memory against the scene's fixtures: dropped"), std::string::npos) << text;
  EXPECT_EQ(std::filesystem::last_write_time(roadmap), before);
}

// A port in use is bad input (exit 2), said in one line naming the flags, before serving.
TEST(BadFlags, ServeOnAPortInUse) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  EXPECT_EQ(run("serve --port " + std::to_string(ntohs(addr.sin_port))), 2);
  ::close(fd);
}

TEST(BadFiles, PlanFiles) {
  const std::string good = validPlanText();
  EXPECT_NO_THROW(plan::planFromJson(nlohmann::json::parse(good), "good"));
  EXPECT_NO_THROW(validation::readPlanRecord(nlohmann::json::parse(good), "good"));
  const std::vector<Case> cases{
      {"truncated", good.substr(0, good.size() / 2), "not JSON"},
      {"empty", "", "not JSON"},
      {"not_json", "segments: []", "not JSON"},
      {"wrong_format", edited(good, "\"tangle-plan\"", "\"tangle-scene\""), "format"},
      {"wrong_version", edited(good, "\"version\": 1", "\"version\": 7"), "version"},
      {"unknown_kind", edited(good, "\"transit\"", "\"teleport\""), "unknown kind 'teleport'"},
      {"short_waypoint", edited(good, "\"q\": [", "\"q\": [0.0, "), "q: expected"},
      {"text_for_a_number", edited(good, "\"time\": 1.0", "\"time\": \"soon\""), "time"},
  };
  // The planner's reader and the validator's own refuse the same files, each naming the field.
  for (const auto& c : cases) expectOneError(c, ".json", [](const auto& f) { plan::loadPlan(f); });
  for (const auto& c : cases) expectOneError(c, ".json", [](const auto& f) { validation::loadPlanRecord(f); });
  EXPECT_THROW(plan::loadPlan(scratch() / "no_such_plan.json"), scene::SceneError);
  EXPECT_THROW(validation::loadPlanRecord(scratch() / "no_such_plan.json"), scene::SceneError);
  // The validator's reader is the stricter one: a quaternion 1e-4 off unit length is a
  // rotation only after a repair the planner's reader makes and the validator's refuses.
  auto skewed = nlohmann::json::parse(good);
  skewed["segments"][0]["waypoints"][1]["object"]["orientation"] = {1.0001, 0.0, 0.0, 0.0};
  EXPECT_NO_THROW(plan::planFromJson(skewed, "skewed"));
  try {
    validation::readPlanRecord(skewed, "skewed");
    ADD_FAILURE() << "the validator read a quaternion of norm 1.0001";
  } catch (const scene::SceneError& e) {
    EXPECT_EQ(e.field(), "segments[0].waypoints[1].object.orientation") << e.what();
  }
}

TEST(BadFiles, GraspFiles) {
  const std::string good = read(kSource / "problems/ring_card/ring_grasps.yaml");
  EXPECT_NO_THROW(manipulation::loadGraspSet(write("good.yaml", good)));
  for (const auto& c : std::vector<Case>{
           {"truncated", good.substr(0, good.find("grasps:") + 40), ""},
           {"wrong_format", edited(good, "format: tangle-grasps", "format: tangle-scene"), "format"},
           {"wrong_version", edited(good, "version: 1", "version: 3"), "version"},
           {"nan", edited(good, "pre_grasp_distance: 0.08", "pre_grasp_distance: .nan"), "finite"},
           {"negative_opening", edited(good, "finger_open: 0.015", "finger_open: -0.015"), "finger_open"},
       })
    expectOneError(c, ".yaml", [](const auto& f) { manipulation::loadGraspSet(f); });
  EXPECT_THROW(manipulation::loadGraspSet(scratch() / "no_such_grasps.yaml"), scene::SceneError);
}

TEST(BadFiles, RobotDescriptions) {
  const std::string urdf = read(kSource / "robots/pr2_dual_arm.urdf");
  const auto srdf = kSource / "robots/pr2_dual_arm.srdf";
  for (const auto& c : std::vector<Case>{
           {"truncated", urdf.substr(0, urdf.size() / 2), ""},
           {"not_xml", "robot: pr2", ""},
           {"missing_parent_link", edited(urdf, "<parent link=\"base_link\"/>", "<parent link=\"no_such_link\"/>"), ""},
           {"nan_origin", edited(urdf, "<origin xyz=\"0 0 0.1\"", "<origin xyz=\"0 nan 0.1\""), "nan"},
           {"zero_box", edited(urdf, "<box size=\"0.67 0.67 0.3\"/>", "<box size=\"0.67 0 0.3\"/>"),
            "must be positive"},
       })
    expectOneError(c, ".urdf", [&](const auto& f) { robot::RobotModel::load(f, srdf); });
  const std::string semantic = read(srdf);
  const auto pos = semantic.find("<group name=");
  ASSERT_NE(pos, std::string::npos);
  for (const auto& c : std::vector<Case>{
           {"srdf_unknown_link", edited(semantic, "<chain base_link=\"", "<chain base_link=\"no_such_"), ""},
           {"srdf_state_of_unknown_group",
            edited(semantic, "<group_state name=\"home\" group=\"arms\">",
                   "<group_state name=\"home\" group=\"legs\">"),
            "legs"},
           {"srdf_state_of_unknown_joint",
            edited(semantic, "<joint name=\"r_shoulder_pan_joint\" value=\"-0.4\"/>",
                   "<joint name=\"r_knee\" value=\"-0.4\"/>"),
            "r_knee"},
           {"srdf_unknown_subgroup",
            edited(semantic, "<group name=\"arms\"><group name=\"right_arm\"/>",
                   "<group name=\"arms\"><group name=\"tail\"/>"),
            "tail"},
           {"srdf_end_effector_of_unknown_group",
            edited(semantic, "group=\"right_gripper\" parent_group=\"right_arm\"",
                   "group=\"claw\" parent_group=\"right_arm\""),
            "claw"},
       })
    expectOneError(c, ".srdf",
                   [&](const auto& f) { robot::RobotModel::load(kSource / "robots/pr2_dual_arm.urdf", f); });
  // A mimic joint that follows no joint: the URDF is named (it escaped as std::out_of_range).
  const auto mimic = urdf.find("<mimic joint=\"");
  ASSERT_NE(mimic, std::string::npos);
  std::string bad_mimic = urdf;
  bad_mimic.replace(mimic, 14, "<mimic joint=\"no_such_finger_");
  expectOneError({"mimic_unknown_joint", bad_mimic, "no_such_finger_"}, ".urdf",
                 [&](const auto& f) { robot::RobotModel::load(f, srdf); });
}

TEST(BadFiles, TheCommandLineExitsWith2AndWritesNothing) {
  const auto out = scratch() / "never_written.json";
  std::filesystem::remove(out);
  // A problem file that does not exist, a truncated plan, a roadmap of another geometry.
  EXPECT_EQ(run("plan " + (scratch() / "no_such_problem.yaml").string() + " -o " + out.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto truncated = write("cli_truncated.json", validPlanText().substr(0, 500));
  EXPECT_EQ(run("validate takeout " + truncated.string()), 2);
  EXPECT_EQ(run("roadmap info " + truncated.string()), 2);
  // A problem that does not hold in a changed scene (CenterHook's via pose meets the pillar) is
  // a failed cell of the scene benchmark, named with the loader's reason, not its end.
  {
    const auto report = scratch() / "unposed_scenes.json";
    EXPECT_EQ(run("bench scenes --scene " + (kSource / "problems/ring_card/changed/pillar_front.yaml").string() +
                  " --problem center_hook --runs 1 -q --json " + report.string()),
              0);
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in);
    ASSERT_EQ(j.at("runs").size(), 1u);
    EXPECT_FALSE(j.at("runs")[0].at("valid").get<bool>());
    EXPECT_NE(j.at("runs")[0].at("reason").get<std::string>().find("off_card"), std::string::npos);
  }
  // The placement's flags: a joint an arm moves, one the robot lacks, a shift that is no number.
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --place-robot --place-robot-joints r_elbow_flex_joint"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --place-robot --place-robot-joints no_such_joint"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --place-robot --place-robot-shift nan"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --place-robot --place-robot-turn 270"), 2);
  // The timing's flags: scales outside (0, 1], an unknown timing.
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --velocity-scale 0"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --acceleration-scale 1.5"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --velocity-scale nan"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --timing fast"), 2);
  // --trajectories naming a file, or a folder in a folder that does not exist: before planning.
  const auto a_file = write("not_a_folder.json", "{}");
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --trajectories " + a_file.string()), 2);
  EXPECT_EQ(read(a_file), "{}");
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --trajectories " + (scratch() / "no/such/folder").string()), 2);
  // --set: an unknown name, a number out of range, not whole, not finite, no value.
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --set no_such_setting=1"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --set follow.resolution=5"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --set search.max_grasps=2.5"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --set follow.resolution=nan"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --set follow.resolution"), 2);
  EXPECT_EQ(run("roadmap build takeout --set radius=-1"), 2);
  // Replanning: a truncated plan, a time past a plan's end, a plan for another problem.
  EXPECT_EQ(run("replan takeout " + truncated.string() + " --at 1 -o " + out.string()), 2);
  const auto plan_file = write("cli_plan.json", validPlanText());
  EXPECT_EQ(run("replan takeout " + plan_file.string() + " --at 1e9 -o " + out.string()), 2);
  EXPECT_EQ(run("replan flip_reinsert " + plan_file.string() + " --at 0 -o " + out.string()), 2);
  EXPECT_EQ(run("replan takeout " + plan_file.string() + " --at -1 -o " + out.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  // Another scene's roadmap is refused by the server before it serves anything.
  EXPECT_EQ(run("serve --port 0 --scene " + (kSource / "problems/keychain/scene.yaml").string() + " --roadmap " +
                (kSource / "problems/ring_card/roadmap.json").string()),
            2);
  EXPECT_EQ(run("roadmap prune " + (kSource / "problems/keychain/scene.yaml").string() + " " +
                (kSource / "problems/ring_card/roadmap.json").string() + " -o " + out.string()),
            2);
  EXPECT_FALSE(std::filesystem::exists(out));
  // A problem whose scene's grasp file is broken.
  const auto dir = scratch() / "broken_scene";
  std::filesystem::remove_all(dir);
  std::filesystem::copy(kSource / "problems/ring_card", dir, std::filesystem::copy_options::recursive);
  std::ofstream(dir / "ring_grasps.yaml") << "format: tangle-grasps\nversion: 1\nobject: ring\npre_grasp_distance: [";
  EXPECT_EQ(run("plan " + (dir / "takeout.yaml").string() + " -o " + out.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  // Attaching roadmap vertices: an unknown label or frame, and nothing written.
  const auto attached = scratch() / "never_written_attached.json";
  const std::string attach = "roadmap attach " + (kSource / "problems/ring_card/scene.yaml").string() + " " +
                             (kSource / "problems/ring_card/roadmap.json").string() + " -o " + attached.string();
  EXPECT_EQ(run(attach + " --frame table --label no_such_key"), 2);
  EXPECT_EQ(run(attach + " --frame shelf --label table_right"), 2);
  EXPECT_FALSE(std::filesystem::exists(attached));
  // Numbers that are allowed one by one but never finish or mean nothing, before any work.
  const std::string ring_scene = (kSource / "problems/ring_card/scene.yaml").string();
  EXPECT_EQ(run("grasps generate " + ring_scene + " -o " + out.string() + " --max-depth 0"), 2);
  EXPECT_EQ(run("grasps generate " + ring_scene + " -o " + out.string() + " --samples 10000000"), 2);
  EXPECT_EQ(run("grasps generate " + ring_scene + " -o " + out.string() + " --time-limit 0"), 2);
  EXPECT_EQ(run("plan takeout -o " + out.string() + " --set grasp_generation.squeeze=0.005"), 2);
  for (const char* flags :
       {"object --runs -1", "object --runs 0", "object --time nan", "object --time inf", "object --time -1",
        "object --time 0", "object --time 1e9", "--object-time nan", "--object-runs -1"})
    EXPECT_EQ(run(std::string("bench takeout ") + flags), 2) << flags;
  // A folder where a file belongs, an unknown frame: exit 2 naming it.
  EXPECT_EQ(run("validate takeout " + scratch().string()), 2);
  EXPECT_EQ(run("roadmap info " + scratch().string()), 2);
  EXPECT_EQ(run("bench scenes --before " + scratch().string()), 2);
  EXPECT_EQ(run("plan " + scratch().string() + " -o " + out.string()), 2);
  EXPECT_EQ(run("scene pose " + ring_scene + " --frame nosuch -- 0.5 0 1 1 0 0 0"), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  // Nothing half-written next to the output either.
  for (const auto& e : std::filesystem::directory_iterator(scratch()))
    EXPECT_EQ(e.path().filename().string().find("never_written"), std::string::npos) << e.path();
}

// No command writes over one of its own inputs, --force or not (--force replaces an older
// output): each is pointed at a file it reads, in a copy of the ring-card class, and must exit
// 2 and leave the file as it was.
TEST(BadFiles, NoCommandOverwritesItsOwnInput) {
  const test::TempDir dir("tangle_inputs");
  for (const char* f :
       {"scene.yaml", "takeout.yaml", "roadmap.json", "ring_grasps.yaml", "key_configurations.yaml", "manifest.yaml"})
    std::filesystem::copy_file(kSource / "problems/ring_card" / f, dir / f);
  for (const char* f : {"pr2_dual_arm.urdf", "pr2_dual_arm.srdf"})
    std::filesystem::copy_file(kSource / "robots" / f, dir / f);
  const std::string scene = (dir / "scene.yaml").string(), problem = (dir / "takeout.yaml").string(),
                    roadmap = (dir / "roadmap.json").string(), grasps = (dir / "ring_grasps.yaml").string(),
                    keys = (dir / "key_configurations.yaml").string(), urdf = (dir / "pr2_dual_arm.urdf").string(),
                    srdf = (dir / "pr2_dual_arm.srdf").string();
  std::filesystem::create_hard_link(dir / "scene.yaml", dir / "scene_link.yaml");
  const std::string robot = " --urdf " + urdf + " --srdf " + srdf;
  const std::vector<std::pair<std::string, std::string>> cases{
      {"plan " + problem + robot + " -o " + urdf, urdf},
      {"plan " + problem + robot + " -o " + srdf, srdf},
      {"plan " + problem + " -o " + grasps, grasps},
      {"plan " + problem + " -o " + (dir / "scene_link.yaml").string(), scene},
      {"bench " + problem + " --runs 1 -q --json " + scene, scene},
      {"bench " + problem + " --runs 1 -q --csv " + problem, problem},
      {"bench scenes --scene " + scene + " --problem " + problem + " --runs 1 -q --json " + scene, scene},
      {"roadmap attach " + scene + " " + roadmap + " --frame table --label over_table_right -o " + scene, scene},
      {"roadmap prune " + scene + " " + roadmap + " -o " + scene, scene},
      {"roadmap grow " + scene + " " + keys + " -o " + keys + " --force", keys},
      {"roadmap build " + scene + " -o " + scene + " --force --time 1", scene},
      {"grasps generate " + scene + " -o " + scene + " --force", scene},
  };
  for (const auto& [args, input] : cases) {
    SCOPED_TRACE(args);
    const std::string before = read(input);
    EXPECT_EQ(run(args), 2);
    EXPECT_EQ(read(input), before) << input << " changed";
  }
}

// Whatever a file holds, its error is one printable line of bounded length: no terminal
// escape reaches the terminal, no input is echoed whole.
TEST(BadFiles, AnErrorIsOnePrintableLineWhateverTheFileHeld) {
  const std::string escape = "\x1b[31mred\x1b[0m\nsecond line\t";
  const scene::SceneError e(std::filesystem::path("dir\x1b]0;title\x07/x.yaml"), 3, "name",
                            "got '" + escape + std::string(4 << 20, 'x') + "'");
  const std::string text = e.what();
  EXPECT_LT(text.size(), 1200u);
  for (const char c : text) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << "a control character in: " << text;
  EXPECT_NE(text.find("\\x1b[31mred\\x1b[0m\\nsecond line\\t"), std::string::npos) << text;
  EXPECT_NE(text.find("more characters)"), std::string::npos) << text;
  // A 4 MB one-line YAML file: the message quotes a few dozen characters of it.
  const auto big = write("one_long_line.yaml", std::string(4 << 20, 'y'));
  try {
    (void)scene::loadProblem(big);
    ADD_FAILURE() << "loaded";
  } catch (const scene::SceneError& error) {
    EXPECT_LT(std::string(error.what()).size(), 1200u);
  }
  // UTF-8 is kept, and a cut never splits a character.
  EXPECT_EQ(util::printableLine("Zürich"), "Zürich");
  const std::string cut = util::printableLine(std::string(9, 'a') + "ü" + std::string(50, 'b'), 10);
  EXPECT_EQ(cut.substr(0, 9), std::string(9, 'a'));
  EXPECT_EQ(cut.find('\xc3'), std::string::npos) << cut;
}
