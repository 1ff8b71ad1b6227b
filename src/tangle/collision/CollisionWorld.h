#pragma once
/// \file
/// \brief The collision interface every layer above uses; FclCollisionWorld implements it.

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tangle/collision/AllowedCollisionMatrix.h"
#include "tangle/collision/Shape.h"
#include "tangle/geometry/Pose.h"

namespace tangle::collision {

/// \brief Index of a body in a world; stable for the world's lifetime.
using BodyId = std::size_t;

/// \brief A pair of bodies found in contact.
struct Contact {
  BodyId a = 0;
  BodyId b = 0;
};

/// \brief Result of a distance query between two bodies.
struct DistanceResult {
  double distance = std::numeric_limits<double>::infinity();  ///< <= 0 when in contact
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();          ///< nearest point on a (world)
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();          ///< nearest point on b (world)
};

/// \brief A set of posed bodies and the pairs allowed to touch. Geometry is shared and
///        immutable; poses are per world, so each thread clones its own world.
class CollisionWorld {
 public:
  virtual ~CollisionWorld() = default;

  /// \brief Adds a body; names must be unique (std::invalid_argument otherwise).
  virtual BodyId addBody(const std::string& name, const Shape& shape, const geometry::Pose& pose) = 0;
  /// \brief Moves a body. noexcept: called in the planners' hot loops.
  virtual void setPose(BodyId body, const geometry::Pose& pose) noexcept = 0;
  /// \brief The body's current pose.
  [[nodiscard]] virtual const geometry::Pose& pose(BodyId body) const = 0;
  /// \brief Disabled bodies take part in no query.
  virtual void setEnabled(BodyId body, bool enabled) = 0;
  [[nodiscard]] virtual bool enabled(BodyId body) const = 0;
  /// \brief Allows or forbids contact between two bodies.
  virtual void setAllowed(BodyId a, BodyId b, bool allowed) = 0;
  [[nodiscard]] virtual bool allowed(BodyId a, BodyId b) const = 0;
  /// \brief Marks a body static (fixed in the world, like every obstacle): two static bodies
  ///        are never checked against each other. O(1), where allowing every obstacle pair is
  ///        O(n^2) (10,000 obstacles).
  virtual void setStatic(BodyId body, bool is_static) = 0;

  [[nodiscard]] virtual std::size_t size() const = 0;
  [[nodiscard]] virtual const std::string& name(BodyId body) const = 0;
  [[nodiscard]] virtual const Shape& shape(BodyId body) const = 0;
  /// \brief Radius about the body's origin that holds its shape (cached).
  [[nodiscard]] virtual double boundingRadius(BodyId body) const = 0;
  /// \brief The body called `name`, if any.
  [[nodiscard]] virtual std::optional<BodyId> find(std::string_view name) const = 0;

  /// \brief True when the two bodies overlap (ignores the allowed matrix and enabled flags).
  [[nodiscard]] virtual bool collide(BodyId a, BodyId b) const = 0;
  /// \brief False when the bodies are certainly more than `margin` [m] apart: their
  ///        axis-aligned bounding boxes are, or a separation test or distance bound of the
  ///        ContactTests table shows it. Such bodies cannot touch while their points together
  ///        move less than that: motion checks skip them.
  [[nodiscard]] virtual bool mayBeWithin(BodyId a, BodyId b, double margin) const = 0;
  /// \brief First contact of `body` with any enabled body whose contact is not allowed.
  [[nodiscard]] virtual std::optional<Contact> firstContact(BodyId body) const = 0;
  /// \brief First contact among all enabled pairs that are not allowed.
  [[nodiscard]] virtual std::optional<Contact> firstContact() const = 0;
  /// \brief Minimum distance between two bodies (separation; <= 0 when touching).
  [[nodiscard]] virtual DistanceResult distance(BodyId a, BodyId b) const = 0;

  /// \brief A copy sharing geometry, with its own poses.
  [[nodiscard]] virtual std::unique_ptr<CollisionWorld> clone() const = 0;

  /// \brief Applies a name-based allowed-collision matrix to every pair of bodies.
  void applyAllowedCollisionMatrix(const AllowedCollisionMatrix& acm);
  /// \brief Looks up a body, throwing std::out_of_range naming it when absent.
  [[nodiscard]] BodyId require(std::string_view name) const;
};

class ContactTests;
/// \brief The general table of special-purpose tests, no plug-in's (ContactTests.h).
std::shared_ptr<const ContactTests> defaultContactTests();

/// \brief The FCL backend (meshes as OBBRSS bounding-volume hierarchies); pairs the `tests`
///        table decides never reach FCL.
std::unique_ptr<CollisionWorld> makeFclCollisionWorld(
    std::shared_ptr<const ContactTests> tests = defaultContactTests());

}  // namespace tangle::collision
