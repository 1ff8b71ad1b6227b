#pragma once
/// \file
/// \brief Points on mesh surfaces and rays through them: what narrow-passage sampling and
///        grasp generation need of a mesh.

#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "tangle/geometry/Pose.h"
#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief Area-weighted random points on a set of posed meshes, with their outward normals.
///        Immutable once built.
class SurfacePoints {
 public:
  SurfacePoints() = default;
  /// \brief The surface of one mesh placed at `pose`.
  SurfacePoints(const TriangleMesh& mesh, const Pose& pose);
  /// \brief Adds a mesh placed at `pose`.
  void add(const TriangleMesh& mesh, const Pose& pose);

  [[nodiscard]] bool empty() const { return cumulative_.empty(); }
  [[nodiscard]] double area() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  /// \brief A point and the outward unit normal of its triangle (requires !empty()).
  [[nodiscard]] std::pair<Eigen::Vector3d, Eigen::Vector3d> sample(std::mt19937& rng) const;

 private:
  std::vector<Eigen::Vector3d> a_, b_, c_, n_;
  std::vector<double> cumulative_;
};

/// \brief A hit of a ray on a mesh.
struct RayHit {
  double distance = 0.0;  ///< along the (unit) direction
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< outward normal of the hit triangle
};

/// \brief The nearest hit farther than `min_distance` of the ray from `origin` along the
///        unit `direction` (every triangle is tried: meshes of a grasped object are small).
std::optional<RayHit> castRay(const TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double min_distance = 1e-9);

/// \brief The mesh with every vertex moved `distance` along its area-weighted normal: an
///        approximate offset surface, close to exact for small distances on smooth meshes.
TriangleMesh offsetAlongNormals(const TriangleMesh& mesh, double distance);

}  // namespace tangle::geometry
