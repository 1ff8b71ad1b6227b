#pragma once
/// \file
/// \brief The validator's own geometry of each shape primitive, from the shapes' parameters
///        and none of the planner's meshes: depth inside the solid, points on its surface,
///        and meshes whose vertices lie on the true surface.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "tangle/collision/Shape.h"
#include "tangle/geometry/TriangleMesh.h"

namespace tangle::validation {

/// \brief Depth of `p` (shape frame) inside the solid: > 0 inside, <= 0 outside; -infinity
///        where it cannot be told from the parameters (meshes from files).
double depthInside(const collision::Shape& shape, const Eigen::Vector3d& p);

/// \brief Points on a simple primitive's surface (box, sphere, cylinder, capsule), no farther
///        than `spacing` [m] apart along each face, in its frame; none for mesh-backed shapes.
std::vector<Eigen::Vector3d> surfaceSamples(const collision::Shape& shape, double spacing);

/// \brief The validator's own mesh of a split ring (torus arc with capped ends): vertices on
///        the true surface, facets within `tolerance` of it [m].
geometry::TriangleMesh replayRingMesh(const geometry::RingParams& ring, double tolerance);
/// \brief The same for a plate with round holes (the hole walls as polygons inscribed in the
///        circles, so the plate's mesh is never smaller than the plate).
geometry::TriangleMesh replayPlateMesh(const geometry::CardParams& card, double tolerance);

/// \brief The mesh the validator checks a mesh-backed shape with: its own for procedural
///        shapes (within `tolerance`), the file's as loaded; nullptr for simple primitives.
std::shared_ptr<const geometry::TriangleMesh> replayMesh(const collision::Shape& shape, double tolerance);

}  // namespace tangle::validation
