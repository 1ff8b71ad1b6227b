// Bad scene and problem files: each gives one SceneError that names the file, the field
// and the line. The table doubles as the reference of docs/scene-format.md.
#include <gtest/gtest.h>

#include <fstream>

#include "../TempDir.h"
#include "tangle/scene/SceneLoader.h"

using namespace tangle;

namespace {

const char* kGoodScene = R"(format: tangle-scene
version: 1
name: small
reference_frame: card
obstacles:
  - name: card
    fixture: true
    shape: {type: card, width: 0.16, height: 0.08, thickness: 0.004,
            holes: [{center: [-0.035, 0.0], radius: 0.012}, {center: [0.035, 0.0], radius: 0.012}]}
    pose: {position: [0.5, 0, 0.9], orientation: [1, 0, 0, 0]}
object:
  name: ring
  shape: {type: ring, major_radius: 0.035, minor_radius: 0.0025, gap_angle: 0.2618}
poses:
  above: {position: [0, 0, 0.1]}
  inside: {position: [0, 0, 0]}
)";

const char* kGoodProblem = R"(format: tangle-problem
version: 1
name: p
scene: scene.yaml
start: above
goal: {position: [0, 0, -0.1], orientation: [1, 0, 0, 0]}
time_limit: 10
)";

struct Case {
  const char* name;
  const char* file;                 // which file gets the text: "scene" or "problem"
  std::string text;                 // its content ("" = leave the file out)
  std::vector<std::string> expect;  // substrings of the error
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test table: '" + from + "' not in the base text");
  return text.replace(at, from.size(), to);
}

