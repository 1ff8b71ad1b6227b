// The validator's own geometry of each shape primitive: depths, surface samples and meshes
// built here from the parameters, none of the planner's.
#include "tangle/validation/ReplayShapes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tangle::validation {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Segments of a circle of `radius` whose chords stay within `tolerance` of it.
int segmentsFor(double radius, double tolerance, double angle = kTwoPi) {
  const double step = 2.0 * std::acos(std::clamp(1.0 - tolerance / radius, -1.0, 1.0));
  return std::clamp(static_cast<int>(std::ceil(angle / std::max(step, 1e-6))), 8, 4096);
}

void addTriangle(geometry::TriangleMesh& m, int a, int b, int c) {
  m.triangles.push_back({static_cast<unsigned>(a), static_cast<unsigned>(b), static_cast<unsigned>(c)});
}

void addQuad(geometry::TriangleMesh& m, int a, int b, int c, int d) {
  addTriangle(m, a, b, c);
  addTriangle(m, a, c, d);
}

int addVertex(geometry::TriangleMesh& m, const Eigen::Vector3d& v) {
  m.vertices.push_back(v);
  return static_cast<int>(m.vertices.size()) - 1;
}

}  // namespace

// Depth of `p` (in the shape's frame) inside the solid: > 0 inside, <= 0 outside; -infinity
// where this file cannot tell (meshes from files).
double depthInside(const collision::Shape& shape, const Eigen::Vector3d& p) {
  struct Visitor {
    const Eigen::Vector3d& p;
    double operator()(const collision::Box& b) const { return (0.5 * b.size - p.cwiseAbs()).minCoeff(); }
    double operator()(const collision::Sphere& s) const { return s.radius - p.norm(); }
    double operator()(const collision::Cylinder& c) const {
      return std::min(c.radius - p.head<2>().norm(), 0.5 * c.length - std::abs(p.z()));
    }
    double operator()(const collision::Capsule& c) const {
      const double z = std::clamp(p.z(), -0.5 * c.length, 0.5 * c.length);
      return c.radius - (p - Eigen::Vector3d(0, 0, z)).norm();
    }
    double operator()(const collision::Mesh&) const { return -std::numeric_limits<double>::infinity(); }
    double operator()(const collision::SplitRing& s) const {
      // The torus arc: each point belongs to the cross-section in the half-plane at its angle;
      // the missing arc (centred on +x) holds nothing.
      const double angle = std::abs(std::atan2(p.y(), p.x()));
      if (angle < 0.5 * s.params.gap_angle) return -std::numeric_limits<double>::infinity();
      return s.params.minor_radius - std::hypot(p.head<2>().norm() - s.params.major_radius, p.z());
    }
    double operator()(const collision::HoledPlate& h) const {
      const auto& c = h.params;
      double d = std::min(
          {0.5 * c.width - std::abs(p.x()), 0.5 * c.height - std::abs(p.y()), 0.5 * c.thickness - std::abs(p.z())});
      for (const auto& hole : c.holes) d = std::min(d, (p.head<2>() - hole.center).norm() - hole.radius);
      return d;
    }
  };
  return std::visit(Visitor{p}, shape);
}

