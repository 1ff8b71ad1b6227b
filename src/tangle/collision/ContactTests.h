#pragma once
/// \file
/// \brief Special-purpose contact tests by pair of shape kinds. A collision world asks the
///        table before its general (FCL) test: an exact pair test may decide the pair, and a
///        distance bound of either shape may prove a far pair free. Exact pair tests come
///        from contact-test plug-ins (src/tangle/plugins/), which a scene declares by name.

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "tangle/collision/Shape.h"
#include "tangle/geometry/Pose.h"

namespace tangle::collision {

/// \brief Outcome of an exact test; Unknown asks the caller for the general (mesh) test.
enum class ExactContact { Free, Collision, Unknown };

/// \brief Decides contact of two posed shapes, or answers Unknown.
using PairContactTest = ExactContact (*)(const Shape& a, const geometry::Pose& a_pose, const Shape& b,
                                         const geometry::Pose& b_pose) noexcept;
/// \brief True when the two posed shapes are certainly more than `margin` [m] apart (false
///        when unsure).
using PairSeparationTest = bool (*)(const Shape& a, const geometry::Pose& a_pose, const Shape& b,
                                    const geometry::Pose& b_pose, double margin) noexcept;
/// \brief A lower bound of the distance from `point` (in the shape's frame) to the shape
///        (exact is best; negative inside).
using DistanceBound = double (*)(const Shape& shape, const Eigen::Vector3d& point) noexcept;

/// \brief The index of shape type T in Shape (its kind).
template <class T, class Variant = Shape>
struct ShapeKind;
template <class T, class... Ts>
struct ShapeKind<T, std::variant<Ts...>> {
  static constexpr std::size_t value = [] {
    constexpr bool is[] = {std::is_same_v<T, Ts>...};
    for (std::size_t i = 0; i < sizeof...(Ts); ++i)
      if (is[i]) return i;
    return sizeof...(Ts);
  }();
  static_assert(value < sizeof...(Ts), "not a collision::Shape type");
};
template <class T>
constexpr std::size_t shapeKind() {
  return ShapeKind<T>::value;
}

inline constexpr std::size_t kShapeKinds = std::variant_size_v<Shape>;

/// \brief The table of special-purpose tests. Built once, then shared read-only by worlds and
///        their clones (safe between threads).
class ContactTests {
 public:
  /// \brief Registers the exact test of kinds (a, b); it also serves (b, a), arguments swapped.
  void addPairTest(std::size_t kind_a, std::size_t kind_b, PairContactTest pair_test);
  /// \brief Registers a separation test of kinds (a, b); it also serves (b, a).
  void addPairSeparation(std::size_t kind_a, std::size_t kind_b, PairSeparationTest separation);
  /// \brief Registers a distance bound for shapes of `kind`.
  void addDistanceBound(std::size_t kind, DistanceBound bound);

  /// \brief The registered answer for two posed shapes whose bounding radii are given: the
  ///        pair test, else Free when a bound shows either body's bounding sphere clear of
  ///        the other shape, else Unknown.
  [[nodiscard]] ExactContact test(const Shape& a, const geometry::Pose& a_pose, double a_radius, const Shape& b,
                                  const geometry::Pose& b_pose, double b_radius) const noexcept;
  /// \brief True when the registered tests show the two shapes more than `margin` apart: the
  ///        pair's separation test, or a bound showing either body's bounding sphere that
  ///        far clear of the other shape. False when unsure.
  [[nodiscard]] bool separated(const Shape& a, const geometry::Pose& a_pose, double a_radius, const Shape& b,
                               const geometry::Pose& b_pose, double b_radius, double margin) const noexcept;

 private:
  struct PairEntry {
    PairContactTest test = nullptr;
    bool swapped = false;
    PairSeparationTest separation = nullptr;
    bool separation_swapped = false;
  };
  std::array<std::array<PairEntry, kShapeKinds>, kShapeKinds> pairs_{};
  std::array<DistanceBound, kShapeKinds> bounds_{};
};

/// \brief The general table: the distance bounds of the mesh-backed primitives that have a
///        cheap one (SplitRing, HoledPlate), no pair test. Shared, read-only.
std::shared_ptr<const ContactTests> defaultContactTests();

/// \brief A set of exact tests a scene may declare (`contact_tests: [NAME, ...]`,
///        docs/scene-format.md): what a pair of shapes with their own contact knowledge brings
///        to every collision world of that scene.
struct ContactTestPlugin {
  std::string name;
  std::string description;
  std::function<void(ContactTests&)> add;
};

/// \brief The contact-test plug-ins tangle knows (src/tangle/plugins/), by name.
const std::vector<ContactTestPlugin>& contactTestPlugins();

/// \brief The plug-in called `name`; std::invalid_argument naming it and the known ones when
///        there is none.
const ContactTestPlugin& contactTestPlugin(const std::string& name);

/// \brief The general table with the named plug-ins' tests added; the general table itself
///        when `names` is empty. std::invalid_argument naming an unknown plug-in and the
///        known ones.
std::shared_ptr<const ContactTests> contactTestsWith(const std::vector<std::string>& names);

}  // namespace tangle::collision
