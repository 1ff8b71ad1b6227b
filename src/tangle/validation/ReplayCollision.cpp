#include "tangle/validation/ReplayCollision.h"

#include <fcl/fcl.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "tangle/validation/ReplayShapes.h"

namespace tangle::validation {

namespace {

// A point of the body's solid, in its frame: where a body wholly inside another is looked for.
Eigen::Vector3d pointOf(const geometry::TriangleMesh* mesh) {
  if (mesh != nullptr && !mesh->vertices.empty()) return mesh->vertices.front();
  return Eigen::Vector3d::Zero();
}

// Whether p lies inside a closed mesh: the parity of a ray's crossings (along a direction no
// mesh in this project lines up with).
bool insideMesh(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p) {
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.5774, 0.5775).normalized();
  int crossings = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d e1 = mesh.vertices[t[1]] - a, e2 = mesh.vertices[t[2]] - a;
    const Eigen::Vector3d h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-15) continue;
    const Eigen::Vector3d s = p - a;
    const double u = s.dot(h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = dir.dot(q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    crossings += e2.dot(q) / det > 0.0;
  }
  return crossings % 2 == 1;
}

std::shared_ptr<fcl::CollisionGeometryd> bvhOf(const geometry::TriangleMesh& mesh) {
  if (mesh.triangles.empty()) throw std::invalid_argument("the validator cannot check a mesh without triangles");
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  bvh->addSubModel(mesh.vertices, tris);
  bvh->endModel();
  bvh->computeLocalAABB();
  return bvh;
}

geometry::Pose poseOf(const urdf::Pose& p) {
  geometry::Pose pose = geometry::Pose::Identity();
  pose.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return pose;
}

}  // namespace

struct ReplayCollision::Impl {
  struct Body {
    std::string name;  // the link's, the obstacle's or the object's
    collision::Shape shape;
    std::shared_ptr<const geometry::TriangleMesh> mesh;  // mesh-backed bodies
    std::unique_ptr<fcl::CollisionObjectd> object;
    geometry::Pose origin = geometry::Pose::Identity();  // links: the element in the link's frame
    geometry::Pose pose = geometry::Pose::Identity();
    int link = -1;  // kinematics index, links only
    // A box holding the whole body (a primitive's own, a mesh's root bounding volume), in its
    // frame and placed: pairs whose boxes are apart touch nowhere, so FCL is not asked (its
    // test of a primitive against a mesh fits a box to the primitive at every call).
    std::optional<fcl::OBBd> local_box;
    fcl::OBBd box;
    // Primitive links: points on the surface, in the body's frame; made when a squeeze is
    // first measured (most plans' links are never pressed into the object).
    std::vector<Eigen::Vector3d> samples;
    bool sampled = false;
  };
  Eigen::AlignedBox3d object_box;  // the object's mesh's box in its frame, grown by the mesh tolerance

  std::vector<Body> links, obstacles;
  Body object;
  std::vector<std::pair<std::size_t, std::size_t>> link_pairs;  // link bodies that may not touch
  std::set<int> touchable;                                      // links the object may touch now
  std::map<std::string, int> link_index;                        // by name
  std::vector<Eigen::Vector3d> object_vertices;                 // the object's mesh at its pose
  bool vertices_current = false;
  std::optional<std::pair<geometry::Pose, std::optional<std::string>>>
      object_checked;  // a pose and the obstacle it touches
  // Per obstacle near the object: a pose where the object was apart from it, and by at least
  // how much. At a pose where no point of the object is that far from where it was there, it is
  // still apart, unchecked (the object carried past a fixture moves a fraction of a millimetre
  // a state, and there the mesh test is most of the replay's time).
  struct Clearance {
    geometry::Pose pose;
    double apart = 0.0;
    std::size_t used = 0;  // poses it answered
    std::size_t wait = 0;  // poses to check before measuring again, after one that answered none
    std::size_t backoff = 1;
  };
  std::vector<Clearance> clearance;  // by obstacle
  double object_reach = 0.0;         // no point of the object is farther from its origin

  // The object's pose at `pose` moves no point of it more than this from where `c` saw it.
  double travelSince(const Clearance& c, const geometry::Pose& pose) const {
    return (pose.translation() - c.pose.translation()).norm() + geometry::rotationAngle(c.pose, pose) * object_reach;
  }
  // A lower bound on the gap between the object and obstacle `o`, which do not touch: FCL's
  // distance with pairs of bounding volumes left out when they cannot bring it below 1/1.25 of
  // the nearest found (its rel_err; abs_err so large that only rel_err decides).
  double gapBound(const Body& o) const {
    fcl::DistanceRequestd request(false, false, 0.25, 1.0);
    fcl::DistanceResultd result;
    fcl::distance(object.object.get(), o.object.get(), request, result);
    return result.min_distance > 0.0 ? result.min_distance / 1.25 : 0.0;
  }

