#include "tangle/geometry/TriangleMesh.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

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
