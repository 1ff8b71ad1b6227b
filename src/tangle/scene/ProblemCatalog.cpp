#include "tangle/scene/ProblemCatalog.h"

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>
#include <system_error>

#include "tangle/scene/YamlReader.h"
#include "tangle/util/DataPaths.h"

namespace tangle::scene {
namespace {

constexpr const char* kManifest = "manifest.yaml";

// A problem file's name and scene without loading the scene (listing must stay cheap).
CatalogProblem readProblemHeader(const YamlField& entry, const std::string& problem_class) {
  CatalogProblem p;
  p.problem_class = problem_class;
  if (entry.isScalar()) {
    p.file = entry.existingFile();
  } else {
    entry.allowOnly({"file", "reference"});
    p.file = entry.at("file").existingFile();
    if (auto r = entry.find("reference")) {
      r->allowOnly({"source", "time_mean_s", "time_std_s", "grasp_count"});
      ReferenceResult ref;
      ref.source = r->at("source").string();
      ref.time_mean_s = r->at("time_mean_s").nonNegative();
      if (auto sd = r->find("time_std_s")) ref.time_std_s = sd->nonNegative();
      if (auto g = r->find("grasp_count")) ref.grasp_count = g->nonNegative();
      p.reference = ref;
    }
  }
  const YamlField root = YamlField::loadFile(p.file);
  root.requireMap();
  if (root.at("format").string() != "tangle-problem") root.at("format").fail("expected 'tangle-problem'");
  p.name = root.at("name").string();
  p.scene_file = std::filesystem::absolute(root.at("scene").existingFile()).lexically_normal();
  return p;
}

}  // namespace

ProblemClass loadProblemClass(const std::filesystem::path& folder) {
  const YamlField root = YamlField::loadFile(folder / kManifest);
  root.allowOnly({"format", "version", "name", "description", "scene", "problems", "changed_scenes"});
  if (root.at("format").string() != "tangle-problem-class") root.at("format").fail("expected 'tangle-problem-class'");
  if (root.at("version").integer() != 1) root.at("version").fail("this build reads version 1");
  ProblemClass c;
  c.folder = std::filesystem::absolute(folder).lexically_normal();
  c.name = root.at("name").string();
  if (c.name.empty() || c.name.find('/') != std::string::npos)
    root.at("name").fail("must be a non-empty name without '/'");
  if (auto d = root.find("description")) c.description = d->string();
  c.scene_file = std::filesystem::absolute(root.at("scene").existingFile()).lexically_normal();
  std::set<std::string> names;
  for (const auto& entry : root.at("problems").sequence()) {
    auto p = readProblemHeader(entry, c.name);
    if (!names.insert(p.name).second) entry.fail("problem name '" + p.name + "' is used twice in this class");
    c.problems.push_back(std::move(p));
  }
  if (c.problems.empty()) root.at("problems").fail("a class needs at least one problem");
  if (auto changed = root.find("changed_scenes"))
    for (const auto& s : changed->sequence())
      c.changed_scenes.push_back(std::filesystem::absolute(s.existingFile()).lexically_normal());
  return c;
}

std::vector<ProblemClass> discoverProblemClasses(const std::filesystem::path& problems_root,
                                                 std::vector<SceneError>* unreadable) {
  std::vector<ProblemClass> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(problems_root, ec)) return out;
  std::vector<std::filesystem::path> folders;
  for (const auto& e : std::filesystem::directory_iterator(problems_root, ec))
    if (e.is_directory() && std::filesystem::is_regular_file(e.path() / kManifest)) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  std::map<std::string, std::filesystem::path> seen;
  for (const auto& f : folders) {
    try {
      auto c = loadProblemClass(f);
      if (auto [it, fresh] = seen.emplace(c.name, f); !fresh)
        throw SceneError(f / kManifest, 0, "name",
                         "class name '" + c.name + "' is also used by " + it->second.string());
      out.push_back(std::move(c));
    } catch (const SceneError& e) {
      if (unreadable == nullptr) throw;
      unreadable->push_back(e);
    }
  }
  return out;
}

std::vector<ProblemClass> bundledProblemClasses(std::vector<SceneError>* unreadable) {
  return discoverProblemClasses(util::dataDirectory() / "problems", unreadable);
}

std::vector<std::filesystem::path> problemSearchPath(const std::vector<std::filesystem::path>& extra) {
  std::vector<std::filesystem::path> path = extra;
  if (const char* env = std::getenv("TANGLE_PROBLEM_PATH"); env != nullptr) {
    std::string entries = env;
    std::size_t start = 0;
    while (start <= entries.size()) {
      const std::size_t colon = std::min(entries.find(':', start), entries.size());
      if (colon > start) path.emplace_back(entries.substr(start, colon - start));
      start = colon + 1;
    }
  }
  path.push_back(util::dataDirectory() / "problems");
  return path;
}

