#pragma once
/// \file
/// \brief Procedural meshes: a split ring, a card with holes, and the primitives' surfaces.

#include <Eigen/Core>
#include <vector>

#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief A torus with a missing arc. Frame: centre at the origin, ring in the x-y plane,
///        the missing arc centred on the +x axis.
struct RingParams {
  double major_radius = 0.035;   ///< R, centre of the wire to the ring centre [m]
  double minor_radius = 0.0025;  ///< r, wire radius [m]
  double gap_angle = 0.2618;     ///< g, angle of the missing arc [rad]; 0 gives a closed torus
  int major_segments = 64;       ///< segments along the full circle (the arc gets its share)
  int minor_segments = 12;       ///< segments around the wire
};

/// \brief A circular hole through the card, centre in the card's x-y plane.
struct CardHole {
  Eigen::Vector2d center{0.0, 0.0};
  double radius = 0.012;
};

/// \brief A plate with circular holes. Frame: centre at the origin, width along x, height
///        along y, thickness along z.
struct CardParams {
  double width = 0.16;
  double height = 0.08;
  double thickness = 0.004;
  std::vector<CardHole> holes{{{-0.035, 0.0}, 0.012}, {{0.035, 0.0}, 0.012}};
  int boundary_segments = 16;  ///< segments per side of each hole's cell (sets the hole's polygon)
};

/// \brief Throws std::invalid_argument naming the parameter when the ring cannot be built.
void validate(const RingParams& params);
/// \brief Throws std::invalid_argument naming the parameter when the card cannot be built.
void validate(const CardParams& params);

/// \brief Closed, outward-wound mesh of the split ring (capped ends). Its vertices lie on the
///        ring's surface, so its facets lie inside it (by up to about r(1 - cos(pi/m)) plus
///        R(1 - cos(pi/n))); `enclosing` pushes them out so that every facet lies on or outside
///        it: a solid that holds the ring, for checks that must not miss a touch.
TriangleMesh makeRing(const RingParams& params, bool enclosing = false);

/// \brief Closed, outward-wound mesh of the card with its holes.
TriangleMesh makeCard(const CardParams& params);

/// \brief Closed, outward-wound mesh of an axis-aligned box centred at the origin.
TriangleMesh makeBox(const Eigen::Vector3d& size);

/// \brief Closed, outward-wound mesh of a cylinder along z centred at the origin, its
///        vertices on the true surface (`segments` around).
TriangleMesh makeCylinder(double radius, double length, int segments = 32);
/// \brief Closed, outward-wound UV sphere centred at the origin (`segments` around, half as many rings).
TriangleMesh makeSphere(double radius, int segments = 32);
/// \brief Closed, outward-wound capsule along z: a cylinder of `length` with hemispherical caps.
TriangleMesh makeCapsule(double radius, double length, int segments = 32);

}  // namespace tangle::geometry
