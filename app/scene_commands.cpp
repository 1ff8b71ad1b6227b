// `tangle scene ...`: inspect scenes and problems, export meshes, check object poses.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "commands.h"
#include "tangle/collision/MotionCheck.h"
#include "tangle/geometry/MeshIO.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/SceneLoader.h"

namespace tangle::app {
namespace {

int g_exit_code = 0;

void printPose(const geometry::Pose& p) {
  const auto q = geometry::orientationOf(p);
  std::printf("position [%.4f, %.4f, %.4f] orientation [%.4f, %.4f, %.4f, %.4f]", p.translation().x(),
              p.translation().y(), p.translation().z(), q.w(), q.x(), q.y(), q.z());
}

// What loading found in the scene's meshes, one line each; false when one is not closed.
bool reportMeshes(const scene::Scene& scene) {
  bool closed = true;
  auto report = [&](const std::string& body, const scene::ShapeSpec& shape) {
    if (shape.mesh_note.empty()) return;
    closed = closed && shape.mesh_closed;
    std::printf("  %s %s (%s): %s\n", shape.mesh_closed ? "note:" : "WARNING:", body.c_str(),
                shape.mesh_file.filename().c_str(), shape.mesh_note.c_str());
  };
  report("object " + scene.object.name, scene.object.shape);
  for (const auto& o : scene.obstacles) report("obstacle " + o.name, o.shape);
  return closed;
}

void sceneInfo(const std::string& file) {
  const auto scene = scene::loadScene(file);
  std::printf("scene %s (%s)\n", scene->name.c_str(), scene->file.c_str());
  if (scene->robot)
    std::printf("robot: %s + %s\n", scene->robot->urdf.c_str(), scene->robot->srdf.c_str());
  else
    std::printf("robot: none\n");
  std::printf("reference frame: %s\n", scene->reference_frame.empty() ? "world" : scene->reference_frame.c_str());
  for (const auto& o : scene->obstacles) {
    std::printf("obstacle %-8s %-6s%s ", o.name.c_str(), o.shape.type.c_str(), o.fixture ? " (fixture)" : "");
    printPose(o.pose);
    std::printf("\n");
  }
  std::printf("object %s: %s", scene->object.name.c_str(), scene->object.shape.type.c_str());
  if (const auto* mesh = collision::meshOf(scene->object.shape.shape)) {
    const auto check = geometry::checkMesh(*mesh);
    std::printf(", %zu vertices, %zu triangles, %s, volume %.3g m^3", mesh->vertices.size(), mesh->triangles.size(),
                check.closed && check.consistent ? "closed and consistently wound" : check.reason.c_str(),
                geometry::signedVolume(*mesh));
  }
  std::printf("\n");
  reportMeshes(*scene);
  auto ow = scene::buildObjectWorld(*scene);
  for (const auto& [name, named] : scene->poses) {
    ow.world->setPose(ow.object, scene->worldPose(name));
    const auto contact = ow.world->firstContact(ow.object);
    std::printf("pose %-16s %s\n", name.c_str(),
                contact ? ("IN COLLISION with " + ow.world->name(contact->b)).c_str() : "collision-free");
  }
}

void checkProblems(const std::vector<std::string>& files) {
  for (const auto& f : files) {
    const auto problem = scene::loadProblem(resolveProblem(f));
    std::printf("%s: ok (%s -> %s, time limit %.0f s)\n", problem.name.c_str(), problem.start_label.c_str(),
                problem.goal_label.c_str(), problem.time_limit);
    // An open mesh loads (FCL takes triangle soups), but its inside, volume and surface
    // normals are not defined: exit 3, as a check that found something.
    if (!reportMeshes(*problem.scene)) setExitCode(3);
  }
}

void exportMesh(const std::string& scene_file, const std::string& body, const std::string& out) {
  const auto scene = scene::loadScene(scene_file);
  const scene::ShapeSpec* spec = body == scene->object.name ? &scene->object.shape : nullptr;
  for (const auto& o : scene->obstacles)
    if (o.name == body) spec = &o.shape;
  if (spec == nullptr) throw std::runtime_error("scene " + scene_file + " has no body named '" + body + "'");
  const auto* mesh = collision::meshOf(spec->shape);
  if (mesh == nullptr) throw std::runtime_error("body '" + body + "' is a " + spec->type + ", not a mesh");
  geometry::saveMesh(*mesh, out);
  std::printf("wrote %s (%zu triangles)\n", out.c_str(), mesh->triangles.size());
}

void checkPose(const std::string& scene_file, const std::string& frame, const std::vector<double>& v) {
  requirePoseNumbers(v, "POSE");
  const auto scene = scene::loadScene(scene_file);
  if (!frame.empty() && frame != "world" && scene->findObstacle(frame) == nullptr)
    throw scene::SceneError("--frame", 0, "", "scene " + scene->name + " has no obstacle '" + frame + "' (or world)");
  const geometry::Pose pose =
      scene->framePose(frame.empty() ? scene->reference_frame : frame) *
      geometry::poseFromXyzWxyz(std::array<double, 3>{v[0], v[1], v[2]}, std::array<double, 4>{v[3], v[4], v[5], v[6]});
  auto ow = scene::buildObjectWorld(*scene);
  ow.world->setPose(ow.object, pose);
  bool free = true;
  for (auto id : ow.obstacles) {
    const bool hit = ow.world->collide(ow.object, id);
    free = free && !hit;
    std::printf("%-8s %s", ow.world->name(id).c_str(), hit ? "COLLISION" : "free     ");
    if (!hit) std::printf("  distance %.4f m", ow.world->distance(ow.object, id).distance);
    std::printf("\n");
  }
  std::printf("%s\n", free ? "collision-free" : "in collision");
  setExitCode(free ? 0 : 3);
}

}  // namespace

int exitCode() { return g_exit_code; }
void setExitCode(int code) { g_exit_code = code; }

void addSceneCommands(CLI::App& app) {
  auto* scene_cmd = app.add_subcommand("scene", "Inspect scenes and problems");
  scene_cmd->require_subcommand(1);

  auto* info = scene_cmd->add_subcommand("info", "Print a scene's obstacles, object and named poses");
  static std::string info_file;
  info->add_option("SCENE", info_file, "scene file")->required();
  info->callback([] { sceneInfo(info_file); });

  auto* check = scene_cmd->add_subcommand("check", "Load problem files and check them");
  static std::vector<std::string> problem_files;
  check->add_option("PROBLEM", problem_files, "problem files, or problems by name (tangle problems lists them)")
      ->required();
  check->callback([] { checkProblems(problem_files); });

  auto* mesh = scene_cmd->add_subcommand("export-mesh", "Write a body's mesh (in its own frame) as STL or OBJ");
  static std::string mesh_scene, mesh_body, mesh_out;
  mesh->add_option("SCENE", mesh_scene, "scene file")->required();
  mesh->add_option("BODY", mesh_body, "obstacle or object name")->required();
  mesh->add_option("-o,--output", mesh_out, "output file (.stl or .obj)")->required();
  mesh->callback([] { exportMesh(mesh_scene, mesh_body, mesh_out); });

  auto* pose =
      scene_cmd->add_subcommand("pose", "Check an object pose against every obstacle (exit 3 when in collision)");
  static std::string pose_scene, pose_frame;
  static std::vector<double> pose_values;
  pose->add_option("SCENE", pose_scene, "scene file")->required();
  pose->add_option("--frame", pose_frame, "frame of the pose: an obstacle or 'world' (default: the reference frame)");
  pose->add_option("POSE", pose_values, "x y z qw qx qy qz")->required()->expected(7)->allow_extra_args(false);
  pose->callback([] { checkPose(pose_scene, pose_frame, pose_values); });
}

}  // namespace tangle::app
