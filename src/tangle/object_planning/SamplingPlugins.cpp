// The sampler plug-ins a scene may declare, and the declaration read against them.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tangle/object_planning/PassageSamplers.h"
#include "tangle/plugins/split_ring/SplitRingSampling.h"
#include "tangle/util/Format.h"

namespace tangle::object_planning {

const std::vector<SamplingPlugin>& samplingPlugins() {
  static const std::vector<SamplingPlugin> plugins{splitRingSamplingPlugin()};
  return plugins;
}

namespace {

std::string knownNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

}  // namespace

std::optional<PassageSampling> declaredPassageSampling(const scene::Scene& scene, SamplerScales scales,
                                                       const SamplerParameters& overrides) {
  if (!scene.sampling) {
    if (!overrides.empty())
      throw std::invalid_argument("sampler parameters given, but the scene " + scene.name +
                                  " declares no sampler plug-in (sampling: {plugin: ...})");
    return std::nullopt;
  }
  const auto& declared = *scene.sampling;
  const auto& plugins = samplingPlugins();
  std::vector<std::string> names;
  const SamplingPlugin* plugin = nullptr;
  for (const auto& p : plugins) {
    names.push_back(p.name);
    if (p.name == declared.plugin) plugin = &p;
  }
  if (plugin == nullptr)
    throw std::invalid_argument(declared.where + ".plugin: no sampler plug-in named '" + declared.plugin +
                                "' (known: " + knownNames(names) + ")");
  SamplerParameters values;
  std::vector<std::string> parameter_names;
  for (const auto& p : plugin->parameters) {
    values[p.name] = p.value;
    parameter_names.push_back(p.name);
  }
  auto set = [&](const std::string& where, const std::string& name, double value) {
    const auto it = std::find_if(plugin->parameters.begin(), plugin->parameters.end(),
                                 [&](const SamplerParameter& p) { return p.name == name; });
    if (it == plugin->parameters.end())
      throw std::invalid_argument(where + ": plug-in " + plugin->name + " has no parameter '" + name +
                                  "' (its parameters: " + knownNames(parameter_names) + ")");
    if (!std::isfinite(value) || value < it->lower || value > it->upper)
      throw std::invalid_argument(
          util::format("%s: %s must be in [%g, %g], got %g", where.c_str(), name.c_str(), it->lower, it->upper, value));
    values[name] = value;
  };
  for (const auto& [name, value] : declared.parameters) set(declared.where + "." + name, name, value);
  for (const auto& [name, value] : overrides) set("--sampler-param " + name, name, value);
  return plugin->make(scene, scales, values);
}

}  // namespace tangle::object_planning
