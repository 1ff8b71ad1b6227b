#pragma once
/// \file
/// \brief Which pairs of bodies may touch, by name (as MoveIt's allowed-collision matrix).

#include <set>
#include <string>
#include <utility>

namespace tangle::collision {

/// \brief A symmetric set of body-name pairs whose contact is allowed, plus bodies allowed
///        to touch anything.
class AllowedCollisionMatrix {
 public:
  /// \brief Allows (or forbids again) contact between bodies `a` and `b`.
  void setAllowed(const std::string& a, const std::string& b, bool allowed = true);
  /// \brief Allows (or forbids again) contact between `a` and every other body.
  void setAllowedAll(const std::string& a, bool allowed = true);
  /// \brief True when contact between `a` and `b` is allowed.
  [[nodiscard]] bool allowed(const std::string& a, const std::string& b) const;
  /// \brief Number of explicitly allowed pairs.
  [[nodiscard]] std::size_t pairCount() const { return pairs_.size(); }

 private:
  static std::pair<std::string, std::string> ordered(const std::string& a, const std::string& b);
  std::set<std::pair<std::string, std::string>> pairs_;
  std::set<std::string> everything_;
};

}  // namespace tangle::collision
