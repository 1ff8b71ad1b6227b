#pragma once
/// \file
/// \brief What users derive from an immutable value once and share (a collision backend's
///        bounding-volume tree of a mesh), kept with the value instead of in a global cache.

#include <functional>
#include <memory>
#include <mutex>
#include <typeindex>
#include <utility>
#include <vector>

namespace tangle::geometry {

/// \brief One derived object per type, made on first use and shared by every later user; safe
///        to use from several threads. A copy starts empty: the copy may then be changed.
class DerivedCache {
 public:
  DerivedCache() = default;
  DerivedCache(const DerivedCache& /*other*/) noexcept {}
  DerivedCache& operator=(const DerivedCache& other) noexcept {
    if (this != &other) {
      std::lock_guard lock(mutex_);
      items_.clear();
    }
    return *this;
  }
  ~DerivedCache() = default;

  /// \brief The `T` made before, or `make()`'s, kept (`make` runs at most once per type).
  template <class T>
  std::shared_ptr<const T> get(const std::function<std::shared_ptr<const T>()>& make) const {
    std::lock_guard lock(mutex_);
    for (const auto& [type, item] : items_)
      if (type == std::type_index(typeid(T))) return std::static_pointer_cast<const T>(item);
    auto made = make();
    items_.emplace_back(std::type_index(typeid(T)), made);
    return made;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::vector<std::pair<std::type_index, std::shared_ptr<const void>>> items_;
};

}  // namespace tangle::geometry
