#pragma once
// Subcommand registration for the tangle CLI. Each add* function registers its commands
// and their callbacks; a callback sets the exit code through setExitCode().

#include <CLI/CLI.hpp>

#include <array>
#include <filesystem>

namespace tangle::app {

/// The paper's four problems, as bundled in bundledProblemDir().
inline constexpr std::array<const char*, 4> kBundledProblems{"takeout", "flip_reinsert", "change_hole", "center_hook"};

/// The folder of the bundled scene and its problems.
inline std::filesystem::path bundledProblemDir() { return std::filesystem::path(TANGLE_SOURCE_DIR) / "problems/ring_card"; }

/// The bundled robot's URDF and SRDF.
inline std::filesystem::path bundledUrdf() { return std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.urdf"; }
inline std::filesystem::path bundledSrdf() { return std::filesystem::path(TANGLE_SOURCE_DIR) / "robots/pr2_dual_arm.srdf"; }

void addSceneCommands(CLI::App& app);
void addDemoCommand(CLI::App& app);
void addRoadmapCommands(CLI::App& app);
void addBenchCommands(CLI::App& app);
void addRobotCommands(CLI::App& app);
void addPlanCommands(CLI::App& app);
void addServeCommand(CLI::App& app);

/// A problem file, or a bundled problem's name; throws naming the argument when neither.
std::filesystem::path resolveProblem(const std::string& arg);

/// Exit code the CLI returns after the chosen command's callback ran.
int exitCode();
void setExitCode(int code);

}  // namespace tangle::app