// Points on a primitive's surface, no farther than `spacing` apart along each face (its frame).
std::vector<Eigen::Vector3d> surfaceSamples(const collision::Shape& shape, double spacing) {
  std::vector<Eigen::Vector3d> out;
  auto steps = [&](double length) { return std::max(1, static_cast<int>(std::ceil(length / spacing))); };
  auto grid = [&](const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const int nu = steps(u.norm()), nv = steps(v.norm());
    for (int i = 0; i <= nu; ++i)
      for (int j = 0; j <= nv; ++j) out.push_back(corner + u * i / nu + v * j / nv);
  };
  if (const auto* b = std::get_if<collision::Box>(&shape)) {
    const Eigen::Vector3d h = 0.5 * b->size;
    for (int axis = 0; axis < 3; ++axis)
      for (const double side : {-1.0, 1.0}) {
        Eigen::Vector3d corner = -h, u = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
        corner[axis] = side * h[axis];
        u[(axis + 1) % 3] = b->size[(axis + 1) % 3];
        v[(axis + 2) % 3] = b->size[(axis + 2) % 3];
        grid(corner, u, v);
      }
  } else if (const auto* c = std::get_if<collision::Sphere>(&shape)) {
    const int n = steps(M_PI * c->radius);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const double polar = M_PI * i / n, azimuth = M_PI * j / n;
        out.push_back(c->radius * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                  std::sin(polar) * std::sin(azimuth), std::cos(polar)));
      }
  } else if (std::holds_alternative<collision::Cylinder>(shape) || std::holds_alternative<collision::Capsule>(shape)) {
    const bool capsule = std::holds_alternative<collision::Capsule>(shape);
    const double r = capsule ? std::get<collision::Capsule>(shape).radius : std::get<collision::Cylinder>(shape).radius;
    const double half =
        0.5 * (capsule ? std::get<collision::Capsule>(shape).length : std::get<collision::Cylinder>(shape).length);
    const int around = steps(kTwoPi * r), along = steps(2 * half), radial = steps(r);
    for (int j = 0; j < around; ++j) {
      const Eigen::Vector2d dir(std::cos(kTwoPi * j / around), std::sin(kTwoPi * j / around));
      for (int i = 0; i <= along; ++i) out.emplace_back(r * dir.x(), r * dir.y(), -half + 2 * half * i / along);
      for (const double end : {-1.0, 1.0})
        for (int k = 0; k <= radial; ++k) {
          if (capsule) {
            const double a = 0.5 * M_PI * k / radial;  // the hemisphere, from the rim to the pole
            out.emplace_back(r * std::cos(a) * dir.x(), r * std::cos(a) * dir.y(), end * (half + r * std::sin(a)));
          } else {
            out.emplace_back(r * k / radial * dir.x(), r * k / radial * dir.y(), end * half);
          }
        }
    }
  }
  return out;
}

geometry::TriangleMesh replayRingMesh(const geometry::RingParams& ring, double tolerance) {
  const double big = ring.major_radius, small = ring.minor_radius;
  const bool closed = ring.gap_angle <= 0.0;
  const double a0 = closed ? 0.0 : 0.5 * ring.gap_angle;
  const double sweep = closed ? kTwoPi : kTwoPi - ring.gap_angle;
  const int around = segmentsFor(small, 0.5 * tolerance);
  const int along = segmentsFor(big + small, 0.5 * tolerance, sweep);
  const int sections = closed ? along : along + 1;
  geometry::TriangleMesh m;
  for (int i = 0; i < sections; ++i) {
    const double phi = a0 + sweep * i / along;
    for (int j = 0; j < around; ++j) {
      const double theta = kTwoPi * j / around;
      const double rho = big + small * std::cos(theta);
      addVertex(m, {rho * std::cos(phi), rho * std::sin(phi), small * std::sin(theta)});
    }
  }
  for (int i = 0; i < along; ++i) {
    const int s0 = i * around, s1 = ((i + 1) % sections) * around;
    for (int j = 0; j < around; ++j) addQuad(m, s0 + j, s1 + j, s1 + (j + 1) % around, s0 + (j + 1) % around);
  }
  if (!closed) {
    for (const int i : {0, along}) {
      const double phi = a0 + sweep * i / along;
      const int centre = addVertex(m, {big * std::cos(phi), big * std::sin(phi), 0.0});
      for (int j = 0; j < around; ++j) addTriangle(m, centre, i * around + j, i * around + (j + 1) % around);
    }
  }
  return m;
}

