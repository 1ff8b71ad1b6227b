// The contact-test plug-ins a scene may declare, and the tables made from a declaration.
#include <stdexcept>

#include "tangle/collision/ContactTests.h"
#include "tangle/plugins/split_ring/RingPlateContact.h"

namespace tangle::collision {

const std::vector<ContactTestPlugin>& contactTestPlugins() {
  static const std::vector<ContactTestPlugin> plugins{splitRingPlatePlugin()};
  return plugins;
}

const ContactTestPlugin& contactTestPlugin(const std::string& name) {
  std::string known;
  for (const auto& p : contactTestPlugins()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("no contact-test plug-in named '" + name + "' (known: " + known + ")");
}

std::shared_ptr<const ContactTests> contactTestsWith(const std::vector<std::string>& names) {
  if (names.empty()) return defaultContactTests();
  auto tests = std::make_shared<ContactTests>(*defaultContactTests());
  for (const auto& name : names) contactTestPlugin(name).add(*tests);
  return tests;
}

}  // namespace tangle::collision
