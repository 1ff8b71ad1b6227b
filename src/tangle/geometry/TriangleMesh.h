#pragma once
/// \file
/// \brief An indexed triangle mesh and the checks that make it usable for collision.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tangle/geometry/DerivedCache.h"

namespace tangle::geometry {

/// \brief An indexed triangle mesh; triangles wound counter-clockwise seen from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// What collision backends build from the mesh (FCL's bounding-volume tree), once for every
  /// world that has it; a mesh must not change once shared (shapes hold it const).
  DerivedCache derived;

  /// \brief Appends a triangle given by three positions (welding happens later).
  void addTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
};

/// \brief Merges vertices closer than `tolerance` and drops degenerate triangles.
void weldVertices(TriangleMesh& mesh, double tolerance = 1e-9);

/// \brief Result of the topology check of a mesh.
struct MeshCheck {
  bool closed = false;      ///< every edge is shared by exactly two triangles
  bool consistent = false;  ///< each shared edge is traversed once in each direction
  std::string reason;       ///< why not, for people
};

/// \brief Checks that the mesh is closed (watertight) and consistently wound.
MeshCheck checkMesh(const TriangleMesh& mesh);

/// \brief What orientMesh() changed.
struct MeshOrientation {
  std::size_t turned = 0;      ///< triangles whose winding was reversed
  std::size_t components = 0;  ///< edge-connected pieces of the mesh
  bool open = false;           ///< some edge is not shared by exactly two triangles
  /// \brief One sentence for a person ("" when nothing was turned).
  [[nodiscard]] std::string summary() const;
};

/// \brief Winds every piece of the mesh consistently, across the edges two of its triangles
///        share, and a closed piece outward (positive volume). An edge of one triangle or of
///        more than two stops the walk there; such a piece keeps the winding of its first
///        triangle.
MeshOrientation orientMesh(TriangleMesh& mesh);

/// \brief Signed volume (positive for an outward-wound closed mesh).
double signedVolume(const TriangleMesh& mesh);

/// \brief Radius of the smallest origin-centred sphere containing all vertices.
double boundingRadius(const TriangleMesh& mesh);

/// \brief Signed distance from `point` to the surface of a closed mesh: negative inside,
///        positive outside. A closed mesh wound outward is answered by its MeshDistance
///        (built once, kept in `derived`); any other by brute force over the triangles, the
///        side by the parity of a ray's crossings.
double signedDistance(const TriangleMesh& mesh, const Eigen::Vector3d& point);

/// \brief The brute-force answer: every triangle, the side by a ray's crossings (any winding).
double signedDistanceByParity(const TriangleMesh& mesh, const Eigen::Vector3d& point);

/// \brief Axis-aligned bounds (min, max) of the vertices.
std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds(const TriangleMesh& mesh);

}  // namespace tangle::geometry
