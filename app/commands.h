#pragma once
// Subcommand registration for the tangle CLI. Each add* function registers its commands
// and their callbacks; a callback sets the exit code through setExitCode().

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tangle/manipulation/RobotPlacement.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/scene/ProblemCatalog.h"
#include "tangle/scene/SceneError.h"
#include "tangle/trajectory/TimeParameterization.h"
#include "tangle/util/SettingsTable.h"

namespace tangle::app {

void addSceneCommands(CLI::App& app);
void addDemoCommand(CLI::App& app);
void addRoadmapCommands(CLI::App& app);
void addBenchCommands(CLI::App& app);
/// `tangle bench replan` (bench_replan.cpp), under `bench`.
void addReplanBench(CLI::App* bench);
void addRobotCommands(CLI::App& app);
void addPlanCommands(CLI::App& app);
void addServeCommand(CLI::App& app);
void addProblemsCommand(CLI::App& app);
void addGraspsCommand(CLI::App& app);
void addSettingsCommand(CLI::App& app);

/// The problem classes found under the data folder's problems/ (read once).
const std::vector<scene::ProblemClass>& problemClasses();

/// Folders the global `--problems DIR` option put first on the problem search path (set by
/// the command line before any command runs).
std::vector<std::filesystem::path>& extraProblemFolders();

/// Every bundled problem file, class by class.
std::vector<std::filesystem::path> bundledProblemFiles();

/// The problems of the class whose folder holds `scene_file` (its manifest); a SceneError
/// naming `flag` (the option that lists problems instead) when the scene is in no class.
std::vector<std::filesystem::path> problemsOfScene(const std::filesystem::path& scene_file, const std::string& flag);

/// A problem file, or a bundled problem's name; throws naming the argument when neither.
std::filesystem::path resolveProblem(const std::string& arg);

/// How a command was told which robot to use: --robot NAME, or --urdf and --srdf.
struct RobotChoice {
  std::string name, urdf, srdf, joint_limits;
  /// Registers --robot, --urdf, --srdf and --joint-limits on `command`.
  void addOptions(CLI::App* command);
  /// The files: the flags when given, else the problem's robot (then its scene's, then the default).
  [[nodiscard]] scene::RobotFiles filesFor(const scene::Problem& problem) const;
  /// The files without a problem: the flags, else `scene`'s robot (when given), else the default.
  [[nodiscard]] scene::RobotFiles files(const scene::Scene* scene = nullptr) const;
};

/// Where the robot stands: --place-robot searches it (and its torso), within --place-robot-shift
/// and --place-robot-turn of the problem's pose.
struct PlacementChoice {
  bool search = false;
  double shift = 0.3, turn_deg = 30.0;
  std::vector<std::string> joints;
  void addOptions(CLI::App* command);
  [[nodiscard]] manipulation::RobotPlacementSettings settings() const;
  /// A SceneError naming --place-robot-joints when the robot lacks one or an arm moves it.
  void check(const robot::RobotModel& model) const;
};

/// The plan's timing: --timing, --velocity-scale, --acceleration-scale.
struct TimingChoice {
  std::string timing = "time_optimal";
  double velocity_scale = trajectory::TimingSettings{}.velocity_scale;
  double acceleration_scale = trajectory::TimingSettings{}.acceleration_scale;
  void addOptions(CLI::App* command);
  [[nodiscard]] trajectory::TimingSettings settings() const;
};

/// --threads: threads that measure follows at once (ManipulationSettings::threads; 0: one per core).
void addThreadsOption(CLI::App* command, std::size_t& threads);

/// --grow-time: how long level 1 may grow the roadmap in the scene when it connects no start
/// and goal (QuerySettings::grow_time; 0: never).
void addGrowTimeOption(CLI::App* command, double& seconds);

/// `sets` ("NAME=VALUE" each) written into `settings` through `table`; a SceneError naming
/// --set and the setting when one is unknown, not a number or out of its range.
template <class Settings>
void applySettings(const std::vector<util::SettingField<Settings>>& table, Settings& settings,
                   const std::vector<std::string>& sets) {
  for (const auto& text : sets) {
    try {
      const auto [name, value] = util::parseSettingAssignment(text);
      util::setSetting(table, settings, name, value);
    } catch (const std::invalid_argument& e) {
      throw scene::SceneError("--set", 0, "", e.what());
    }
  }
  if constexpr (requires { checkSettings(settings); }) {  // the settings together (found by ADL)
    try {
      checkSettings(settings);
    } catch (const std::invalid_argument& e) {
      throw scene::SceneError("--set", 0, "", e.what());
    }
  }
}

/// --set NAME=VALUE, repeatable: any tunable of `table` (`tangle settings TABLE` lists them),
/// applied after the other flags; each is checked as the command line is read.
template <class Settings>
void addSetOption(CLI::App* command, std::vector<std::string>& sets,
                  const std::vector<util::SettingField<Settings>>& table, const std::string& table_name) {
  command
      ->add_option("--set", sets,
                   "NAME=VALUE: a tunable (tangle settings " + table_name +
                       " lists them with their defaults and ranges), after the other flags; repeatable")
      ->take_all()
      ->allow_extra_args(false)
      ->check(CLI::Validator(
          [&table](std::string& text) {
            Settings probe;
            try {
              const auto [name, value] = util::parseSettingAssignment(text);
              util::setSetting(table, probe, name, value);
            } catch (const std::invalid_argument& e) {
              return std::string(e.what());
            }
            return std::string();
          },
          "NAME=VALUE"));
}

/// A flag's number: finite and within [lo, hi] (lo itself excluded when `lo_open`). CLI11's own
/// ranges let NaN through (every comparison with it is false).
CLI::Validator finiteIn(double lo, double hi, bool lo_open = false);

/// Refuses (SceneError naming `what`) to replace an existing file unless `force`: a roadmap
/// or a grasp file is a person's work.
void refuseOverwrite(const std::filesystem::path& file, bool force, const std::string& what);

/// True when `a` and `b` name the same file: the same file on disk (through a link or a hard
/// link) when both exist, else the same absolute path. Empty paths name nothing.
bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b);

/// Refuses (SceneError naming `flag`, exit 2) an output that is one of the command's inputs,
/// whatever --force says: --force replaces an older output, never an input.
void refuseInput(const std::filesystem::path& output, const std::string& flag,
                 const std::vector<std::filesystem::path>& inputs);

/// The files a scene is read from: the scene file, its mesh files, its object's grasp file and
/// its robot's files (not its roadmap: the one output some commands write in place).
std::vector<std::filesystem::path> sceneInputs(const scene::Scene& scene);

/// The roadmap `file` (the scene's own when empty) loaded for `scene`: revalidated in memory
/// when its fixtures changed, said in one line on stderr (the file is left as it is).
std::shared_ptr<const object_planning::Roadmap> roadmapFor(const scene::Scene& scene,
                                                           const std::filesystem::path& file = {});

/// Refuses (SceneError naming `what`) values that are not all finite.
void requireFinite(const std::vector<double>& values, const char* what);

/// A pose given as 7 numbers x y z qw qx qy qz on the command line: finite, a unit quaternion.
void requirePoseNumbers(const std::vector<double>& values, const char* what);

/// Exit code the CLI returns after the chosen command's callback ran.
int exitCode();
void setExitCode(int code);

}  // namespace tangle::app
