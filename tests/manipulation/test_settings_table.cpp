// The settings tables: every tunable's default lies in its range, the table writes the very
// field it names, and bad values are refused naming the setting.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tangle/manipulation/ManipulationSettings.h"
#include "tangle/object_planning/AutoBuilder.h"

using namespace tangle;

namespace {

template <class Settings>
void checkTable(const std::vector<util::SettingField<Settings>>& table) {
  const Settings defaults;
  std::set<std::string> names;
  for (const auto& f : table) {
    SCOPED_TRACE(f.name);
    EXPECT_TRUE(names.insert(f.name).second) << "named twice";
    EXPECT_FALSE(f.doc.empty());
    EXPECT_LE(f.lower, f.upper);
    const double d = f.get(defaults);
    EXPECT_GE(d, f.lower);
    EXPECT_LE(d, f.upper);
    // Each end of the range is written and read back; only this field changes.
    for (const double v : {f.lower, f.upper}) {
      Settings s;
      util::setSetting(table, s, f.name, v);
      EXPECT_EQ(f.get(s), v);
      for (const auto& other : table)
        if (other.name != f.name && other.get(s) != other.get(defaults))
          ADD_FAILURE() << "setting " << f.name << " changed " << other.name;
    }
    Settings s;
    EXPECT_THROW(util::setSetting(table, s, f.name, f.upper + 1.0), std::invalid_argument);
    EXPECT_THROW(util::setSetting(table, s, f.name, std::nan("")), std::invalid_argument);
    if (f.integer && f.upper > f.lower) {
      EXPECT_THROW(util::setSetting(table, s, f.name, f.lower + 0.5), std::invalid_argument);
    }
    EXPECT_EQ(f.get(s), d) << "a refused value changed the setting";
  }
}

}  // namespace

TEST(SettingsTable, ManipulationTunablesHaveTheirDefaultsInRangeAndWriteTheirOwnField) {
  checkTable(manipulation::manipulationSettingsTable());
  manipulation::ManipulationSettings s;
  util::setSetting(manipulation::manipulationSettingsTable(), s, "follow.ik.max_restarts", 7);
  util::setSetting(manipulation::manipulationSettingsTable(), s, "put_down.turn_weight", 0.5);
  EXPECT_EQ(s.follow.ik.max_restarts, 7);
  EXPECT_EQ(s.put_down.turn_weight, 0.5);
}

TEST(SettingsTable, BuilderTunablesHaveTheirDefaultsInRangeAndWriteTheirOwnField) {
  checkTable(object_planning::autoBuildSettingsTable());
  object_planning::AutoBuildSettings s;
  util::setSetting(object_planning::autoBuildSettingsTable(), s, "scales.sigma_angle", 0.2);
  EXPECT_EQ(s.scales.sigma_angle, 0.2);
}

TEST(SettingsTable, AssignmentsAreReadOrRefusedWithTheirName) {
  EXPECT_EQ(util::parseSettingAssignment("follow.resolution=0.002"),
            (std::pair<std::string, double>{"follow.resolution", 0.002}));
  for (const char* bad : {"follow.resolution", "=1", "follow.resolution=", "follow.resolution=1mm", "a=1e999"})
    EXPECT_THROW(util::parseSettingAssignment(bad), std::invalid_argument) << bad;
  manipulation::ManipulationSettings s;
  try {
    util::setSetting(manipulation::manipulationSettingsTable(), s, "follow.nope", 1);
    ADD_FAILURE() << "an unknown setting was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'follow.nope'"), std::string::npos);
  }
}
