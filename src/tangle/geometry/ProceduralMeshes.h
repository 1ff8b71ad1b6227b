#pragma once
/// \file
/// \brief Meshes of the simple primitives' surfaces (box, cylinder, sphere, capsule).

#include <Eigen/Core>

#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief Closed, outward-wound mesh of an axis-aligned box centred at the origin.
TriangleMesh makeBox(const Eigen::Vector3d& size);

/// \brief Closed, outward-wound mesh of a cylinder along z centred at the origin, its
///        vertices on the true surface (`segments` around).
TriangleMesh makeCylinder(double radius, double length, int segments = 32);
/// \brief Closed, outward-wound UV sphere centred at the origin (`segments` around, half as many bands).
TriangleMesh makeSphere(double radius, int segments = 32);
/// \brief Closed, outward-wound capsule along z: a cylinder of `length` with hemispherical caps.
TriangleMesh makeCapsule(double radius, double length, int segments = 32);

}  // namespace tangle::geometry