std::vector<ProblemClass> problemClassesOnPath(const std::vector<std::filesystem::path>& extra,
                                               std::vector<SceneError>* unreadable) {
  std::vector<ProblemClass> out;
  std::map<std::string, std::filesystem::path> taken;  // class name -> its folder
  std::set<std::filesystem::path> folders_seen;
  for (const auto& entry : problemSearchPath(extra)) {
    std::error_code ec;
    const auto folder = std::filesystem::weakly_canonical(entry, ec);
    if (!folders_seen.insert(ec ? entry : folder).second) continue;  // on the path twice
    std::vector<ProblemClass> here;
    if (std::filesystem::is_regular_file(entry / kManifest, ec)) {
      try {
        here.push_back(loadProblemClass(entry));
      } catch (const SceneError& e) {
        if (unreadable == nullptr) throw;
        unreadable->push_back(e);
      }
    } else {
      here = discoverProblemClasses(entry, unreadable);
    }
    for (auto& c : here) {
      if (const auto it = taken.find(c.name); it != taken.end()) {
        SceneError e(c.folder / kManifest, 0, "name",
                     "class name '" + c.name + "' is taken by " + it->second.string() +
                         ", earlier on the problem search path: this class is left out (rename it)");
        if (unreadable == nullptr) throw e;
        unreadable->push_back(e);
        continue;
      }
      taken.emplace(c.name, c.folder);
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::optional<ProblemClass> findClassOfScene(const std::filesystem::path& scene_file,
                                             const std::vector<ProblemClass>& classes) {
  if (auto c = classOfScene(scene_file, classes)) return c;
  const auto folder = std::filesystem::absolute(scene_file).lexically_normal().parent_path();
  for (const auto& f : {folder, folder.parent_path()}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(f / kManifest, ec)) continue;
    auto c = loadProblemClass(f);
    if (classOfScene(scene_file, {c})) return c;
  }
  return std::nullopt;
}

std::filesystem::path resolveProblemFile(const std::string& arg, const std::vector<ProblemClass>& classes) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(arg, ec)) return arg;
  std::vector<const CatalogProblem*> hits;
  const auto slash = arg.find('/');
  for (const auto& c : classes)
    for (const auto& p : c.problems) {
      const bool match = slash == std::string::npos
                             ? p.name == arg
                             : (c.name == arg.substr(0, slash) && p.name == arg.substr(slash + 1));
      if (match) hits.push_back(&p);
    }
  if (hits.size() == 1) return hits.front()->file;
  if (hits.size() > 1) {
    std::string which;
    for (const auto* p : hits) which += (which.empty() ? "" : ", ") + p->problem_class + "/" + p->name;
    throw SceneError(arg, 0, "", "more than one problem has this name: " + which + " (name it as class/problem)");
  }
  std::string known;
  for (const auto& c : classes)
    for (const auto& p : c.problems) known += (known.empty() ? "" : ", ") + p.name;
  throw SceneError(arg, 0, "",
                   "file not found, and not a known problem (" + (known.empty() ? std::string("none found") : known) +
                       "; `tangle problems` lists them, from the data folder, $TANGLE_PROBLEM_PATH and --problems)");
}

std::optional<ProblemClass> classOfScene(const std::filesystem::path& scene_file,
                                         const std::vector<ProblemClass>& classes) {
  const auto file = std::filesystem::absolute(scene_file).lexically_normal();
  for (const auto& c : classes)
    if (c.scene_file == file) return c;
  for (const auto& c : classes)
    if (file.parent_path() == c.folder) return c;
  // A scene in a folder below a class's (its changed scenes) belongs to that class.
  for (const auto& c : classes) {
    const auto rel = file.lexically_relative(c.folder);
    if (!rel.empty() && *rel.begin() != "..") return c;
  }
  return std::nullopt;
}

std::vector<CatalogRobot> discoverRobots(const std::filesystem::path& robots_root) {
  std::vector<CatalogRobot> out;
  std::error_code ec;
  if (!std::filesystem::is_directory(robots_root, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(robots_root, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".urdf") continue;
    auto srdf = e.path();
    srdf.replace_extension(".srdf");
    // NAME.joint_limits.yaml beside them, when there, adds acceleration limits.
    auto limits = e.path();
    limits.replace_extension(".joint_limits.yaml");
    if (!std::filesystem::is_regular_file(limits, ec)) limits.clear();
    if (std::filesystem::is_regular_file(srdf, ec)) out.push_back({e.path().stem().string(), {e.path(), srdf, limits}});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return out;
}

std::vector<CatalogRobot> bundledRobots() { return discoverRobots(util::dataDirectory() / "robots"); }

RobotFiles bundledRobot(const std::string& name, const std::filesystem::path& context) {
  const auto robots = bundledRobots();
  for (const auto& r : robots)
    if (r.name == name) return r.files;
  std::string known;
  for (const auto& r : robots) known += (known.empty() ? "" : ", ") + r.name;
  throw SceneError(
      context.empty() ? std::filesystem::path(name) : context, 0, "robot",
      "no bundled robot named '" + name + "' (known: " + (known.empty() ? std::string("none") : known) + ")");
}

RobotFiles robotFor(const Problem& problem, const std::string& override_name) {
  if (!override_name.empty()) return bundledRobot(override_name, "--robot");
  if (problem.robot) return *problem.robot;
  if (problem.scene->robot) return *problem.scene->robot;
  return bundledRobot(kDefaultRobot);
}

}  // namespace tangle::scene
