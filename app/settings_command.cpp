// `tangle settings [plan|build]`: every tunable a command's --set takes, with its default,
// range, unit and what it does.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "tangle/manipulation/ManipulationSettings.h"
#include "tangle/object_planning/AutoBuilder.h"

namespace tangle::app {
namespace {

struct SettingsOptions {
  std::string table = "plan";
  bool json = false;
};

template <class Settings>
void printTable(const std::vector<util::SettingField<Settings>>& table, bool json) {
  const Settings defaults;
  if (json) {
    auto out = nlohmann::json::array();
    for (const auto& f : table)
      out.push_back({{"name", f.name},
                     {"default", f.get(defaults)},
                     {"lower", f.lower},
                     {"upper", f.upper},
                     {"integer", f.integer},
                     {"unit", f.unit},
                     {"doc", f.doc}});
    std::printf("%s\n", out.dump(1).c_str());
    return;
  }
  for (const auto& f : table) {
    const std::string unit = f.unit.empty() ? "" : " " + f.unit;
    std::printf("%-42s %-10g [%g, %g]%s%s\n    %s\n", f.name.c_str(), f.get(defaults), f.lower, f.upper, unit.c_str(),
                f.integer ? ", whole" : "", f.doc.c_str());
  }
}

}  // namespace

void addSettingsCommand(CLI::App& app) {
  static SettingsOptions o;
  auto* cmd = app.add_subcommand(
      "settings",
      "The tunables --set takes: plan (tangle plan, replan, bench) or build (tangle roadmap build, bench build)");
  cmd->add_option("TABLE", o.table, "plan or build")->capture_default_str()->check(CLI::IsMember({"plan", "build"}));
  cmd->add_flag("--json", o.json, "as JSON: name, default, lower, upper, integer, unit, doc");
  cmd->callback([] {
    if (o.table == "plan")
      printTable(manipulation::manipulationSettingsTable(), o.json);
    else
      printTable(object_planning::autoBuildSettingsTable(), o.json);
  });
}

}  // namespace tangle::app
