#include "tangle/geometry/MeshSampling.h"

#include <algorithm>
#include <limits>

namespace tangle::geometry {

SurfacePoints::SurfacePoints(const TriangleMesh& mesh, const Pose& pose) { add(mesh, pose); }

void SurfacePoints::add(const TriangleMesh& mesh, const Pose& pose) {
  double total = area();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d p0 = pose * mesh.vertices[t[0]], p1 = pose * mesh.vertices[t[1]],
                          p2 = pose * mesh.vertices[t[2]];
    const Eigen::Vector3d cross = (p1 - p0).cross(p2 - p0);
    const double a = 0.5 * cross.norm();
    if (!(a > 0)) continue;
    a_.push_back(p0);
    b_.push_back(p1);
    c_.push_back(p2);
    n_.push_back(cross.normalized());
    total += a;
    cumulative_.push_back(total);
  }
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> SurfacePoints::sample(std::mt19937& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double pick = u(rng) * cumulative_.back();
  const auto i = std::min<std::size_t>(
      static_cast<std::size_t>(std::lower_bound(cumulative_.begin(), cumulative_.end(), pick) - cumulative_.begin()),
      cumulative_.size() - 1);
  double s = u(rng), t = u(rng);
  if (s + t > 1) {
    s = 1 - s;
    t = 1 - t;
  }
  return {a_[i] + s * (b_[i] - a_[i]) + t * (c_[i] - a_[i]), n_[i]};
}

std::optional<RayHit> castRay(const TriangleMesh& mesh, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double min_distance) {
  std::optional<RayHit> best;
  for (const auto& t : mesh.triangles) {
    // Moller-Trumbore.
    const Eigen::Vector3d& p0 = mesh.vertices[t[0]];
    const Eigen::Vector3d e1 = mesh.vertices[t[1]] - p0, e2 = mesh.vertices[t[2]] - p0;
    const Eigen::Vector3d h = direction.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-18) continue;
    const Eigen::Vector3d s = origin - p0;
    const double u = s.dot(h) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = direction.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double d = e2.dot(q) / det;
    if (d <= min_distance || (best && d >= best->distance)) continue;
    best = RayHit{d, origin + d * direction, e1.cross(e2).normalized()};
  }
  return best;
}

TriangleMesh offsetAlongNormals(const TriangleMesh& mesh, double distance) {
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    for (auto i : t) normals[i] += n;  // area-weighted: |n| is twice the area
  }
  TriangleMesh out = mesh;
  for (std::size_t i = 0; i < out.vertices.size(); ++i)
    if (normals[i].norm() > 0) out.vertices[i] += distance * normals[i].normalized();
  return out;
}

}  // namespace tangle::geometry
