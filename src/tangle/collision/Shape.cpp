// The collision shapes' own functions: one visitor per question, every primitive answering.
#include "tangle/collision/Shape.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "tangle/geometry/MeshSampling.h"
#include "tangle/geometry/ProceduralMeshes.h"

namespace tangle::collision {

double boundingRadius(const Shape& shape) {
  struct Visitor {
    double operator()(const Box& s) const { return 0.5 * s.size.norm(); }
    double operator()(const Sphere& s) const { return s.radius; }
    double operator()(const Cylinder& s) const { return std::hypot(s.radius, 0.5 * s.length); }
    double operator()(const Capsule& s) const { return s.radius + 0.5 * s.length; }
    double operator()(const Mesh& s) const { return s.mesh ? geometry::boundingRadius(*s.mesh) : 0.0; }
    double operator()(const SplitRing& s) const { return s.params.major_radius + s.params.minor_radius; }
    double operator()(const HoledPlate& s) const { return geometry::boundingRadius(*s.mesh); }
  };
  return std::visit(Visitor{}, shape);
}

const char* kindName(const Shape& shape) {
  static constexpr const char* names[] = {"box", "sphere", "cylinder", "capsule", "mesh", "ring", "card"};
  static_assert(std::size(names) == std::variant_size_v<Shape>);
  return names[shape.index()];
}

double signedDistance(const Shape& shape, const Eigen::Vector3d& p) {
  struct Visitor {
    const Eigen::Vector3d& p;
    double operator()(const Box& b) const {
      const Eigen::Vector3d q = p.cwiseAbs() - b.size / 2;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    double operator()(const Sphere& s) const { return p.norm() - s.radius; }
    double operator()(const Cylinder& c) const {
      const Eigen::Vector2d d(Eigen::Vector2d(p.x(), p.y()).norm() - c.radius, std::abs(p.z()) - c.length / 2);
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    double operator()(const Capsule& c) const {
      const double z = std::clamp(p.z(), -c.length / 2, c.length / 2);
      return (p - Eigen::Vector3d(0, 0, z)).norm() - c.radius;
    }
    double operator()(const Mesh& m) const { return geometry::signedDistance(*m.mesh, p); }
    double operator()(const SplitRing& s) const { return geometry::signedDistance(s.params, p); }
    double operator()(const HoledPlate& s) const { return geometry::signedDistance(*s.mesh, p); }
  };
  return std::visit(Visitor{p}, shape);
}

SplitRing makeSplitRing(const geometry::RingParams& params) {
  // The enclosing mesh: a check against it never misses a touch of the true shape (exact
  // tests use the parameters, not the mesh).
  return {params, std::make_shared<const geometry::TriangleMesh>(geometry::makeRing(params, true))};
}

HoledPlate makeHoledPlate(const geometry::CardParams& params) {
  return {params, std::make_shared<const geometry::TriangleMesh>(geometry::makeCard(params))};
}

std::shared_ptr<const geometry::TriangleMesh> surfaceMesh(const Shape& shape) {
  struct Visitor {
    using Ptr = std::shared_ptr<const geometry::TriangleMesh>;
    static Ptr own(geometry::TriangleMesh mesh) {
      return std::make_shared<const geometry::TriangleMesh>(std::move(mesh));
    }
    Ptr operator()(const Box& s) const { return own(geometry::makeBox(s.size)); }
    Ptr operator()(const Sphere& s) const { return own(geometry::makeSphere(s.radius)); }
    Ptr operator()(const Cylinder& s) const { return own(geometry::makeCylinder(s.radius, s.length)); }
    Ptr operator()(const Capsule& s) const { return own(geometry::makeCapsule(s.radius, s.length)); }
    Ptr operator()(const Mesh& s) const { return s.mesh; }
    Ptr operator()(const SplitRing& s) const { return s.mesh; }
    Ptr operator()(const HoledPlate& s) const { return s.mesh; }
  };
  return std::visit(Visitor{}, shape);
}

const geometry::TriangleMesh* meshOf(const Shape& shape) {
  if (const auto* m = std::get_if<Mesh>(&shape)) return m->mesh.get();
  if (const auto* m = std::get_if<SplitRing>(&shape)) return m->mesh.get();
  if (const auto* m = std::get_if<HoledPlate>(&shape)) return m->mesh.get();
  return nullptr;
}

Shape grownShape(const Shape& shape, double pad) {
  if (!std::isfinite(pad) || pad < 0)
    throw std::invalid_argument("grownShape: the padding must be finite and not negative");
  struct Visitor {
    double p;
    Shape operator()(Box b) const {
      b.size.array() += 2 * p;
      return b;
    }
    Shape operator()(Sphere s) const {
      s.radius += p;
      return s;
    }
    Shape operator()(Cylinder c) const {
      c.radius += p;
      c.length += 2 * p;
      return c;
    }
    Shape operator()(Capsule c) const {
      c.radius += p;
      return c;
    }
    Shape operator()(const Mesh& m) const {
      return Mesh{std::make_shared<const geometry::TriangleMesh>(geometry::offsetAlongNormals(*m.mesh, p))};
    }
    Shape operator()(const SplitRing& r) const { return makeSplitRing(geometry::grown(r.params, p)); }
    Shape operator()(const HoledPlate& h) const { return makeHoledPlate(geometry::grown(h.params, p)); }
  };
  return std::visit(Visitor{pad}, shape);
}

Shape trueSurfaceShape(const Shape& shape) {
  // A split ring within 0.01 mm (its own mesh encloses it by up to 0.135 mm): vertices on the
  // true surface, four times as many each way.
  if (const auto* r = std::get_if<SplitRing>(&shape))
    return Mesh{std::make_shared<const geometry::TriangleMesh>(geometry::makeRing(geometry::refined(r->params, 4)))};
  if (const auto* mesh = meshOf(shape)) return Mesh{std::make_shared<const geometry::TriangleMesh>(*mesh)};
  return shape;
}

void forEachParameter(const Shape& shape, const std::function<void(double)>& number,
                      const std::function<void(long long)>& integer) {
  struct Visitor {
    const std::function<void(double)>& number;
    const std::function<void(long long)>& integer;
    void operator()(const Box& b) const {
      for (int i = 0; i < 3; ++i) number(b.size[i]);
    }
    void operator()(const Sphere& b) const { number(b.radius); }
    void operator()(const Cylinder& b) const {
      number(b.radius);
      number(b.length);
    }
    void operator()(const Capsule& b) const {
      number(b.radius);
      number(b.length);
    }
    void operator()(const Mesh& m) const {
      for (const auto& v : m.mesh->vertices)
        for (int i = 0; i < 3; ++i) number(v[i]);
      for (const auto& t : m.mesh->triangles)
        for (auto i : t) integer(i);
    }
    void operator()(const SplitRing& r) const {
      number(r.params.major_radius);
      number(r.params.minor_radius);
      number(r.params.gap_angle);
      integer(r.params.major_segments);
      integer(r.params.minor_segments);
    }
    void operator()(const HoledPlate& p) const {
      number(p.params.width);
      number(p.params.height);
      number(p.params.thickness);
      integer(p.params.boundary_segments);
      for (const auto& h : p.params.holes) {
        number(h.center.x());
        number(h.center.y());
        number(h.radius);
      }
    }
  };
  std::visit(Visitor{number, integer}, shape);
}

}  // namespace tangle::collision
