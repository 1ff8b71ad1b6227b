// The automatic builder's tunables by name (AutoBuilder.h says what each does).
#include "tangle/object_planning/AutoBuilder.h"

namespace tangle::object_planning {

// The name is the field's path in AutoBuildSettings: one spelling for both.
#define TANGLE_SETTING(path) \
#path, [](auto& s) -> auto& { return s.path; }

const std::vector<util::SettingField<AutoBuildSettings>>& autoBuildSettingsTable() {
  using util::settingField;
  using S = AutoBuildSettings;
  static const std::vector<util::SettingField<S>> table{
      settingField<S>(TANGLE_SETTING(radius), 1e-3, 10, "m", "connection radius (point travel)"),
      settingField<S>(TANGLE_SETTING(max_neighbors), 1, 1000, "", "nearest vertices a sample links to"),
      settingField<S>(TANGLE_SETTING(passage_links), 0, 1000, "",
                      "a sample linking to at most this many vertices is kept (it extends a passage)"),
      settingField<S>(TANGLE_SETTING(crowded_keep), 0, 1, "", "the share of other samples kept anyway"),
      settingField<S>(TANGLE_SETTING(general.contact), 0, 1, "", "draws: the object touching a fixture, retracted"),
      settingField<S>(TANGLE_SETTING(general.gaussian), 0, 1, "", "draws: Gaussian pairs"),
      settingField<S>(TANGLE_SETTING(general.bridge), 0, 1, "", "draws: bridge tests"),
      settingField<S>(TANGLE_SETTING(general.perturb), 0, 1, "", "draws: Gaussian steps from a vertex"),
      settingField<S>(TANGLE_SETTING(scales.sigma_position), 1e-5, 1, "m", "Gaussian steps: position"),
      settingField<S>(TANGLE_SETTING(scales.sigma_angle), 1e-4, 3.2, "rad", "Gaussian steps: angle"),
      settingField<S>(TANGLE_SETTING(scales.walk_step), 1e-3, 10, "", "a walk's step, in the sigmas"),
      settingField<S>(TANGLE_SETTING(scales.contact_gap), 1e-5, 0.1, "m",
                      "contact samples land this far off a surface"),
      settingField<S>(TANGLE_SETTING(scales.retraction_steps), 0, 1000, "", "retraction steps while in collision"),
      settingField<S>(TANGLE_SETTING(walk_share), 0, 1, "", "draws: walks from a vertex"),
      settingField<S>(TANGLE_SETTING(walk_steps), 1, 10000, "", "longest walk"),
      settingField<S>(TANGLE_SETTING(frontier_share), 0, 1, "", "vertex picks in an unserved end's component"),
      settingField<S>(TANGLE_SETTING(certify_resolution), 1e-5, 0.01, "m", "kept edges re-checked this finely"),
      settingField<S>(TANGLE_SETTING(certify_padding), 0, 0.01, "m", "... with the object this much thicker"),
      settingField<S>(TANGLE_SETTING(check_every), 1, 1000000, "", "samples between checks of the problems"),
      settingField<S>(TANGLE_SETTING(bridge_time), 0, 86400, "s", "bridging planner time per check"),
      settingField<S>(TANGLE_SETTING(bridge_iterations), 0, 100000000, "",
                      "bridging planner iterations (0: bridge_time alone)"),
  };
  return table;
}

#undef TANGLE_SETTING

}  // namespace tangle::object_planning
