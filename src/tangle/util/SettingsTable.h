#pragma once
/// \file
/// \brief A settings struct's tunables by name: each one's default, range, unit and a one-line
///        doc, read and written through the table (what `tangle settings` lists and `--set
///        NAME=VALUE` and Python's `settings={...}` write), like OMPL's ParamSet.

#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tangle/util/Format.h"

namespace tangle::util {

/// \brief One tunable of `Settings`: numbers only (counts are whole numbers, flags 0 or 1).
template <class Settings>
struct SettingField {
  std::string name;  ///< dotted, as the struct nests: "follow.resolution"
  std::string unit;  ///< "m", "rad", "s", ... or "" for a count, a share or a flag
  std::string doc;
  bool integer = false;
  double lower = 0.0, upper = 1.0;
  std::function<double(const Settings&)> get;
  std::function<void(Settings&, double)> set;
};

/// \brief A field reached by `access`, a generic lambda returning a reference to it from the
///        settings (const or not): `[](auto& s) -> auto& { return s.follow.resolution; }`.
template <class Settings, class Access>
SettingField<Settings> settingField(std::string name, Access access, double lower, double upper, std::string unit,
                                    std::string doc) {
  using T = std::remove_cv_t<std::remove_reference_t<decltype(access(std::declval<Settings&>()))>>;
  static_assert(std::is_arithmetic_v<T>, "a setting is a number, a count or a flag");
  return {std::move(name),
          std::move(unit),
          std::move(doc),
          std::is_integral_v<T>,
          lower,
          upper,
          [access](const Settings& s) { return static_cast<double>(access(s)); },
          [access](Settings& s, double v) { access(s) = static_cast<T>(v); }};
}

/// \brief Sets the named field, checked: std::invalid_argument naming the field and what it
///        takes when the name is unknown or the value not finite, out of range or not whole.
template <class Settings>
void setSetting(const std::vector<SettingField<Settings>>& table, Settings& settings, const std::string& name,
                double value) {
  for (const auto& f : table) {
    if (f.name != name) continue;
    if (!std::isfinite(value) || value < f.lower || value > f.upper || (f.integer && value != std::floor(value)))
      throw std::invalid_argument(util::format("setting %s: expected %s in [%g, %g]%s, got %g", name.c_str(),
                                               f.integer ? "a whole number" : "a number", f.lower, f.upper,
                                               f.unit.empty() ? "" : (" " + f.unit).c_str(), value));
    f.set(settings, value);
    return;
  }
  throw std::invalid_argument("no setting named '" + name + "' (tangle settings lists them)");
}

/// \brief "NAME=VALUE" split and the value read as a number; std::invalid_argument otherwise.
std::pair<std::string, double> parseSettingAssignment(const std::string& text);

}  // namespace tangle::util
