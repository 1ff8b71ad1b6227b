// `tangle problems`: the bundled problem classes and their problems, found from their
// folders; and the helpers every command uses to resolve a problem or a robot.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/scene/SceneLoader.h"
#include "tangle/util/DataPaths.h"

namespace tangle::app {

std::vector<std::filesystem::path>& extraProblemFolders() {
  static std::vector<std::filesystem::path> folders;
  return folders;
}

namespace {
// The classes on the search path, read once (after the command line set --problems); a manifest that cannot be read is
// left out (and said by `tangle problems` and when a name is not found), so that it stops no other class's problem.
struct Catalog {
  std::vector<scene::SceneError> unreadable;
  std::vector<scene::ProblemClass> classes = scene::problemClassesOnPath(extraProblemFolders(), &unreadable);
};
const Catalog& catalog() {
  static const Catalog c;
  return c;
}
}  // namespace

const std::vector<scene::ProblemClass>& problemClasses() { return catalog().classes; }

std::vector<std::filesystem::path> bundledProblemFiles() {
  std::vector<std::filesystem::path> files;
  for (const auto& c : problemClasses())
    for (const auto& p : c.problems) files.push_back(p.file);
  return files;
}

std::vector<std::filesystem::path> problemsOfScene(const std::filesystem::path& scene_file, const std::string& flag) {
  // A class folder off the search path (a user's own, wherever it lies) counts too.
  const auto c = scene::findClassOfScene(scene_file, problemClasses());
  if (!c)
    throw scene::SceneError(scene_file, 0, "",
                            "this scene's folder has no manifest.yaml naming its problems: list them with " + flag);
  std::vector<std::filesystem::path> files;
  for (const auto& p : c->problems) files.push_back(p.file);
  return files;
}

std::filesystem::path resolveProblem(const std::string& arg) {
  // A file first: a broken bundled manifest must not stop a user's own problem.
  std::error_code ec;
  if (std::filesystem::is_regular_file(arg, ec)) return arg;
  try {
    return scene::resolveProblemFile(arg, problemClasses());
  } catch (const scene::SceneError& e) {
    if (catalog().unreadable.empty()) throw;
    throw scene::SceneError(
        arg, 0, "",
        e.message() + " (left out, its manifest cannot be read: " + catalog().unreadable.front().what() + ")");
  }
}

void RobotChoice::addOptions(CLI::App* command) {
  command->add_option("--robot", name,
                      "a bundled robot by name (tangle robot list); default: the problem's or scene's robot");
  auto* u = command->add_option("--urdf", urdf, "robot URDF (with --srdf), instead of a bundled robot");
  auto* s = command->add_option("--srdf", srdf, "robot SRDF (with --urdf)");
  u->needs(s);
  s->needs(u);
  auto* l =
      command->add_option("--joint-limits", joint_limits,
                          "acceleration (and velocity) limits in MoveIt's joint_limits.yaml format (with --urdf)");
  u->excludes("--robot");
  s->excludes("--robot");
  l->needs(u);
}

scene::RobotFiles RobotChoice::filesFor(const scene::Problem& problem) const {
  if (!urdf.empty()) return {urdf, srdf, joint_limits};
  return scene::robotFor(problem, name);
}

scene::RobotFiles RobotChoice::files(const scene::Scene* scene) const {
  if (!urdf.empty()) return {urdf, srdf, joint_limits};
  if (!name.empty()) return scene::bundledRobot(name, "--robot");
  if (scene != nullptr && scene->robot) return *scene->robot;
  return scene::bundledRobot(scene::kDefaultRobot);
}

void refuseOverwrite(const std::filesystem::path& file, bool force, const std::string& what) {
  std::error_code ec;
  if (!force && std::filesystem::exists(file, ec))
    throw scene::SceneError(file, 0, what, "exists: add --force to replace it, or name another file with -o");
}

bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return std::filesystem::absolute(a, ec).lexically_normal() == std::filesystem::absolute(b, ec).lexically_normal();
}

void refuseInput(const std::filesystem::path& output, const std::string& flag,
                 const std::vector<std::filesystem::path>& inputs) {
  for (const auto& in : inputs)
    if (sameFile(output, in))
      throw scene::SceneError(output, 0, flag, "is an input of this command (" + in.string() + "): name another file");
}

std::vector<std::filesystem::path> sceneInputs(const scene::Scene& scene) {
  std::vector<std::filesystem::path> files{scene.file, scene.object.grasps_file, scene.object.shape.mesh_file};
  for (const auto& o : scene.obstacles) files.push_back(o.shape.mesh_file);
  if (scene.robot) files.insert(files.end(), {scene.robot->urdf, scene.robot->srdf, scene.robot->joint_limits});
  return files;
}

