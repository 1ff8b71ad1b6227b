// The FCL backend of CollisionWorld: primitives map to FCL shapes, meshes to OBBRSS trees.
#include <fcl/fcl.h>
#include <fcl/narrowphase/detail/traversal/collision/mesh_shape_collision_traversal_node.h>
#include <fcl/narrowphase/detail/traversal/collision_node.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "tangle/collision/CollisionWorld.h"
#include "tangle/collision/ContactTests.h"

namespace tangle::collision {
namespace {

using Geometry = std::shared_ptr<fcl::CollisionGeometryd>;

Geometry makeGeometry(const Shape& shape) {
  struct Visitor {
    Geometry operator()(const Box& s) const { return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z()); }
    Geometry operator()(const Sphere& s) const { return std::make_shared<fcl::Sphered>(s.radius); }
    Geometry operator()(const Cylinder& s) const { return std::make_shared<fcl::Cylinderd>(s.radius, s.length); }
    Geometry operator()(const Capsule& s) const { return std::make_shared<fcl::Capsuled>(s.radius, s.length); }
    Geometry operator()(const Mesh& s) const { return meshGeometry(s.mesh.get()); }
    Geometry operator()(const SplitRing& s) const { return meshGeometry(s.mesh.get()); }
    Geometry operator()(const HoledPlate& s) const { return meshGeometry(s.mesh.get()); }
    // The tree is built once per mesh and kept with it: every world with the mesh (each
    // thread's, each planner's) shares it; FCL's queries only read it.
    struct Tree {
      Geometry geometry;
    };
    static Geometry meshGeometry(const geometry::TriangleMesh* mesh) {
      if (mesh == nullptr || mesh->triangles.empty()) throw std::invalid_argument("mesh shape without triangles");
      return mesh->derived
          .get<Tree>([mesh] {
            auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
            std::vector<fcl::Triangle> triangles;
            triangles.reserve(mesh->triangles.size());
            for (const auto& t : mesh->triangles) triangles.emplace_back(t[0], t[1], t[2]);
            model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh->vertices.size()));
            model->addSubModel(mesh->vertices, triangles);
            model->endModel();
            model->computeLocalAABB();
            return std::make_shared<const Tree>(Tree{model});
          })
          ->geometry;
    }
  };
  return std::visit(Visitor{}, shape);
}

// A primitive against a mesh, as fcl::collide answers it, without what fcl::collide spends
// first: the shape's OBBRSS fitted by an eigen-decomposition of its corners at every call. The
// traversal's box tests read only the OBB half, which for a primitive is its own box.
template <class Primitive>
bool primitiveTouchesMesh(const fcl::BVHModel<fcl::OBBRSSd>& mesh, const fcl::Transform3d& mesh_pose,
                          const Primitive& shape, const fcl::Transform3d& shape_pose) {
  using Solver = fcl::detail::GJKSolver_libccd<double>;
  const Solver solver;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::detail::MeshShapeCollisionTraversalNodeOBBRSS<Primitive, Solver> node;
  node.model1 = &mesh;
  node.tf1 = mesh_pose;
  node.model2 = &shape;
  node.tf2 = shape_pose;
  node.nsolver = &solver;
  fcl::computeBV(shape, shape_pose, node.model2_bv.obb);
  node.vertices = mesh.vertices;
  node.tri_indices = mesh.tri_indices;
  node.request = request;
  node.result = &result;
  node.cost_density = mesh.cost_density * shape.cost_density;
  fcl::detail::collide(&node);
  return result.isCollision();
}

// The box of a primitive (world frame), or nothing for other geometry.
std::optional<fcl::OBBd> primitiveBox(const fcl::CollisionObjectd& o) {
  fcl::OBBd box;
  const auto* g = o.collisionGeometry().get();
  switch (o.getNodeType()) {
    case fcl::GEOM_BOX:
      fcl::computeBV(static_cast<const fcl::Boxd&>(*g), o.getTransform(), box);
      return box;
    case fcl::GEOM_CYLINDER:
      fcl::computeBV(static_cast<const fcl::Cylinderd&>(*g), o.getTransform(), box);
      return box;
    case fcl::GEOM_CAPSULE:
      fcl::computeBV(static_cast<const fcl::Capsuled&>(*g), o.getTransform(), box);
      return box;
    default:
      return std::nullopt;
  }
}