  Body makeBody(const std::string& name, const collision::Shape& shape, double tolerance) {
    Body b;
    b.name = name;
    b.shape = shape;
    std::shared_ptr<fcl::CollisionGeometryd> g;
    auto centred = [&](const Eigen::Vector3d& half) {
      fcl::OBBd o;
      o.axis.setIdentity();
      o.To.setZero();
      o.extent = half;
      b.local_box = o;
    };
    if (const auto* box = std::get_if<collision::Box>(&shape)) {
      g = std::make_shared<fcl::Boxd>(box->size.x(), box->size.y(), box->size.z());
      centred(0.5 * box->size);
    } else if (const auto* sphere = std::get_if<collision::Sphere>(&shape)) {
      g = std::make_shared<fcl::Sphered>(sphere->radius);
      centred(Eigen::Vector3d::Constant(sphere->radius));
    } else if (const auto* cyl = std::get_if<collision::Cylinder>(&shape)) {
      g = std::make_shared<fcl::Cylinderd>(cyl->radius, cyl->length);
      centred({cyl->radius, cyl->radius, 0.5 * cyl->length});
    } else if (const auto* cap = std::get_if<collision::Capsule>(&shape)) {
      g = std::make_shared<fcl::Capsuled>(cap->radius, cap->length);
      centred({cap->radius, cap->radius, 0.5 * cap->length + cap->radius});
    } else {
      b.mesh = replayMesh(shape, tolerance);
      if (!b.mesh) throw std::invalid_argument("the validator got body '" + name + "' without a mesh");
      g = bvhOf(*b.mesh);
      b.local_box = std::static_pointer_cast<fcl::BVHModel<fcl::OBBRSSd>>(g)
                        ->getBV(0)
                        .bv.obb;  // the root's: holds every triangle
    }
    b.object = std::make_unique<fcl::CollisionObjectd>(g);
    place(b, geometry::Pose::Identity());
    return b;
  }

  static void place(Body& b, const geometry::Pose& pose) {
    b.pose = pose;
    b.object->setTransform(pose.rotation(), pose.translation());
    b.object->computeAABB();
    if (b.local_box) {
      b.box.axis = pose.rotation() * b.local_box->axis;
      b.box.To = pose * b.local_box->To;
      b.box.extent = b.local_box->extent;
    }
  }

  // The pair touches: FCL's test, or one body wholly inside the other where a mesh is involved.
  static bool touch(const Body& a, const Body& b) {
    if (!a.object->getAABB().overlap(b.object->getAABB())) return false;
    if (a.local_box && b.local_box && !a.box.overlap(b.box)) return false;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(a.object.get(), b.object.get(), request, result);
    if (result.isCollision()) return true;
    if (!a.mesh && !b.mesh) return false;  // FCL's primitive tests are tests of solids
    return depthInside(b.shape, b.pose.inverse(Eigen::Isometry) * (a.pose * pointOf(a.mesh.get()))) > 0.0 ||
           depthInside(a.shape, a.pose.inverse(Eigen::Isometry) * (b.pose * pointOf(b.mesh.get()))) > 0.0;
  }
};