std::vector<Case> cases() {
  const std::string s = kGoodScene, p = kGoodProblem;
  return {
      {"missing_scene_file",
       "problem",
       replace(p, "scene: scene.yaml", "scene: nowhere.yaml"),
       {"problem.yaml:4", "scene", "file not found", "nowhere.yaml"}},
      {"missing_problem_file", "problem", "", {"problem.yaml", "file not found"}},
      {"yaml_syntax", "scene", replace(s, "name: small", "name: [small"), {"scene.yaml:", "YAML syntax error"}},
      {"wrong_type",
       "scene",
       replace(s, "thickness: 0.004", "thickness: thin"),
       {"scene.yaml:8", "obstacles[0].shape.thickness", "expected a number, got 'thin'"}},
      {"negative_size",
       "scene",
       replace(s, "width: 0.16", "width: -0.16"),
       {"scene.yaml:8", "obstacles[0].shape.width", "must be positive"}},
      {"non_unit_quaternion",
       "scene",
       replace(s, "orientation: [1, 0, 0, 0]", "orientation: [1, 0.5, 0, 0]"),
       {"scene.yaml:10", "obstacles[0].pose.orientation", "norm 1"}},
      {"unknown_key",
       "scene",
       replace(s, "    fixture: true", "    fixture: true\n    colour: red"),
       {"scene.yaml:8", "obstacles[0].colour", "unknown key 'colour'"}},
      {"missing_key",
       "scene",
       replace(s, "  name: ring\n", ""),
       {"scene.yaml:12", "object", "missing required key 'name'"}},
      {"unknown_shape",
       "scene",
       replace(s, "type: ring", "type: donut"),
       {"scene.yaml:13", "object.shape.type", "unknown shape type 'donut'"}},
      {"not_a_number_nan",
       "scene",
       replace(s, "minor_radius: 0.0025", "minor_radius: .nan"),
       {"object.shape.minor_radius", "finite"}},
      {"infinite",
       "scene",
       replace(s, "position: [0, 0, 0.1]", "position: [0, .inf, 0.1]"),
       {"poses.above.position", "finite"}},
      {"wrong_list_length",
       "scene",
       replace(s, "position: [0.5, 0, 0.9]", "position: [0.5, 0]"),
       {"scene.yaml:10", "obstacles[0].pose.position", "list of 3 numbers"}},
      {"wrong_format",
       "scene",
       replace(s, "format: tangle-scene", "format: something-else"),
       {"scene.yaml:1", "format", "expected 'tangle-scene'"}},
      {"wrong_version",
       "scene",
       replace(s, "version: 1", "version: 7"),
       {"scene.yaml:2", "version", "reads version 1"}},
      {"impossible_ring",
       "scene",
       replace(s, "minor_radius: 0.0025", "minor_radius: 0.05"),
       {"object.shape", "smaller than major_radius"}},
      {"hole_outside_card",
       "scene",
       replace(s, "center: [0.035, 0.0]", "center: [0.075, 0.0]"),
       {"obstacles[0].shape", "does not fit"}},
      {"unknown_contact_plugin",
       "scene",
       replace(s, "reference_frame: card", "reference_frame: card\ncontact_tests: [split_ring_plate, exact_magic]"),
       {"scene.yaml:5", "contact_tests[1]", "no contact-test plug-in named 'exact_magic'", "known: split_ring_plate"}},
      {"repeated_contact_plugin",
       "scene",
       replace(s, "reference_frame: card",
               "reference_frame: card\ncontact_tests: [split_ring_plate, split_ring_plate]"),
       {"scene.yaml:5", "contact_tests[1]", "listed twice"}},
      {"duplicate_name", "scene", replace(s, "  name: ring", "  name: card"), {"object.name", "used twice"}},
      {"missing_mesh",
       "scene",
       replace(s, "type: ring, major_radius: 0.035, minor_radius: 0.0025, gap_angle: 0.2618",
               "type: mesh, file: ring.stl"),
       {"object.shape.file", "file not found", "ring.stl"}},
      {"unknown_frame",
       "scene",
       replace(s, "reference_frame: card", "reference_frame: table"),
       {"scene.yaml:4", "reference_frame", "no obstacle named 'table'"}},
      {"start_in_collision",
       "problem",
       replace(p, "start: above", "start: inside"),
       {"problem.yaml:5", "start", "'inside' is in collision with 'card'"}},
      {"goal_in_collision",
       "problem",
       replace(p, "position: [0, 0, -0.1]", "position: [0, 0, 0]"),
       {"problem.yaml:6", "goal", "in collision with 'card'"}},
      {"unknown_pose",
       "problem",
       replace(p, "start: above", "start: nowhere"),
       {"problem.yaml:5", "start", "no pose named 'nowhere'"}},
      {"negative_time_limit",
       "problem",
       replace(p, "time_limit: 10", "time_limit: -1"),
       {"problem.yaml:7", "time_limit", "must be positive"}},
      {"top_level_not_a_map", "scene", "- just\n- a list\n", {"scene.yaml:1", "expected a map"}},
      // Numbers that are finite but not sizes of a scene: a 1e154 card (every pose was "free"),
      // 1e8 segments (gigabytes before any error), a position a light-second away.
      {"huge_size",
       "scene",
       replace(s, "width: 0.16", "width: 1e154"),
       {"scene.yaml:8", "obstacles[0].shape.width", "at most 1000 m"}},
      {"huge_segment_count",
       "scene",
       replace(s, "gap_angle: 0.2618}", "gap_angle: 0.2618, major_segments: 100000000}"),
       {"object.shape", "major_segments must lie in [8, 1024]"}},
      // Each in range, together a million triangles once the validator refines them.
      {"huge_segment_product",
       "scene",
       replace(s, "gap_angle: 0.2618}", "gap_angle: 0.2618, major_segments: 1024, minor_segments: 128}"),
       {"object.shape", "at most 32768"}},
      {"far_position",
       "scene",
       replace(s, "position: [0.5, 0, 0.9]", "position: [3e8, 0, 0.9]"),
       {"scene.yaml:10", "obstacles[0].pose.position", "within 1000 m"}},
      // Where the robot stands, and the problem's leave to move it.
      {"robot_pose_not_unit",
       "scene",
       replace(s, "name: small", "name: small\nrobot_pose: {position: [0, 0, 0], orientation: [2, 0, 0, 0]}"),
       {"scene.yaml:4", "robot_pose.orientation", "unit"}},
      {"robot_pose_far",
       "problem",
       replace(p, "time_limit: 10", "time_limit: 10\nrobot_pose: {position: [1e6, 0, 0]}"),
       {"problem.yaml:8", "robot_pose.position", "within 1000 m"}},
      {"placement_turn_too_far",
       "problem",
       replace(p, "time_limit: 10", "time_limit: 10\nrobot_placement: {max_turn: 400}"),
       {"problem.yaml:8", "robot_placement.max_turn", "at most 180"}},
      {"placement_shift_negative",
       "problem",
       replace(p, "time_limit: 10", "time_limit: 10\nrobot_placement: {max_shift: -0.1}"),
       {"problem.yaml:8", "robot_placement.max_shift"}},
      {"placement_unknown_key",
       "problem",
       replace(p, "time_limit: 10", "time_limit: 10\nrobot_placement: {search: true, radius: 1}"),
       {"problem.yaml:8", "radius"}},
  };
}