std::shared_ptr<const object_planning::Roadmap> roadmapFor(const scene::Scene& scene,
                                                           const std::filesystem::path& file) {
  const std::filesystem::path from = file.empty() ? scene.roadmap_file : file;
  if (from.empty())
    throw scene::SceneError(scene.file, 0, "roadmap", "the scene names no roadmap: give --roadmap FILE");
  auto fitted = object_planning::loadRoadmapFor(from, scene);
  if (fitted.revalidated) std::fprintf(stderr, "tangle: %s\n", fitted.note(from.filename().string()).c_str());
  return fitted.roadmap;
}

void requireFinite(const std::vector<double>& values, const char* what) {
  for (double v : values)
    if (!std::isfinite(v)) throw scene::SceneError(what, 0, "", "expected finite numbers");
}

void requirePoseNumbers(const std::vector<double>& v, const char* what) {
  if (v.size() != 7) throw scene::SceneError(what, 0, "", "a pose is 7 numbers: x y z qw qx qy qz");
  requireFinite(v, what);
  const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
  if (std::abs(norm - 1.0) > 1e-3)
    throw scene::SceneError(what, 0, "", "the quaternion (qw qx qy qz) must have norm 1, got " + std::to_string(norm));
}

CLI::Validator finiteIn(double lo, double hi, bool lo_open) {
  char desc[96];
  std::snprintf(desc, sizeof desc, "%s%g, %g]", lo_open ? "(" : "[", lo, hi);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          return "expected a number, got '" + text + "'";
        }
        if (used != text.size()) return "expected a number, got '" + text + "'";
        if (!std::isfinite(v)) return "expected a finite number, got '" + text + "'";
        if (v < lo || v > hi || (lo_open && v == lo)) return "must lie in " + std::string(desc) + ", got " + text;
        return {};
      },
      desc);
}

namespace {

std::string robotName(const scene::CatalogProblem& p) {
  // Cheap: the scene names its robot by file; the bundled name is the file's stem.
  try {
    const auto problem = scene::loadProblem(p.file);
    return scene::robotFor(problem).urdf.stem().string();
  } catch (const scene::SceneError& e) {
    return std::string("(cannot load: ") + e.what() + ")";
  }
}

void runProblems(bool json) {
  const auto& classes = problemClasses();
  if (json) {
    nlohmann::json out = {{"data_directory", util::dataDirectory().string()},
                          {"search_path", nlohmann::json::array()},
                          {"classes", nlohmann::json::array()}};
    for (const auto& f : scene::problemSearchPath(extraProblemFolders())) out["search_path"].push_back(f.string());
    for (const auto& c : classes) {
      nlohmann::json jc = {{"name", c.name},
                           {"description", c.description},
                           {"folder", c.folder.string()},
                           {"scene", c.scene_file.string()},
                           {"problems", nlohmann::json::array()}};
      for (const auto& p : c.problems) {
        nlohmann::json jp = {{"name", p.name},
                             {"class", c.name},
                             {"file", p.file.string()},
                             {"scene", p.scene_file.string()},
                             {"robot", robotName(p)}};
        if (p.reference)
          jp["reference"] = {{"source", p.reference->source},
                             {"time_mean_s", p.reference->time_mean_s},
                             {"time_std_s", p.reference->time_std_s},
                             {"grasp_count", p.reference->grasp_count}};
        jc["problems"].push_back(jp);
      }
      jc["changed_scenes"] = nlohmann::json::array();
      for (const auto& s : c.changed_scenes) jc["changed_scenes"].push_back(s.string());
      out["classes"].push_back(jc);
    }
    out["unreadable"] = nlohmann::json::array();
    for (const auto& e : catalog().unreadable) out["unreadable"].push_back(e.what());
    std::printf("%s\n", out.dump(1).c_str());
    return;
  }
  std::size_t n = 0;
  for (const auto& c : classes) {
    std::printf("%s: %s\n  scene %s\n", c.name.c_str(), c.description.c_str(), c.scene_file.c_str());
    for (const auto& p : c.problems) {
      std::printf("  %-20s robot %-16s %s\n", p.name.c_str(), robotName(p).c_str(), p.file.c_str());
      ++n;
    }
  }
  std::string path;
  for (const auto& f : scene::problemSearchPath(extraProblemFolders())) path += (path.empty() ? "" : ":") + f.string();
  std::printf("%zu problems in %zu classes on the search path %s\n", n, classes.size(), path.c_str());
  for (const auto& e : catalog().unreadable) std::fprintf(stderr, "warning: a class left out: %s\n", e.what());
}

}  // namespace

void addProblemsCommand(CLI::App& app) {
  static bool json = false;
  auto* cmd = app.add_subcommand(
      "problems",
      "List the problem classes and problems on the search path (each a folder with a manifest.yaml: --problems, "
      "$TANGLE_PROBLEM_PATH, the data folder's problems/)");
  cmd->add_flag("--json", json, "print them as JSON");
  cmd->callback([] { runProblems(json); });
}

}  // namespace tangle::app
