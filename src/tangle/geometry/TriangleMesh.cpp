#include "tangle/geometry/TriangleMesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "tangle/geometry/MeshDistance.h"

namespace tangle::geometry {

void TriangleMesh::addTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.push_back({base, base + 1, base + 2});
}

void weldVertices(TriangleMesh& mesh, double tolerance) {
  // Quantise onto a grid of the tolerance; procedural meshes produce bit-identical
  // duplicates, so the grid never splits a true duplicate pair in practice.
  std::map<std::tuple<long long, long long, long long>, std::uint32_t> index;
  std::vector<Eigen::Vector3d> welded;
  std::vector<std::uint32_t> remap(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    const auto key = std::make_tuple(std::llround(v.x() / tolerance), std::llround(v.y() / tolerance),
                                     std::llround(v.z() / tolerance));
    auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(welded.size()));
    if (inserted) welded.push_back(v);
    remap[i] = it->second;
  }
  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::array<std::uint32_t, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) triangles.push_back(r);
  }
  mesh.vertices = std::move(welded);
  mesh.triangles = std::move(triangles);
}

MeshCheck checkMesh(const TriangleMesh& mesh) {
  MeshCheck result;
  if (mesh.triangles.empty()) {
    result.reason = "mesh has no triangles";
    return result;
  }
  // Count each directed edge; a closed, consistently wound mesh has every directed edge
  // exactly once and its reverse exactly once.
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(mesh.triangles.size() * 3);
  auto key = [](std::uint32_t a, std::uint32_t b) { return (std::uint64_t{a} << 32) | b; };
  for (const auto& t : mesh.triangles)
    for (int e = 0; e < 3; ++e) ++directed[key(t[e], t[(e + 1) % 3])];

  result.closed = true;
  result.consistent = true;
  for (const auto& [k, count] : directed) {
    const auto a = static_cast<std::uint32_t>(k >> 32);
    const auto b = static_cast<std::uint32_t>(k & 0xffffffffu);
    const auto reverse = directed.find(key(b, a));
    const int back = reverse == directed.end() ? 0 : reverse->second;
    if (count + back != 2) {
      result.closed = false;
      std::ostringstream why;
      why << "edge (" << a << ", " << b << ") is used by " << count + back << " triangles";
      result.reason = why.str();
      return result;
    }
    if (count != 1) {
      result.consistent = false;
      std::ostringstream why;
      why << "edge (" << a << ", " << b << ") is traversed twice in the same direction";
      result.reason = why.str();
    }
  }
  return result;
}

std::string MeshOrientation::summary() const {
  if (turned == 0) return "";
  std::ostringstream s;
  s << "wound inconsistently or inward: " << turned << " triangle" << (turned == 1 ? "" : "s")
    << " turned to face outward";
  if (open) s << " (the mesh is open: a piece without a closed surface keeps its first triangle's side)";
  return s.str();
}

MeshOrientation orientMesh(TriangleMesh& mesh) {
  MeshOrientation out;
  // The triangles on each undirected edge; an edge shared by exactly two joins them.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> on_edge;
  on_edge.reserve(mesh.triangles.size() * 3);
  auto undirected = [](std::uint32_t a, std::uint32_t b) {
    return (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
  };
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t)
    for (int e = 0; e < 3; ++e) on_edge[undirected(mesh.triangles[t][e], mesh.triangles[t][(e + 1) % 3])].push_back(t);
  auto hasDirected = [&](std::uint32_t t, std::uint32_t a, std::uint32_t b) {
    const auto& tri = mesh.triangles[t];
    for (int e = 0; e < 3; ++e)
      if (tri[e] == a && tri[(e + 1) % 3] == b) return true;
    return false;
  };
  std::vector<int> piece(mesh.triangles.size(), -1);
  std::vector<bool> flip(mesh.triangles.size(), false);
  auto wound = [&](std::uint32_t t) {  // triangle t as the walk winds it
    auto tri = mesh.triangles[t];
    if (flip[t]) std::swap(tri[1], tri[2]);
    return tri;
  };
  std::vector<bool> piece_closed;
  for (std::uint32_t seed = 0; seed < mesh.triangles.size(); ++seed) {
    if (piece[seed] >= 0) continue;
    const int id = static_cast<int>(out.components++);
    bool closed = true;
    std::vector<std::uint32_t> stack{seed};
    piece[seed] = id;
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      const auto tri = wound(t);
      for (int e = 0; e < 3; ++e) {
        const std::uint32_t a = tri[e], b = tri[(e + 1) % 3];
        const auto& shared = on_edge[undirected(a, b)];
        if (shared.size() != 2) {
          closed = false;
          continue;
        }
        const std::uint32_t n = shared[0] == t ? shared[1] : shared[0];
        // Consistent: the neighbour runs the edge the other way, b to a.
        const bool needs_flip = hasDirected(n, a, b);
        if (piece[n] < 0) {
          piece[n] = id;
          flip[n] = needs_flip;
          stack.push_back(n);
        }
      }
    }
    piece_closed.push_back(closed);
    out.open = out.open || !closed;
  }
  // A closed piece faces outward: its volume, wound as found, is positive.
  std::vector<double> six_v(out.components, 0.0);
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto tri = wound(t);
    six_v[static_cast<std::size_t>(piece[t])] +=
        mesh.vertices[tri[0]].dot(mesh.vertices[tri[1]].cross(mesh.vertices[tri[2]]));
  }
  for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto p = static_cast<std::size_t>(piece[t]);
    const bool turn = flip[t] != (piece_closed[p] && six_v[p] < 0);
    if (!turn) continue;
    std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    ++out.turned;
  }
  return out;
}

double signedVolume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) six_v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return six_v / 6.0;
}

double boundingRadius(const TriangleMesh& mesh) {
  double r2 = 0.0;
  for (const auto& v : mesh.vertices) r2 = std::max(r2, v.squaredNorm());
  return std::sqrt(r2);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds(const TriangleMesh& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

}  // namespace tangle::geometry

namespace tangle::geometry {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

// Whether the ray p + t d (t > 0) crosses triangle abc (Moeller-Trumbore).
bool rayCrosses(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-15) return false;
  const Eigen::Vector3d s = p - a;
  const double u = s.dot(h) / det;
  if (u < 0 || u > 1) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return false;
  return e2.dot(q) / det > 0;
}

}  // namespace

double signedDistance(const TriangleMesh& mesh, const Eigen::Vector3d& point) {
  if (const auto fast = MeshDistance::of(mesh)) return fast->signedDistance(point);
  return signedDistanceByParity(mesh, point);
}

double signedDistanceByParity(const TriangleMesh& mesh, const Eigen::Vector3d& point) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t crossings = 0;
  // A direction no mesh of ours is aligned with, so the ray meets edges and vertices only by chance.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.6217, 0.5298).normalized();
  for (const auto& t : mesh.triangles) {
    const auto& a = mesh.vertices[t[0]];
    const auto& b = mesh.vertices[t[1]];
    const auto& c = mesh.vertices[t[2]];
    best = std::min(best, (closestOnTriangle(point, a, b, c) - point).norm());
    crossings += rayCrosses(point, dir, a, b, c);
  }
  return crossings % 2 == 1 ? -best : best;
}

}  // namespace tangle::geometry
