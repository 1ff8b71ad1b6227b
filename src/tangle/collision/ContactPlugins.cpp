// The contact-test plug-ins a scene may declare, and the tables made from a declaration.
#include <stdexcept>

#include "tangle/collision/ContactTests.h"
#include "tangle/plugins/split_ring/RingPlateContact.h"

namespace tangle::collision {

const std::vector<ContactTestPlugin>& contactTestPlugins() {
  static const std::vector<ContactTestPlugin> plugins{splitRingPlatePlugin()};
  return plugins;
}

std::shared_ptr<const ContactTests> contactTestsWith(const std::vector<std::string>& names) {
  if (names.empty()) return defaultContactTests();
  auto tests = std::make_shared<ContactTests>(*defaultContactTests());
  for (const auto& name : names) {
    const ContactTestPlugin* found = nullptr;
    std::string known;
    for (const auto& p : contactTestPlugins()) {
      if (p.name == name) found = &p;
      known += (known.empty() ? "" : ", ") + p.name;
    }
    if (found == nullptr)
      throw std::invalid_argument("no contact-test plug-in named '" + name + "' (known: " + known + ")");
    found->add(*tests);
  }
  return tests;
}

}  // namespace tangle::collision
