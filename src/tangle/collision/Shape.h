#pragma once
/// \file
/// \brief Collision shapes. Primitives are centred at their frame's origin; cylinders and
///        capsules run along their local z axis.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <variant>

#include "tangle/geometry/HoledPlate.h"
#include "tangle/geometry/SplitRing.h"
#include "tangle/geometry/TriangleMesh.h"

namespace tangle::collision {

/// \brief An axis-aligned box of the given full size [m].
struct Box {
  Eigen::Vector3d size{0.1, 0.1, 0.1};
};
/// \brief A sphere [m].
struct Sphere {
  double radius = 0.05;
};
/// \brief A cylinder along z, `length` its full height [m].
struct Cylinder {
  double radius = 0.05;
  double length = 0.1;
};
/// \brief A capsule along z: a cylinder of `length` with hemispherical caps of `radius`.
struct Capsule {
  double radius = 0.05;
  double length = 0.1;
};
/// \brief A triangle mesh, shared and immutable.
struct Mesh {
  std::shared_ptr<const geometry::TriangleMesh> mesh;
};
/// \brief A split ring (torus with a missing arc, geometry/SplitRing.h). Its mesh serves the
///        general tests; exact pair tests come from contact-test plug-ins (ContactTests.h).
struct SplitRing {
  geometry::RingParams params;
  std::shared_ptr<const geometry::TriangleMesh> mesh;
};
/// \brief A plate with round holes (geometry/HoledPlate.h); mesh as for SplitRing.
struct HoledPlate {
  geometry::CardParams params;
  std::shared_ptr<const geometry::TriangleMesh> mesh;
};

/// \brief Any collision shape.
using Shape = std::variant<Box, Sphere, Cylinder, Capsule, Mesh, SplitRing, HoledPlate>;

/// \brief A split ring with its mesh built from the parameters: the enclosing one (a solid that
///        holds the true ring), so that collision checks against it never miss a touch.
SplitRing makeSplitRing(const geometry::RingParams& params);
/// \brief A holed plate with its mesh built from the parameters.
HoledPlate makeHoledPlate(const geometry::CardParams& params);

/// \brief The triangle mesh of a mesh-backed shape (Mesh, SplitRing, HoledPlate), else nullptr.
const geometry::TriangleMesh* meshOf(const Shape& shape);

/// \brief A triangle mesh of the shape's surface: the shape's own for mesh-backed shapes,
///        else a fine triangulation of the primitive (vertices on its true surface).
std::shared_ptr<const geometry::TriangleMesh> surfaceMesh(const Shape& shape);

/// \brief Radius of the smallest sphere about the shape's origin that holds the shape.
double boundingRadius(const Shape& shape);

/// \brief Signed distance from `point` (in the shape's frame) to the shape's surface: negative
///        inside. Exact for primitives, over the triangles for mesh-backed shapes.
double signedDistance(const Shape& shape, const Eigen::Vector3d& point);

/// \brief A short name of the shape kind ("box", "mesh", ...).
const char* kindName(const Shape& shape);

/// \brief The shape grown by `pad` [m] on every side (a mesh offset along its normals).
///        std::invalid_argument for a negative or non-finite pad.
Shape grownShape(const Shape& shape, double pad);

/// \brief The shape for checks that use none of the planner's own conservative geometry:
///        primitives as they are, mesh-backed shapes as plain meshes with their vertices on
///        the true surface (finer than the planner's enclosing meshes where those differ).
Shape trueSurfaceShape(const Shape& shape);

/// \brief Every parameter that defines the shape, in a fixed order: real numbers to `number`,
///        counts and indices to `integer` (what a fingerprint of the geometry hashes).
void forEachParameter(const Shape& shape, const std::function<void(double)>& number,
                      const std::function<void(long long)>& integer);

}  // namespace tangle::collision
