// The tangle command line: one subcommand per job. Errors print one line and exit non-zero.
#include <ompl/util/Console.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "tangle/scene/SceneError.h"
#include "tangle/util/Text.h"

int main(int argc, char** argv) {
  CLI::App app{"tangle: two-level manipulation planning for (dis)entangling tasks"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "tangle 0.1.0");
  app.add_option("--problems", tangle::app::extraProblemFolders(),
                 "a folder of problem classes, or one class folder, searched before $TANGLE_PROBLEM_PATH and the "
                 "bundled ones (repeatable; give it before the command)")
      ->check(CLI::ExistingDirectory);
  tangle::app::addSceneCommands(app);
  tangle::app::addRoadmapCommands(app);
  tangle::app::addBenchCommands(app);
  tangle::app::addRobotCommands(app);
  tangle::app::addPlanCommands(app);
  tangle::app::addDemoCommand(app);
  tangle::app::addServeCommand(app);
  tangle::app::addProblemsCommand(app);
  tangle::app::addSettingsCommand(app);
  tangle::app::addGraspsCommand(app);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL's info lines drown ours
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are CLI11 "errors" that exit 0; every other one is bad input.
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const tangle::scene::SceneError& e) {  // one line, whatever the file held
    std::fprintf(stderr, "error: %s\n", tangle::util::printableLine(e.what(), 1000).c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", tangle::util::printableLine(e.what(), 1000).c_str());
    return 1;
  }
  return tangle::app::exitCode();
}