ReplayCollision::ReplayCollision(const robot::RobotModel& model, const UrdfKinematics& kinematics,
                                 const scene::Scene& scene, double mesh_tolerance)
    : impl_(std::make_unique<Impl>()) {
  if (!(mesh_tolerance > 0.0)) throw std::invalid_argument("ReplayCollision: the mesh tolerance must be positive");
  auto& I = *impl_;
  const auto urdf = urdf::parseURDFFile(model.urdfFile().string());
  if (!urdf) throw std::runtime_error("the validator cannot read the URDF " + model.urdfFile().string());
  std::vector<urdf::LinkSharedPtr> urdf_links;
  urdf->getLinks(urdf_links);
  for (const auto& l : urdf_links) {
    const int index = kinematics.link(l->name);
    I.link_index[l->name] = index;
    for (std::size_t k = 0; k < l->collision_array.size(); ++k) {
      const auto& c = l->collision_array[k];
      if (!c || !c->geometry) continue;
      collision::Shape shape;
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& d = dynamic_cast<const urdf::Box&>(*c->geometry).dim;
          shape = collision::Box{{d.x, d.y, d.z}};
          break;
        }
        case urdf::Geometry::SPHERE:
          shape = collision::Sphere{dynamic_cast<const urdf::Sphere&>(*c->geometry).radius};
          break;
        case urdf::Geometry::CYLINDER: {
          const auto& y = dynamic_cast<const urdf::Cylinder&>(*c->geometry);
          shape = collision::Cylinder{y.radius, y.length};
          break;
        }
        default: {
          // A mesh file: the triangles the robot model loaded for this element.
          const auto& elements = model.links().at(static_cast<std::size_t>(model.linkIndex(l->name))).collision;
          if (k >= elements.size() || !std::holds_alternative<collision::Mesh>(elements[k].shape))
            throw std::runtime_error("the validator finds no mesh for collision element " + std::to_string(k) +
                                     " of link " + l->name);
          shape = elements[k].shape;
        }
      }
      auto body = I.makeBody(l->name, shape, mesh_tolerance);
      body.origin = poseOf(c->origin);
      body.link = index;
      I.links.push_back(std::move(body));
    }
  }
  // The SRDF's disabled pairs, read again.
  std::set<std::pair<std::string, std::string>> disabled;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(model.srdfFile().c_str()) != tinyxml2::XML_SUCCESS || doc.RootElement() == nullptr)
    throw std::runtime_error("the validator cannot read the SRDF " + model.srdfFile().string());
  for (const auto* d = doc.RootElement()->FirstChildElement("disable_collisions"); d;
       d = d->NextSiblingElement("disable_collisions")) {
    const char* a = d->Attribute("link1");
    const char* b = d->Attribute("link2");
    if (a && b) {
      disabled.emplace(a, b);
      disabled.emplace(b, a);
    }
  }
  for (std::size_t i = 0; i < I.links.size(); ++i)
    for (std::size_t j = i + 1; j < I.links.size(); ++j)
      if (I.links[i].link != I.links[j].link && !disabled.contains({I.links[i].name, I.links[j].name}))
        I.link_pairs.emplace_back(i, j);
  for (const auto& o : scene.obstacles) {
    auto body = I.makeBody(o.name, o.shape.shape, mesh_tolerance);
    Impl::place(body, o.pose);
    I.obstacles.push_back(std::move(body));
  }
  I.object = I.makeBody(scene.object.name, scene.object.shape.shape, mesh_tolerance);
  if (!I.object.mesh) I.object.mesh = collision::surfaceMesh(scene.object.shape.shape);
  for (const auto& v : I.object.mesh->vertices) {
    I.object_box.extend(v);
    I.object_reach = std::max(I.object_reach, v.norm());
  }
  I.object_reach = std::max(I.object_reach, collision::boundingRadius(scene.object.shape.shape)) + mesh_tolerance;
  I.clearance.assign(I.obstacles.size(), {});
  I.object_box.extend(I.object_box.min() - Eigen::Vector3d::Constant(mesh_tolerance));
  I.object_box.extend(I.object_box.max() + Eigen::Vector3d::Constant(mesh_tolerance));
}

ReplayCollision::~ReplayCollision() = default;

void ReplayCollision::setLinkPoses(const std::vector<geometry::Pose>& poses) {
  for (auto& b : impl_->links) Impl::place(b, poses.at(static_cast<std::size_t>(b.link)) * b.origin);
}

void ReplayCollision::setObjectPose(const geometry::Pose& pose) {
  Impl::place(impl_->object, pose);
  impl_->vertices_current = false;
}

void ReplayCollision::forgetPoses() {
  impl_->object_checked.reset();
  impl_->clearance.assign(impl_->obstacles.size(), {});
}

void ReplayCollision::setObjectTouchable(const std::vector<std::string>& links) {
  impl_->touchable.clear();
  for (const auto& l : links)
    if (const auto it = impl_->link_index.find(l); it != impl_->link_index.end()) impl_->touchable.insert(it->second);
}