geometry::TriangleMesh replayPlateMesh(const geometry::CardParams& card, double tolerance) {
  const double w = 0.5 * card.width, h = 0.5 * card.height, t = 0.5 * card.thickness;
  // The holes as polygons inscribed in their circles.
  std::vector<std::vector<Eigen::Vector2d>> holes;
  std::vector<double> xs{-w, w};
  for (const auto& hole : card.holes) {
    if (std::abs(hole.center.x()) + hole.radius >= w || std::abs(hole.center.y()) + hole.radius >= h)
      throw std::invalid_argument("the validator meshes holes inside the plate only");
    const int n = segmentsFor(hole.radius, tolerance);
    auto& poly = holes.emplace_back();
    for (int k = 0; k < n; ++k) {
      poly.push_back(hole.center + hole.radius * Eigen::Vector2d(std::cos(kTwoPi * k / n), std::sin(kTwoPi * k / n)));
      xs.push_back(poly.back().x());
    }
  }
  for (std::size_t a = 0; a < card.holes.size(); ++a)
    for (std::size_t b = a + 1; b < card.holes.size(); ++b)
      if ((card.holes[a].center - card.holes[b].center).norm() <= card.holes[a].radius + card.holes[b].radius)
        throw std::invalid_argument("the validator meshes holes that do not overlap only");
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return b - a < 1e-12; }), xs.end());

  // A convex polygon's extent in y on the vertical line at x (empty: lo > hi).
  auto spanAt = [](const std::vector<Eigen::Vector2d>& poly, double x) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Eigen::Vector2d& a = poly[k];
      const Eigen::Vector2d& b = poly[(k + 1) % poly.size()];
      if (x < std::min(a.x(), b.x()) || x > std::max(a.x(), b.x())) continue;
      const double u = a.x() == b.x() ? 0.0 : (x - a.x()) / (b.x() - a.x());
      for (const double y : {a.y() + u * (b.y() - a.y()), a.x() == b.x() ? b.y() : a.y() + u * (b.y() - a.y())}) {
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
    }
    return std::pair{lo, hi};
  };

  geometry::TriangleMesh m;
  // Both faces, as trapezoids between consecutive breakpoints in x: within such a slab every
  // hole's edges are straight, so the material between the holes is bounded by lines.
  for (std::size_t s = 0; s + 1 < xs.size(); ++s) {
    const double x0 = xs[s], x1 = xs[s + 1], xm = 0.5 * (x0 + x1);
    struct Cut {
      double lo0, hi0, lo1, hi1, mid;
    };
    std::vector<Cut> cuts;
    for (const auto& poly : holes) {
      const auto [mlo, mhi] = spanAt(poly, xm);
      if (!(mlo < mhi)) continue;
      const auto [lo0, hi0] = spanAt(poly, x0);
      const auto [lo1, hi1] = spanAt(poly, x1);
      cuts.push_back({lo0, hi0, lo1, hi1, mlo});
    }
    std::sort(cuts.begin(), cuts.end(), [](const Cut& a, const Cut& b) { return a.mid < b.mid; });
    double below0 = -h, below1 = -h;
    auto trapezoid = [&](double bottom0, double bottom1, double top0, double top1) {
      for (const double z : {-t, t}) {
        const int a = addVertex(m, {x0, bottom0, z}), b = addVertex(m, {x1, bottom1, z});
        const int c = addVertex(m, {x1, top1, z}), d = addVertex(m, {x0, top0, z});
        addQuad(m, a, b, c, d);
      }
    };
    for (const auto& c : cuts) {
      trapezoid(below0, below1, c.lo0, c.lo1);
      below0 = c.hi0;
      below1 = c.hi1;
    }
    trapezoid(below0, below1, h, h);
  }
  // The hole walls and the outer sides.
  auto wall = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int p = addVertex(m, {a.x(), a.y(), -t}), q = addVertex(m, {b.x(), b.y(), -t});
    const int r = addVertex(m, {b.x(), b.y(), t}), u = addVertex(m, {a.x(), a.y(), t});
    addQuad(m, p, q, r, u);
  };
  for (const auto& poly : holes)
    for (std::size_t k = 0; k < poly.size(); ++k) wall(poly[k], poly[(k + 1) % poly.size()]);
  const std::vector<Eigen::Vector2d> outline{{-w, -h}, {w, -h}, {w, h}, {-w, h}};
  for (std::size_t k = 0; k < 4; ++k) wall(outline[k], outline[(k + 1) % 4]);
  return m;
}

std::shared_ptr<const geometry::TriangleMesh> replayMesh(const collision::Shape& shape, double tolerance) {
  if (const auto* ring = std::get_if<collision::SplitRing>(&shape))
    return std::make_shared<const geometry::TriangleMesh>(replayRingMesh(ring->params, tolerance));
  if (const auto* plate = std::get_if<collision::HoledPlate>(&shape))
    return std::make_shared<const geometry::TriangleMesh>(replayPlateMesh(plate->params, tolerance));
  if (const auto* mesh = std::get_if<collision::Mesh>(&shape)) return mesh->mesh;  // the user's own, as loaded
  return nullptr;
}

}  // namespace tangle::validation
