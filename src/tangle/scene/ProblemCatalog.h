#pragma once
/// \file
/// \brief The bundled problems and robots, found from their folders: each problem class is a
///        folder under `problems/` with a `manifest.yaml` naming its scene, problems and
///        changed scenes (docs/scene-format.md); each robot is `robots/NAME.urdf` with
///        `robots/NAME.srdf` beside it. Nothing here knows any class by name.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tangle/scene/Scene.h"
#include "tangle/scene/SceneError.h"

namespace tangle::scene {

/// \brief Published results a problem is compared with (e.g. the paper's Table I).
struct ReferenceResult {
  std::string source;  ///< where the numbers come from
  double time_mean_s = 0.0, time_std_s = 0.0;
  double grasp_count = 0.0;  ///< as the source counts them
};

/// \brief One problem of a class, as its manifest lists it.
struct CatalogProblem {
  std::string name;                  ///< the problem file's `name`
  std::string problem_class;         ///< the class folder's manifest `name`
  std::filesystem::path file;        ///< the problem file
  std::filesystem::path scene_file;  ///< the scene it names
  std::optional<ReferenceResult> reference;
};

/// \brief A problem class: a folder with a manifest.
struct ProblemClass {
  std::string name, description;
  std::filesystem::path folder;
  std::filesystem::path scene_file;                   ///< the class's main scene
  std::vector<CatalogProblem> problems;               ///< in manifest order
  std::vector<std::filesystem::path> changed_scenes;  ///< scenes the class's problems are benchmarked in too
};

/// \brief Reads `manifest.yaml` of one class folder (a SceneError naming the file when bad).
ProblemClass loadProblemClass(const std::filesystem::path& folder);

/// \brief Every class under `problems_root` (folders holding a manifest.yaml), sorted by name.
///        A manifest that cannot be read (or repeats another's class name) throws its
///        SceneError; with `unreadable` given, it is left out and its error added there
///        instead, so that one broken class does not stop the others.
std::vector<ProblemClass> discoverProblemClasses(const std::filesystem::path& problems_root,
                                                 std::vector<SceneError>* unreadable = nullptr);

/// \brief The classes under the data folder's `problems/` (`unreadable` as above).
std::vector<ProblemClass> bundledProblemClasses(std::vector<SceneError>* unreadable = nullptr);

/// \brief Where problem classes are looked for, first to last: `extra` (the CLI's
///        `--problems DIR`), then each folder of `$TANGLE_PROBLEM_PATH` (colon-separated), then
///        the data folder's `problems/`. A folder is a class folder itself (it holds a
///        manifest.yaml) or holds class folders.
std::vector<std::filesystem::path> problemSearchPath(const std::vector<std::filesystem::path>& extra = {});

/// \brief Every class on problemSearchPath(extra), in path order. A class whose name an
///        earlier folder's class has is left out, and said in `unreadable` with both folders
///        (as is a manifest that cannot be read); without `unreadable`, either throws.
std::vector<ProblemClass> problemClassesOnPath(const std::vector<std::filesystem::path>& extra = {},
                                               std::vector<SceneError>* unreadable = nullptr);

/// \brief The class of `scene_file` among `classes` (classOfScene), else the class whose
///        manifest.yaml sits in the scene's folder or the folder above it (a class copied
///        anywhere); nothing when there is none.
std::optional<ProblemClass> findClassOfScene(const std::filesystem::path& scene_file,
                                             const std::vector<ProblemClass>& classes);

/// \brief A problem file's path, a bundled problem's name (`takeout`), or a class-qualified
///        name (`ring_card/takeout`). Throws SceneError naming `arg` when it is none of them
///        or an unqualified name that two classes share.
std::filesystem::path resolveProblemFile(const std::string& arg, const std::vector<ProblemClass>& classes);

/// \brief The class whose scene file is `scene_file`, or whose folder (or a folder below it) holds it.
std::optional<ProblemClass> classOfScene(const std::filesystem::path& scene_file,
                                         const std::vector<ProblemClass>& classes);

/// \brief A bundled robot: `robots/NAME.urdf` and `.srdf` under `robots_root`.
struct CatalogRobot {
  std::string name;
  RobotFiles files;
};

/// \brief Every robot under `robots_root` (a URDF with an SRDF of the same stem), sorted.
std::vector<CatalogRobot> discoverRobots(const std::filesystem::path& robots_root);

/// \brief The robots under the data folder's `robots/`.
std::vector<CatalogRobot> bundledRobots();

/// \brief The bundled robot `name`; throws SceneError naming `context` and the known names.
RobotFiles bundledRobot(const std::string& name, const std::filesystem::path& context = {});

/// \brief The robot a problem is planned with when no robot is named anywhere.
inline constexpr const char* kDefaultRobot = "pr2_dual_arm";

/// \brief The robot for `problem`: `override_name` if not empty, else the problem's `robot`,
///        else its scene's, else kDefaultRobot.
RobotFiles robotFor(const Problem& problem, const std::string& override_name = {});

}  // namespace tangle::scene
