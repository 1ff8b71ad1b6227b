#include "tangle/geometry/ProceduralMeshes.h"

#include <algorithm>
#include <cmath>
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
  // Upper bounds keep a typo (1e8) from allocating gigabytes: 4096 x 256 is a million triangles.
  require(p.major_segments >= 8 && p.major_segments <= 4096, "ring major_segments must lie in [8, 4096]");
  require(p.minor_segments >= 3 && p.minor_segments <= 256, "ring minor_segments must lie in [3, 256]");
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

void validate(const CardParams& p) {
  require(std::isfinite(p.width) && p.width > 0, "card width must be positive");
  require(std::isfinite(p.height) && p.height > 0, "card height must be positive");
  require(std::isfinite(p.thickness) && p.thickness > 0, "card thickness must be positive");
  require(p.boundary_segments >= 2 && p.boundary_segments <= 4096, "card boundary_segments must lie in [2, 4096]");
  std::vector<CardHole> holes = p.holes;
  std::sort(holes.begin(), holes.end(), [](const auto& a, const auto& b) { return a.center.x() < b.center.x(); });
  for (std::size_t k = 0; k < holes.size(); ++k) {
    const auto& h = holes[k];
    require(std::isfinite(h.radius) && h.radius > 0, "card hole radius must be positive");
    // Each hole owns a cell bounded by the card and the midlines to its neighbours.
    const double x0 = k == 0 ? -p.width / 2 : (holes[k - 1].center.x() + h.center.x()) / 2;
    const double x1 = k + 1 == holes.size() ? p.width / 2 : (holes[k + 1].center.x() + h.center.x()) / 2;
    require(h.center.x() - h.radius > x0 && h.center.x() + h.radius < x1 && h.center.y() - h.radius > -p.height / 2 &&
                h.center.y() + h.radius < p.height / 2,
            "card hole " + std::to_string(k) + " does not fit inside the card and apart from its neighbours");
  }
}

TriangleMesh makeBox(const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = size / 2;
  auto v = [&](int i) {
    return Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  };
  // Faces as outward-wound quads of corner indices.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  TriangleMesh mesh;
  for (const auto& q : quads) {
    mesh.addTriangle(v(q[0]), v(q[1]), v(q[2]));
    mesh.addTriangle(v(q[0]), v(q[2]), v(q[3]));
  }
  weldVertices(mesh);
  return mesh;
}

namespace {

// A surface of revolution about z from a profile (rho, z) running from the bottom pole
// (rho = 0) to the top one: poles are single vertices, so the mesh is closed.
TriangleMesh lathe(const std::vector<Eigen::Vector2d>& profile, int segments) {
  if (segments < 3 || profile.size() < 3) throw std::invalid_argument("lathe: too few segments");
  TriangleMesh mesh;
  auto at = [&](std::size_t i, int k) {
    const double phi = 2 * std::numbers::pi * k / segments;
    return Eigen::Vector3d(profile[i].x() * std::cos(phi), profile[i].x() * std::sin(phi), profile[i].y());
  };
  for (std::size_t i = 0; i + 1 < profile.size(); ++i)
    for (int k = 0; k < segments; ++k) {
      const Eigen::Vector3d a = at(i, k), b = at(i, k + 1), c = at(i + 1, k + 1), d = at(i + 1, k);
      if (profile[i].x() > 0) mesh.addTriangle(a, b, c);
      if (profile[i + 1].x() > 0) mesh.addTriangle(a, c, d);
    }
  weldVertices(mesh);
  return mesh;
}

void requirePositive(double value, const char* what) {
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(what) + " must be positive and finite");
}

}  // namespace

TriangleMesh makeCylinder(double radius, double length, int segments) {
  requirePositive(radius, "cylinder radius");
  requirePositive(length, "cylinder length");
  return lathe({{0, -length / 2}, {radius, -length / 2}, {radius, length / 2}, {0, length / 2}}, segments);
}

TriangleMesh makeSphere(double radius, int segments) { return makeCapsule(radius, 0.0, segments); }