std::optional<ReplayContact> ReplayCollision::firstContact() {
  auto& I = *impl_;
  for (const auto& l : I.links)
    for (const auto& o : I.obstacles)
      if (Impl::touch(l, o)) return ReplayContact{l.name, o.name};
  // The object against the fixed obstacles depends on its pose alone: a resting object is
  // checked once, not at every state of the arms' moves.
  if (!I.object_checked || I.object_checked->first.matrix() != I.object.pose.matrix()) {
    std::optional<std::string> hit;
    for (std::size_t i = 0; i < I.obstacles.size(); ++i) {
      const auto& o = I.obstacles[i];
      auto& c = I.clearance[i];
      if (c.apart > 0.0 && I.travelSince(c, I.object.pose) < c.apart) {
        ++c.used;
        continue;
      }
      if (Impl::touch(I.object, o)) {
        hit = o.name;
        break;
      }
      // Near (their boxes meet), apart: measure by how much, unless the last measure answered
      // no pose (the gap as small as a state's move), then only after a few poses more.
      if (!I.object.object->getAABB().overlap(o.object->getAABB())) continue;
      const bool answered = c.used > 0;
      c.apart = 0.0;
      if (c.wait > 0) {
        --c.wait;
        continue;
      }
      c.backoff = answered ? 1 : std::min<std::size_t>(2 * c.backoff, 64);
      c.wait = answered ? 0 : c.backoff;
      c.pose = I.object.pose;
      c.apart = I.gapBound(o);
      c.used = 0;
    }
    I.object_checked = std::pair{I.object.pose, hit};
  }
  if (I.object_checked->second) return ReplayContact{I.object.name, *I.object_checked->second};
  for (const auto& l : I.links)
    if (!I.touchable.contains(l.link) && Impl::touch(I.object, l)) return ReplayContact{l.name, I.object.name};
  for (const auto& [a, b] : I.link_pairs)
    if (Impl::touch(I.links[a], I.links[b])) return ReplayContact{I.links[a].name, I.links[b].name};
  return std::nullopt;
}

double ReplayCollision::distanceToObject(const std::string& link) const {
  const auto& I = *impl_;
  double d = std::numeric_limits<double>::infinity();
  for (const auto& l : I.links) {
    if (l.name != link) continue;
    if (Impl::touch(l, I.object)) return 0.0;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(l.object.get(), I.object.object.get(), request, result);
    d = std::min(d, std::max(0.0, result.min_distance));
  }
  return d;
}

double ReplayCollision::depthInObject(const std::string& link) {
  auto& I = *impl_;
  if (!I.vertices_current) {
    I.object_vertices.clear();
    for (const auto& v : I.object.mesh->vertices) I.object_vertices.push_back(I.object.pose * v);
    I.vertices_current = true;
  }
  // Both ways: the object's vertices inside the link's bodies, and the bodies' surface points
  // inside the object (a box's edge pressed into a flat face passes no vertex of it).
  const geometry::Pose object_inverse = I.object.pose.inverse(Eigen::Isometry);
  const bool exact = !std::holds_alternative<collision::Mesh>(I.object.shape);
  double deepest = 0.0;
  for (auto& l : I.links) {
    if (l.name != link || l.mesh || !Impl::touch(l, I.object)) continue;
    const geometry::Pose inverse = l.pose.inverse(Eigen::Isometry);
    for (const auto& v : I.object_vertices) deepest = std::max(deepest, depthInside(l.shape, inverse * v));
    const geometry::Pose to_object = object_inverse * l.pose;
    if (!l.sampled) {
      l.samples = surfaceSamples(l.shape, 1e-3);
      l.sampled = true;
    }
    for (const auto& sample : l.samples) {
      const Eigen::Vector3d p = to_object * sample;
      if (!I.object_box.contains(p)) continue;  // outside the object's box: not inside it
      if (exact) {
        deepest = std::max(deepest, depthInside(I.object.shape, p));
      } else if (insideMesh(*I.object.mesh, p)) {
        fcl::Sphered point(1e-9);
        fcl::CollisionObjectd probe(std::shared_ptr<fcl::CollisionGeometryd>(&point, [](fcl::CollisionGeometryd*) {}));
        probe.setTranslation(I.object.pose * p);
        probe.computeAABB();
        fcl::DistanceRequestd request;
        fcl::DistanceResultd result;
        // Inside, the nearest surface is as far as the mesh's triangles are.
        fcl::distance(&probe, I.object.object.get(), request, result);
        deepest = std::max(deepest, std::abs(result.min_distance));
      }
    }
  }
  return deepest;
}

std::optional<Eigen::Vector3d> ReplayCollision::bodyCentre(const std::string& link) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& l : impl_->links)
    if (l.name == link) {
      sum += l.pose.translation();
      ++n;
    }
  if (n == 0) return std::nullopt;
  return Eigen::Vector3d(sum / n);
}

const geometry::TriangleMesh& ReplayCollision::objectMesh() const { return *impl_->object.mesh; }

}  // namespace tangle::validation
