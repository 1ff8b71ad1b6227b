#include "tangle/geometry/ProceduralMeshes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tangle::geometry {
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
  const int bands = std::max(2, segments / 4);  // per hemisphere
  std::vector<Eigen::Vector2d> profile;
  for (int i = 0; i <= bands; ++i) {
    const double t = -std::numbers::pi / 2 + (std::numbers::pi / 2) * i / bands;
    profile.emplace_back(i == 0 ? 0.0 : radius * std::cos(t), -length / 2 + radius * std::sin(t));
  }
  for (int i = length > 0 ? 0 : 1; i <= bands; ++i) {
    const double t = (std::numbers::pi / 2) * i / bands;
    profile.emplace_back(i == bands ? 0.0 : radius * std::cos(t), length / 2 + radius * std::sin(t));
  }
  return lathe(profile, segments);
}

}  // namespace tangle::geometry
