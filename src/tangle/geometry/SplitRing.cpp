#include "tangle/geometry/SplitRing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tangle::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

void validate(const RingParams& p) {
  require(std::isfinite(p.major_radius) && p.major_radius > 0, "ring major_radius must be positive");
  require(std::isfinite(p.minor_radius) && p.minor_radius > 0, "ring minor_radius must be positive");
  require(p.minor_radius < p.major_radius, "ring minor_radius must be smaller than major_radius");
  require(std::isfinite(p.gap_angle) && p.gap_angle >= 0 && p.gap_angle < 2 * kPi - 1e-6,
          "ring gap_angle must lie in [0, 2 pi)");
  // Upper bounds keep a typo (1e8) from allocating gigabytes: the validator replays the ring
  // refined 4 x 4, so 32,768 quads are a million triangles there.
  require(p.major_segments >= 8 && p.major_segments <= 1024, "ring major_segments must lie in [8, 1024]");
  require(p.minor_segments >= 3 && p.minor_segments <= 128, "ring minor_segments must lie in [3, 128]");
  require(p.major_segments * p.minor_segments <= 32768,
          "ring major_segments x minor_segments must be at most 32768 (e.g. 512 x 64)");
}

TriangleMesh makeRing(const RingParams& p, bool enclosing) {
  validate(p);
  const bool closed = p.gap_angle <= 0.0;
  const double arc = 2 * kPi - p.gap_angle;
  const double phi0 = p.gap_angle / 2;
  const int n = std::max(2, static_cast<int>(std::ceil(p.major_segments * arc / (2 * kPi))));
  const int m = p.minor_segments;
  const int sections = closed ? n : n + 1;
  // Enclosing: between two sections a facet cuts the bend by up to R(1 - cos(d/2)) (d the
  // sections' angle apart) and shrinks by cos(d/2); around the wire a facet lies cos(pi/m)
  // inside its vertices' circle. The wire's radius at the vertices makes up for both.
  const double c = std::cos(arc / n / 2);
  const double wire =
      enclosing ? (p.minor_radius + p.major_radius * (1 - c)) / (c * std::cos(kPi / m)) : p.minor_radius;

  auto point = [&](int i, int j) {
    const double phi = closed ? 2 * kPi * (i % n) / n : phi0 + arc * i / n;
    const double psi = 2 * kPi * (j % m) / m;
    const Eigen::Vector3d er(std::cos(phi), std::sin(phi), 0.0);
    return Eigen::Vector3d(p.major_radius * er +
                           wire * (std::cos(psi) * er + std::sin(psi) * Eigen::Vector3d::UnitZ()));
  };
  auto centre = [&](int i) {
    const double phi = phi0 + arc * i / n;
    return Eigen::Vector3d(p.major_radius * std::cos(phi), p.major_radius * std::sin(phi), 0.0);
  };

  TriangleMesh mesh;
  // d/dphi x d/dpsi points outward, so (i,j) -> (i+1,j) -> (i+1,j+1) is outward-wound.
  for (int i = 0; i < sections - 1 + (closed ? 1 : 0); ++i) {
    for (int j = 0; j < m; ++j) {
      mesh.addTriangle(point(i, j), point(i + 1, j), point(i + 1, j + 1));
      mesh.addTriangle(point(i, j), point(i + 1, j + 1), point(i, j + 1));
    }
  }
  if (!closed) {
    for (int j = 0; j < m; ++j) {
      mesh.addTriangle(centre(0), point(0, j), point(0, j + 1));  // faces -e_phi
      mesh.addTriangle(centre(n), point(n, j + 1), point(n, j));  // faces +e_phi
    }
  }
  weldVertices(mesh);
  return mesh;
}

// Exact: each point's cross-section in the half-plane at its angle; in the missing arc, the
// nearer of the flat end caps.
double signedDistance(const RingParams& g, const Eigen::Vector3d& p) noexcept {
  const double half = 0.5 * g.gap_angle;
  const double tube = torusDistance(g, p);
  if (half <= 0.0) return tube;
  double cap_plane = std::numeric_limits<double>::infinity(), cap = cap_plane;
  for (const double a : {half, -half}) {
    const Eigen::Vector3d along(std::cos(a), std::sin(a), 0.0), normal(-std::sin(a), std::cos(a), 0.0);
    const double h = p.dot(normal), radial = std::hypot(p.dot(along) - g.major_radius, p.z());
    // A cap is a half-plane on its own side of the axis: the plane's other half, across the
    // ring, bounds nothing.
    if (p.dot(along) > 0.0) cap_plane = std::min(cap_plane, std::abs(h));
    cap = std::min(cap, radial <= g.minor_radius ? std::abs(h) : std::hypot(h, radial - g.minor_radius));
  }
  if (std::abs(std::atan2(p.y(), p.x())) < half) return cap;  // in the missing arc: outside
  return tube < 0.0 ? std::max(tube, -cap_plane) : tube;
}

double torusDistance(const RingParams& ring, const Eigen::Vector3d& p) noexcept {
  return std::hypot(std::hypot(p.x(), p.y()) - ring.major_radius, p.z()) - ring.minor_radius;
}

RingParams grown(const RingParams& ring, double pad) {
  RingParams out = ring;
  out.gap_angle = std::max(0.0, ring.gap_angle - 2 * pad / (ring.major_radius - ring.minor_radius));
  out.minor_radius += pad;
  return out;
}

RingParams refined(const RingParams& ring, int factor) {
  RingParams out = ring;
  out.major_segments *= factor;
  out.minor_segments *= factor;
  return out;
}

}  // namespace tangle::geometry
