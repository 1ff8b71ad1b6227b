#include "tangle/geometry/HoledPlate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tangle/geometry/ProceduralMeshes.h"

namespace tangle::geometry {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

void validate(const CardParams& p) {
  require(std::isfinite(p.width) && p.width > 0, "card width must be positive");
  require(std::isfinite(p.height) && p.height > 0, "card height must be positive");
  require(std::isfinite(p.thickness) && p.thickness > 0, "card thickness must be positive");
  require(p.boundary_segments >= 2 && p.boundary_segments <= 1024, "card boundary_segments must lie in [2, 1024]");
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

double signedDistance(const CardParams& plate, const Eigen::Vector3d& p) noexcept {
  // 2D: the rectangle minus its holes; exact because holes neither touch the rim nor each other.
  const double qx = std::abs(p.x()) - plate.width / 2, qy = std::abs(p.y()) - plate.height / 2;
  const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0);
  double d2 = std::sqrt(ox * ox + oy * oy) + std::min(std::max(qx, qy), 0.0);
  for (const auto& hole : plate.holes) {
    const double hx = p.x() - hole.center.x(), hy = p.y() - hole.center.y();
    d2 = std::max(d2, hole.radius - std::sqrt(hx * hx + hy * hy));
  }
  // Extrusion along z by the thickness: exact from the exact 2D distance.
  const double dz = std::abs(p.z()) - plate.thickness / 2;
  const double ex = std::max(d2, 0.0), ez = std::max(dz, 0.0);
  return std::min(std::max(d2, dz), 0.0) + std::sqrt(ex * ex + ez * ez);
}

CardParams grown(const CardParams& plate, double pad) {
  CardParams out = plate;
  out.width += 2 * pad;
  out.height += 2 * pad;
  out.thickness += 2 * pad;
  for (auto& hole : out.holes) hole.radius -= pad;
  return out;
}

}  // namespace tangle::geometry