// Names the case in test output instead of dumping its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(BadInput, GivesOneErrorNamingFileFieldAndLine) {
  const Case& c = GetParam();
  const test::TempDir dir("tangle_bad_input_" + std::string(c.name));
  const bool scene_case = std::string(c.file) == "scene";
  const std::string scene_text = scene_case ? c.text : kGoodScene;
  const std::string problem_text = scene_case ? kGoodProblem : c.text;
  if (!scene_text.empty()) std::ofstream(dir / "scene.yaml") << scene_text;
  if (!problem_text.empty()) std::ofstream(dir / "problem.yaml") << problem_text;
  try {
    (void)scene::loadProblem(dir / "problem.yaml");
    FAIL() << c.name << ": no error";
  } catch (const tangle::scene::SceneError& e) {
    const std::string what = e.what();
    for (const auto& part : c.expect)
      EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return std::string(param_info.param.name);
                         });

TEST(GoodInput, TheBaseFilesOfTheTableLoad) {
  const test::TempDir dir("tangle_bad_input_base");
  std::ofstream(dir / "scene.yaml") << kGoodScene;
  std::ofstream(dir / "problem.yaml") << kGoodProblem;
  const scene::Problem p = scene::loadProblem(dir / "problem.yaml");
  EXPECT_EQ(p.name, "p");
  EXPECT_EQ(p.start_label, "above");
  EXPECT_NEAR(p.start.translation().z(), 1.0, 1e-12);  // 0.9 + 0.1 in the card frame
  EXPECT_TRUE(p.robotPose().isApprox(geometry::Pose::Identity()));
  EXPECT_FALSE(p.robot_placement.has_value());
}

// Where the robot stands: the scene's robot_pose, a problem's over it; a problem's
// robot_placement with the bounds it gives (degrees in the file, radians loaded).
TEST(GoodInput, RobotPoseAndPlacementLoad) {
  const test::TempDir dir("tangle_good_robot_pose");
  std::ofstream(dir / "scene.yaml") << replace(kGoodScene, "name: small",
                                               "name: small\nrobot_pose: {position: [-0.2, 0.1, 0]}");
  std::ofstream(dir / "problem.yaml") << kGoodProblem;
  EXPECT_TRUE(
      scene::loadProblem(dir / "problem.yaml").robotPose().translation().isApprox(Eigen::Vector3d(-0.2, 0.1, 0)));
  std::ofstream(dir / "problem.yaml") << replace(
      kGoodProblem, "time_limit: 10",
      "time_limit: 10\nrobot_pose: {position: [0.1, 0, 0], orientation: [0.70710678, 0, 0, 0.70710678]}\n"
      "robot_placement: {max_shift: 0.5, max_turn: 45, joints: [torso_lift_joint]}");
  const scene::Problem p = scene::loadProblem(dir / "problem.yaml");
  EXPECT_TRUE(p.robotPose().translation().isApprox(Eigen::Vector3d(0.1, 0, 0)));
  ASSERT_TRUE(p.robot_placement.has_value());
  EXPECT_TRUE(p.robot_placement->search);
  EXPECT_DOUBLE_EQ(*p.robot_placement->max_shift, 0.5);
  EXPECT_NEAR(*p.robot_placement->max_turn, M_PI / 4, 1e-12);
  EXPECT_EQ(p.robot_placement->joints, std::vector<std::string>{"torso_lift_joint"});
}
