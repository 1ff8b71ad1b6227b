#include "tangle/collision/AllowedCollisionMatrix.h"

namespace tangle::collision {

std::pair<std::string, std::string> AllowedCollisionMatrix::ordered(const std::string& a, const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

void AllowedCollisionMatrix::setAllowed(const std::string& a, const std::string& b, bool allowed) {
  if (allowed)
    pairs_.insert(ordered(a, b));
  else
    pairs_.erase(ordered(a, b));
}

void AllowedCollisionMatrix::setAllowedAll(const std::string& a, bool allowed) {
  if (allowed)
    everything_.insert(a);
  else
    everything_.erase(a);
}

bool AllowedCollisionMatrix::allowed(const std::string& a, const std::string& b) const {
  return everything_.count(a) != 0 || everything_.count(b) != 0 || pairs_.count(ordered(a, b)) != 0;
}

}  // namespace tangle::collision
