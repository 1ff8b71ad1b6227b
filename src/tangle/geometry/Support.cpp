#include "tangle/geometry/Support.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace tangle::geometry {

Eigen::Vector3d centreOfMass(const TriangleMesh& mesh) {
  double volume = 0.0, area = 0.0;
  Eigen::Vector3d by_volume = Eigen::Vector3d::Zero(), by_area = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    const auto& b = mesh.vertices[t[1]];
    const auto& c = mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;  // the tetrahedron with the origin
    volume += v;
    by_volume += v * (a + b + c) / 4.0;
    const double s = 0.5 * (b - a).cross(c - a).norm();
    area += s;
    by_area += s * (a + b + c) / 3.0;
  }
  if (checkMesh(mesh).closed && std::abs(volume) > 1e-15) return by_volume / volume;
  if (area > 0.0) return by_area / area;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) mean += v;
  return mesh.vertices.empty() ? mean : Eigen::Vector3d(mean / static_cast<double>(mesh.vertices.size()));
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  // Andrew's monotone chain.
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end(),
                      [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).squaredNorm() < 1e-24; }),
          p.end());
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

double depthInside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  if (polygon.size() < 3) return -std::numeric_limits<double>::infinity();
  double depth = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    const Eigen::Vector2d edge = b - a;
    const double length = edge.norm();
    if (length <= 0.0) continue;
    // Counter-clockwise: the inside is on the left of every edge.
    depth = std::min(depth, (edge.x() * (p.y() - a.y()) - edge.y() * (p.x() - a.x())) / length);
  }
  return depth;
}

bool SupportFace::covers(const Eigen::Vector2d& p, double margin) const {
  const Eigen::Vector2d d = p - centre;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  return std::abs(local.x()) <= half.x() - margin && std::abs(local.y()) <= half.y() - margin;
}

std::vector<Eigen::Vector2d> SupportFace::clip(std::vector<Eigen::Vector2d> polygon) const {
  // Sutherland-Hodgman against the rectangle's four sides, in the face's own coordinates.
  const double c = std::cos(yaw), s = std::sin(yaw);
  for (auto& p : polygon) {
    const Eigen::Vector2d d = p - centre;
    p = Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }
  for (int side = 0; side < 4 && polygon.size() >= 3; ++side) {
    const int axis = side % 2;
    const double sign = side < 2 ? 1.0 : -1.0;
    auto inside = [&](const Eigen::Vector2d& p) { return sign * p[axis] <= half[axis]; };
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Eigen::Vector2d& a = polygon[i];
      const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
      if (inside(a)) out.push_back(a);
      if (inside(a) != inside(b)) {
        const double t = (sign * half[axis] - a[axis]) / (b[axis] - a[axis]);
        out.push_back(a + t * (b - a));
      }
    }
    polygon = std::move(out);
  }
  for (auto& p : polygon) p = centre + Eigen::Vector2d(c * p.x() - s * p.y(), s * p.x() + c * p.y());
  return polygon;
}

std::optional<SupportFace> topFace(const std::string& name, const Eigen::Vector3d& size, const Pose& pose,
                                   double tolerance) {
  const Eigen::Matrix3d r = pose.linear();
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d a = r.col(axis);
    const double up = a.z();
    if (std::abs(up) < std::cos(tolerance)) continue;
    SupportFace face;
    face.name = name;
    face.z = pose.translation().z() + 0.5 * size[axis] * std::abs(up);
    face.centre = pose.translation().head<2>();
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    face.half = Eigen::Vector2d(0.5 * size[u], 0.5 * size[v]);
    const Eigen::Vector3d along = r.col(u);
    face.yaw = std::atan2(along.y(), along.x());
    return face;
  }
  return std::nullopt;
}

Resting restingOn(const TriangleMesh& mesh, const Eigen::Vector3d& com, const Pose& pose, const SupportFace& face,
                  double max_gap, double contact_tolerance, double min_margin) {
  Resting r;
  if (mesh.vertices.empty()) {
    r.reason = "the object has no vertices";
    return r;
  }
  double lowest = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector3d> world;
  world.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) {
    world.push_back(pose * v);
    lowest = std::min(lowest, world.back().z());
  }
  r.gap = lowest - face.z;
  char buf[200];
  if (r.gap < -contact_tolerance || r.gap > max_gap) {
    std::snprintf(buf, sizeof buf, "its lowest point is %.1f mm %s the top of %s", std::abs(r.gap) * 1e3,
                  r.gap < 0 ? "into" : "over", face.name.c_str());
    r.reason = buf;
    return r;
  }
  std::vector<Eigen::Vector2d> contacts;
  for (const auto& w : world)
    if (w.z() <= lowest + contact_tolerance) {
      contacts.push_back(w.head<2>());
      r.contacts += face.covers(w.head<2>());
    }
  // What carries it: the polygon of its contacts, cut to the face (a flat side over an edge
  // is carried up to the edge).
  const Eigen::Vector2d centre = (pose * com).head<2>();
  r.margin = depthInside(face.clip(convexHull(std::move(contacts))), centre);
  if (!(r.margin >= min_margin)) {
    if (!std::isfinite(r.margin))
      std::snprintf(buf, sizeof buf, "it touches %s along a line or at a point only", face.name.c_str());
    else
      std::snprintf(
          buf, sizeof buf,
          "its centre of mass is %.1f mm %s the edge of what carries it on %s (at least %.1f mm inside is stable)",
          std::abs(r.margin) * 1e3, r.margin < 0 ? "beyond" : "inside", face.name.c_str(), min_margin * 1e3);
    r.reason = buf;
    return r;
  }
  r.stable = true;
  return r;
}

}  // namespace tangle::geometry
