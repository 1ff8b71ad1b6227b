#include "tangle/geometry/MeshDistance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tangle::geometry {
namespace {

constexpr std::uint32_t kLeafSize = 4;

// Which feature of a triangle is closest: a vertex (0..2), an edge (3 + e, edge e from vertex
// e to e + 1), or the face (6).
struct Closest {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int feature = 6;
};

// Closest point on triangle abc to p, with its feature (Ericson, Real-Time Collision
// Detection, 5.1.5).
Closest closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + d1 / (d1 - d3) * ab, 3};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + d2 / (d2 - d6) * ac, 5};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return {b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b), 4};
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), 6};
}

std::uint64_t edgeKey(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
}

}  // namespace

MeshDistance::MeshDistance(const TriangleMesh& mesh) : vertices_(mesh.vertices), triangles_(mesh.triangles) {
  if (const auto check = checkMesh(mesh); !check.closed || !check.consistent)
    throw std::invalid_argument("MeshDistance needs a closed, consistently wound mesh: " + check.reason);
  const std::size_t n = triangles_.size();
  face_normal_.resize(n);
  centroid_.resize(n);
  edge_normal_.resize(n);
  vertex_normal_.assign(vertices_.size(), Eigen::Vector3d::Zero());
  std::unordered_map<std::uint64_t, Eigen::Vector3d> edge_sum;
  edge_sum.reserve(n * 2);
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = triangles_[t];
    const Eigen::Vector3d& a = vertices_[tri[0]];
    const Eigen::Vector3d& b = vertices_[tri[1]];
    const Eigen::Vector3d& c = vertices_[tri[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    face_normal_[t] = cross.norm() > 0 ? Eigen::Vector3d(cross.normalized()) : Eigen::Vector3d::Zero();
    centroid_[t] = (a + b + c) / 3.0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = vertices_[tri[k]];
      const Eigen::Vector3d e1 = vertices_[tri[(k + 1) % 3]] - v, e2 = vertices_[tri[(k + 2) % 3]] - v;
      const double len = e1.norm() * e2.norm();
      const double angle = len > 0 ? std::acos(std::clamp(e1.dot(e2) / len, -1.0, 1.0)) : 0.0;
      vertex_normal_[tri[k]] += angle * face_normal_[t];
      // Eigen leaves a default-made vector unset: each edge's sum starts at zero explicitly.
      edge_sum.try_emplace(edgeKey(tri[k], tri[(k + 1) % 3]), Eigen::Vector3d::Zero()).first->second += face_normal_[t];
    }
  }
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) edge_normal_[t][k] = edge_sum.at(edgeKey(triangles_[t][k], triangles_[t][(k + 1) % 3]));
  order_.resize(n);
  for (std::uint32_t t = 0; t < n; ++t) order_[t] = t;
  nodes_.reserve(2 * n / kLeafSize + 2);
  build(0, static_cast<std::uint32_t>(n), 0);
}

std::uint32_t MeshDistance::build(std::uint32_t first, std::uint32_t count, int depth) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  for (std::uint32_t i = first; i < first + count; ++i)
    for (auto v : triangles_[order_[i]]) box.extend(vertices_[v]);
  nodes_[index].box = box;
  if (count <= kLeafSize || depth > 60) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const std::uint32_t half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](std::uint32_t a, std::uint32_t b) { return centroid_[a][axis] < centroid_[b][axis]; });
  const std::uint32_t left = build(first, half, depth + 1);
  const std::uint32_t right = build(first + half, count - half, depth + 1);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

double MeshDistance::signedDistance(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  Closest found;
  std::uint32_t found_triangle = 0;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.box.squaredExteriorDistance(p) >= best) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const auto& tri = triangles_[order_[i]];
        const Closest c = closestOnTriangle(p, vertices_[tri[0]], vertices_[tri[1]], vertices_[tri[2]]);
        const double d2 = (c.point - p).squaredNorm();
        if (d2 < best) {
          best = d2;
          found = c;
          found_triangle = order_[i];
        }
      }
      continue;
    }
    // The nearer child last, so that it is searched first.
    const double dl = nodes_[node.left].box.squaredExteriorDistance(p);
    const double dr = nodes_[node.right].box.squaredExteriorDistance(p);
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  const Eigen::Vector3d* normal = &face_normal_[found_triangle];
  if (found.feature < 3)
    normal = &vertex_normal_[triangles_[found_triangle][static_cast<std::size_t>(found.feature)]];
  else if (found.feature < 6)
    normal = &edge_normal_[found_triangle][static_cast<std::size_t>(found.feature - 3)];
  const double d = std::sqrt(best);
  return (p - found.point).dot(*normal) < 0 ? -d : d;
}

std::shared_ptr<const MeshDistance> MeshDistance::of(const TriangleMesh& mesh) {
  struct Maybe {
    std::shared_ptr<const MeshDistance> distance;
  };
  const auto made = mesh.derived.get<Maybe>([&] {
    auto m = std::make_shared<Maybe>();
    // Wound inward (a robot's mesh is used as found) the pseudonormals would point in.
    if (const auto check = checkMesh(mesh); check.closed && check.consistent && signedVolume(mesh) > 0)
      m->distance = std::make_shared<const MeshDistance>(mesh);
    return std::shared_ptr<const Maybe>(std::move(m));
  });
  return made->distance;
}

}  // namespace tangle::geometry
