#include "commands.h"
namespace tangle::app {
void addDemoCommand(CLI::App& app) { app.add_subcommand("demo", "Show what tangle does on the bundled problems"); }
}  // namespace tangle::app
