#pragma once
/// \file
/// \brief Signed distance to a closed, consistently wound triangle mesh in logarithmic time:
///        an axis-aligned bounding-box tree finds the closest point, and the angle-weighted
///        pseudonormal of the closest feature (face, edge or vertex) gives the side
///        (Baerentzen and Aanaes, "Signed distance computation using the angle weighted
///        pseudonormal", 2005).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief Immutable once built; queries are const and safe from several threads.
class MeshDistance {
 public:
  /// \brief Requires a closed, consistently wound mesh (checkMesh), wound outward for the
  ///        inside to be negative; std::invalid_argument otherwise.
  explicit MeshDistance(const TriangleMesh& mesh);

  /// \brief Distance to the surface, negative inside.
  [[nodiscard]] double signedDistance(const Eigen::Vector3d& point) const;

  /// \brief The one built for `mesh` before (kept in its DerivedCache), or nullptr when the
  ///        mesh is open, inconsistently wound or wound inward.
  static std::shared_ptr<const MeshDistance> of(const TriangleMesh& mesh);

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::uint32_t first = 0, count = 0;  // a leaf: triangles order_[first, first + count)
    std::uint32_t left = 0, right = 0;   // an inner node (count == 0): its children
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, int depth);

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<Eigen::Vector3d> face_normal_, vertex_normal_;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normal_;  // per triangle: edges (0,1), (1,2), (2,0)
  std::vector<Eigen::Vector3d> centroid_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace tangle::geometry