// fcl::collide's boolean answer for two bodies; a primitive against a mesh the short way, and
// two primitives whose boxes are apart without GJK (an arm's cylinder near the table's box
// passes the world-axis box test in many poses that its own box does not).
bool fclTouch(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  if (a.getObjectType() == fcl::OT_GEOM && b.getObjectType() == fcl::OT_GEOM)
    if (const auto box_a = primitiveBox(a))
      if (const auto box_b = primitiveBox(b); box_b && !box_a->overlap(*box_b)) return false;
  const fcl::CollisionObjectd* mesh = &a;
  const fcl::CollisionObjectd* other = &b;
  if (other->getObjectType() == fcl::OT_BVH) std::swap(mesh, other);
  if (mesh->getObjectType() == fcl::OT_BVH && other->getObjectType() == fcl::OT_GEOM &&
      mesh->getNodeType() == fcl::BV_OBBRSS) {
    const auto& bvh = static_cast<const fcl::BVHModel<fcl::OBBRSSd>&>(*mesh->collisionGeometry());
    if (bvh.getModelType() == fcl::BVH_MODEL_TRIANGLES) {
      const auto* g = other->collisionGeometry().get();
      switch (other->getNodeType()) {
        case fcl::GEOM_BOX:
          return primitiveTouchesMesh(bvh, mesh->getTransform(), static_cast<const fcl::Boxd&>(*g),
                                      other->getTransform());
        case fcl::GEOM_SPHERE:
          return primitiveTouchesMesh(bvh, mesh->getTransform(), static_cast<const fcl::Sphered&>(*g),
                                      other->getTransform());
        case fcl::GEOM_CYLINDER:
          return primitiveTouchesMesh(bvh, mesh->getTransform(), static_cast<const fcl::Cylinderd&>(*g),
                                      other->getTransform());
        case fcl::GEOM_CAPSULE:
          return primitiveTouchesMesh(bvh, mesh->getTransform(), static_cast<const fcl::Capsuled&>(*g),
                                      other->getTransform());
        default:
          break;
      }
    }
  }
  fcl::CollisionRequestd request;  // one contact, no contact details: boolean query
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

class FclCollisionWorld final : public CollisionWorld {
 public:
  explicit FclCollisionWorld(std::shared_ptr<const ContactTests> tests) : tests_(std::move(tests)) {
    if (!tests_) throw std::invalid_argument("makeFclCollisionWorld: no contact-test table");
  }

  BodyId addBody(const std::string& name, const Shape& shape, const geometry::Pose& pose) override {
    if (by_name_.count(name) != 0) throw std::invalid_argument("duplicate collision body name '" + name + "'");
    Body body;
    body.name = name;
    body.shape = shape;
    body.geometry = makeGeometry(shape);
    body.radius = collision::boundingRadius(shape);
    body.object = std::make_unique<fcl::CollisionObjectd>(body.geometry);
    setLocalBox(body);
    const BodyId id = bodies_.size();
    bodies_.push_back(std::move(body));
    by_name_.emplace(name, id);
    growAllowed();
    moving_.push_back(id);  // ids grow, so the list stays sorted
    setPose(id, pose);
    return id;
  }

  void setPose(BodyId id, const geometry::Pose& pose) noexcept override {
    Body& body = bodies_[id];
    body.pose = pose;
    body.object->setTransform(pose.linear(), pose.translation());
    // The world box of the shape's own box (FCL's is the box of its bounding sphere): tighter
    // for a long cylinder or a flat plate, so fewer pairs reach the narrow phase.
    const Eigen::Vector3d centre = pose * body.local_centre;
    const Eigen::Vector3d half = pose.linear().cwiseAbs() * body.local_half;
    body.box_min = centre - half;
    body.box_max = centre + half;
  }

  const geometry::Pose& pose(BodyId id) const override { return bodies_.at(id).pose; }
  void setEnabled(BodyId id, bool on) override { bodies_.at(id).enabled = on; }
  bool enabled(BodyId id) const override { return bodies_.at(id).enabled; }

  void setAllowed(BodyId a, BodyId b, bool on) override {
    check(a);
    check(b);
    setPartner(a, b, on);
    setPartner(b, a, on);
  }
  bool allowed(BodyId a, BodyId b) const override {
    if (bodies_[a].is_static && bodies_[b].is_static) return true;
    const auto& partners = allowed_[a];
    return std::binary_search(partners.begin(), partners.end(), b);
  }

  void setStatic(BodyId id, bool is_static) override {
    check(id);
    bodies_[id].is_static = is_static;
    const auto it = std::lower_bound(moving_.begin(), moving_.end(), id);
    const bool listed = it != moving_.end() && *it == id;
    if (is_static && listed) moving_.erase(it);
    if (!is_static && !listed) moving_.insert(it, id);
  }

  std::size_t size() const override { return bodies_.size(); }
  const std::string& name(BodyId id) const override { return bodies_.at(id).name; }
  const Shape& shape(BodyId id) const override { return bodies_.at(id).shape; }
  double boundingRadius(BodyId id) const override { return bodies_.at(id).radius; }
  std::optional<BodyId> find(std::string_view name) const override {
    const auto it = by_name_.find(std::string(name));
    if (it == by_name_.end()) return std::nullopt;
    return it->second;
  }

  bool collide(BodyId a, BodyId b) const override {
    if (!boxesWithin(bodies_[a], bodies_[b], 0.0)) return false;  // cheap reject before the narrow phase
    if (const auto exact = exactContact(a, b); exact != ExactContact::Unknown) return exact == ExactContact::Collision;
    return fclTouch(*bodies_[a].object, *bodies_[b].object);
  }

  bool mayBeWithin(BodyId a, BodyId b, double margin) const override {
    const Body& x = bodies_[a];
    const Body& y = bodies_[b];
    if (!boxesWithin(x, y, margin)) return false;
    return !tests_->separated(x.shape, x.pose, x.radius, y.shape, y.pose, y.radius, margin);
  }

  std::optional<Contact> firstContact(BodyId body) const override {
    if (!bodies_[body].enabled) return std::nullopt;
    for (BodyId other = 0; other < bodies_.size(); ++other) {
      if (other == body || !bodies_[other].enabled || allowed(body, other)) continue;
      if (collide(body, other)) return Contact{body, other};
    }
    return std::nullopt;
  }

  // Pairs in the order (a, b), a < b, as a plain double loop would visit them; a static body
  // is paired only with the moving ones after it.
  std::optional<Contact> firstContact() const override {
    for (BodyId a = 0; a < bodies_.size(); ++a) {
      if (!bodies_[a].enabled) continue;
      auto test = [&](BodyId b) { return bodies_[b].enabled && !allowed(a, b) && collide(a, b); };
      if (bodies_[a].is_static) {
        for (auto it = std::upper_bound(moving_.begin(), moving_.end(), a); it != moving_.end(); ++it)
          if (test(*it)) return Contact{a, *it};
      } else {
        for (BodyId b = a + 1; b < bodies_.size(); ++b)
          if (test(b)) return Contact{a, b};
      }
    }
    return std::nullopt;
  }

  DistanceResult distance(BodyId a, BodyId b) const override {
    fcl::DistanceRequestd request(true);
    fcl::DistanceResultd result;
    fcl::distance(bodies_.at(a).object.get(), bodies_.at(b).object.get(), request, result);
    DistanceResult out;
    out.distance = result.min_distance;
    out.point_a = result.nearest_points[0];
    out.point_b = result.nearest_points[1];
    if (out.distance > 0.0 && collide(a, b)) out.distance = 0.0;  // FCL's mesh distance may miss overlap
    return out;
  }

  std::unique_ptr<CollisionWorld> clone() const override {
    auto copy = std::make_unique<FclCollisionWorld>(tests_);
    for (const Body& body : bodies_) {
      Body b;
      b.name = body.name;
      b.shape = body.shape;
      b.geometry = body.geometry;  // shared, immutable
      b.radius = body.radius;
      b.object = std::make_unique<fcl::CollisionObjectd>(b.geometry);
      b.local_centre = body.local_centre;
      b.local_half = body.local_half;
      b.enabled = body.enabled;
      b.is_static = body.is_static;
      copy->bodies_.push_back(std::move(b));
      copy->by_name_.emplace(body.name, copy->bodies_.size() - 1);
    }
    copy->allowed_ = allowed_;
    copy->moving_ = moving_;
    for (BodyId id = 0; id < bodies_.size(); ++id) copy->setPose(id, bodies_[id].pose);
    return copy;
  }

 private:
  struct Body {
    std::string name;
    Shape shape;
    Geometry geometry;
    std::unique_ptr<fcl::CollisionObjectd> object;
    geometry::Pose pose = geometry::Pose::Identity();
    Eigen::Vector3d local_centre = Eigen::Vector3d::Zero(),
                    local_half = Eigen::Vector3d::Zero();                                  // the shape's box, own frame
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();  // and in the world at `pose`
    double radius = 0.0;
    bool enabled = true;
    bool is_static = false;
  };

  // The shape's own box from FCL's (built with the object); padded past the narrow phase's
  // tolerances, so that no pair it would call touching is rejected by the boxes.
  static void setLocalBox(Body& body) {
    constexpr double kPad = 1e-5;
    const auto& box = body.geometry->aabb_local;
    body.local_centre = 0.5 * (box.min_ + box.max_);
    body.local_half = 0.5 * (box.max_ - box.min_) + Eigen::Vector3d::Constant(kPad);
  }
  static bool boxesWithin(const Body& x, const Body& y, double margin) noexcept {
    for (int k = 0; k < 3; ++k)
      if (x.box_min[k] > y.box_max[k] + margin || y.box_min[k] > x.box_max[k] + margin) return false;
    return true;
  }

  ExactContact exactContact(BodyId a, BodyId b) const noexcept {
    const Body& ba = bodies_[a];
    const Body& bb = bodies_[b];
    return tests_->test(ba.shape, ba.pose, ba.radius, bb.shape, bb.pose, bb.radius);
  }

  void check(BodyId id) const {
    if (id >= bodies_.size()) throw std::out_of_range("no collision body with id " + std::to_string(id));
  }

  void growAllowed() { allowed_.emplace_back(); }

  void setPartner(BodyId a, BodyId b, bool on) {
    auto& partners = allowed_[a];
    const auto it = std::lower_bound(partners.begin(), partners.end(), b);
    const bool present = it != partners.end() && *it == b;
    if (on && !present) partners.insert(it, b);
    if (!on && present) partners.erase(it);
  }

  std::shared_ptr<const ContactTests> tests_;
  std::vector<Body> bodies_;
  std::unordered_map<std::string, BodyId> by_name_;
  // Per body, the sorted ids it may touch: adding a body costs O(1), not a copy of an n x n
  // table (10,000 obstacles took minutes); a lookup is a binary search in a short list.
  std::vector<std::vector<BodyId>> allowed_;
  std::vector<BodyId> moving_;  // the bodies not static, sorted
};

}  // namespace

std::unique_ptr<CollisionWorld> makeFclCollisionWorld(std::shared_ptr<const ContactTests> tests) {
  return std::make_unique<FclCollisionWorld>(std::move(tests));
}

void CollisionWorld::applyAllowedCollisionMatrix(const AllowedCollisionMatrix& acm) {
  for (BodyId a = 0; a < size(); ++a)
    for (BodyId b = a + 1; b < size(); ++b) setAllowed(a, b, acm.allowed(name(a), name(b)));
}

BodyId CollisionWorld::require(std::string_view body) const {
  if (auto id = find(body)) return *id;
  throw std::out_of_range("no collision body named '" + std::string(body) + "'");
}

}  // namespace tangle::collision
