#pragma once
// Subcommand registration for the tangle CLI. Each add* function registers its commands
// and their callbacks; a callback sets the exit code through setExitCode().

#include <CLI/CLI.hpp>

namespace tangle::app {

void addSceneCommands(CLI::App& app);
void addDemoCommand(CLI::App& app);
void addRoadmapCommands(CLI::App& app);
void addBenchCommands(CLI::App& app);
void addRobotCommands(CLI::App& app);

/// Exit code the CLI returns after the chosen command's callback ran.
int exitCode();
void setExitCode(int code);

}  // namespace tangle::app