TriangleMesh makeCapsule(double radius, double length, int segments) {
  requirePositive(radius, "radius");
  if (!(length >= 0) || !std::isfinite(length))
    throw std::invalid_argument("capsule length must be finite and not negative");
  const int rings = std::max(2, segments / 4);  // per hemisphere
  std::vector<Eigen::Vector2d> profile;
  for (int i = 0; i <= rings; ++i) {
    const double t = -std::numbers::pi / 2 + (std::numbers::pi / 2) * i / rings;
    profile.emplace_back(i == 0 ? 0.0 : radius * std::cos(t), -length / 2 + radius * std::sin(t));
  }
  for (int i = length > 0 ? 0 : 1; i <= rings; ++i) {
    const double t = (std::numbers::pi / 2) * i / rings;
    profile.emplace_back(i == rings ? 0.0 : radius * std::cos(t), length / 2 + radius * std::sin(t));
  }
  return lathe(profile, segments);
}

TriangleMesh makeCard(const CardParams& p) {
  validate(p);
  if (p.holes.empty()) return makeBox({p.width, p.height, p.thickness});
  std::vector<CardHole> holes = p.holes;
  std::sort(holes.begin(), holes.end(), [](const auto& a, const auto& b) { return a.center.x() < b.center.x(); });

  const double y0 = -p.height / 2, y1 = p.height / 2;
  const double zt = p.thickness / 2, zb = -p.thickness / 2;
  const int k = p.boundary_segments;
  // Points on a segment are always computed from its low end so that neighbouring cells
  // produce bit-identical vertices on their shared side.
  auto lerp = [](double a, double b, int i, int steps) { return a + (b - a) * i / steps; };

  TriangleMesh mesh;
  for (std::size_t c = 0; c < holes.size(); ++c) {
    const CardHole& hole = holes[c];
    const double x0 = c == 0 ? -p.width / 2 : (holes[c - 1].center.x() + hole.center.x()) / 2;
    const double x1 = c + 1 == holes.size() ? p.width / 2 : (holes[c + 1].center.x() + hole.center.x()) / 2;
    const bool left_outer = c == 0, right_outer = c + 1 == holes.size();

    // Counter-clockwise boundary of the cell, seen from +z; `outer` marks sides on the
    // card's rim (they get a wall), inner sides are shared with the neighbouring cell.
    std::vector<Eigen::Vector2d> boundary;
    std::vector<bool> outer;  // outer[i]: the side from boundary[i] to boundary[i+1]
    for (int i = 0; i < k; ++i) {
      boundary.emplace_back(lerp(x0, x1, i, k), y0);
      outer.push_back(true);
    }
    for (int i = 0; i < k; ++i) {
      boundary.emplace_back(x1, lerp(y0, y1, i, k));
      outer.push_back(right_outer);
    }
    for (int i = k; i > 0; --i) {
      boundary.emplace_back(lerp(x0, x1, i, k), y1);
      outer.push_back(true);
    }
    for (int i = k; i > 0; --i) {
      boundary.emplace_back(x0, lerp(y0, y1, i, k));
      outer.push_back(left_outer);
    }

    const std::size_t count = boundary.size();
    std::vector<Eigen::Vector2d> rim(count);
    for (std::size_t i = 0; i < count; ++i)
      rim[i] = hole.center + hole.radius * (boundary[i] - hole.center).normalized();

    auto at = [](const Eigen::Vector2d& q, double z) { return Eigen::Vector3d(q.x(), q.y(), z); };
    for (std::size_t i = 0; i < count; ++i) {
      const std::size_t j = (i + 1) % count;
      // Top (+z) and bottom (-z) faces between the cell boundary and the hole.
      mesh.addTriangle(at(boundary[i], zt), at(boundary[j], zt), at(rim[j], zt));
      mesh.addTriangle(at(boundary[i], zt), at(rim[j], zt), at(rim[i], zt));
      mesh.addTriangle(at(boundary[i], zb), at(rim[j], zb), at(boundary[j], zb));
      mesh.addTriangle(at(boundary[i], zb), at(rim[i], zb), at(rim[j], zb));
      // The hole's wall faces the hole's axis.
      mesh.addTriangle(at(rim[i], zb), at(rim[i], zt), at(rim[j], zt));
      mesh.addTriangle(at(rim[i], zb), at(rim[j], zt), at(rim[j], zb));
      if (outer[i]) {  // the card's rim faces away from the cell
        mesh.addTriangle(at(boundary[i], zb), at(boundary[j], zb), at(boundary[j], zt));
        mesh.addTriangle(at(boundary[i], zb), at(boundary[j], zt), at(boundary[i], zt));
      }
    }
  }
  weldVertices(mesh);
  return mesh;
}

}  // namespace tangle::geometry
