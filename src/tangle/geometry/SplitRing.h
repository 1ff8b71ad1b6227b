#pragma once
/// \file
/// \brief The split ring primitive, a torus with a missing arc: its parameters, meshes and
///        distances. Everything tangle knows of this shape's geometry is here.

#include <Eigen/Core>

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

/// \brief Throws std::invalid_argument naming the parameter when the ring cannot be built.
void validate(const RingParams& params);

/// \brief Closed, outward-wound mesh of the split ring (capped ends). Its vertices lie on the
///        ring's surface, so its facets lie inside it (by up to about r(1 - cos(pi/m)) plus
///        R(1 - cos(pi/n))); `enclosing` pushes them out so that every facet lies on or outside
///        it: a solid that holds the ring, for checks that must not miss a touch.
TriangleMesh makeRing(const RingParams& params, bool enclosing = false);

/// \brief Exact signed distance from `p` (ring frame) to the split ring: negative inside.
double signedDistance(const RingParams& ring, const Eigen::Vector3d& p) noexcept;

/// \brief Signed distance to the full torus: a lower bound of the ring's (the missing arc only
///        removes material), at a fraction of the cost.
double torusDistance(const RingParams& ring, const Eigen::Vector3d& p) noexcept;

/// \brief The ring grown by `pad` [m] on every side: a thicker wire, and end caps turned in so
///        that every cap point moves at least `pad`.
RingParams grown(const RingParams& ring, double pad);

/// \brief The same ring meshed `factor` times finer each way.
RingParams refined(const RingParams& ring, int factor);

}  // namespace tangle::geometry
