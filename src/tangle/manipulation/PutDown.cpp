#include "tangle/manipulation/PutDown.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "tangle/collision/Shape.h"

namespace tangle::manipulation {

std::string ObjectPlacement::describe() const {
  char buf[200];
  const auto& t = pose.translation();
  std::snprintf(buf, sizeof buf, "on %s at (%.3f, %.3f, %.3f), %.1f mm inside its support", surface.c_str(), t.x(),
                t.y(), t.z(), margin * 1e3);
  return buf;
}

std::vector<geometry::SupportFace> supportFaces(const scene::Scene& scene) {
  std::vector<geometry::SupportFace> faces;
  for (const auto& o : scene.obstacles)
    if (const auto* box = std::get_if<collision::Box>(&o.shape.shape))
      if (auto face = geometry::topFace(o.name, box->size, o.pose)) faces.push_back(std::move(*face));
  return faces;
}

namespace {

double lowestOf(const geometry::TriangleMesh& mesh, const Eigen::Matrix3d& r) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& v : mesh.vertices) lowest = std::min(lowest, (r * v).z());
  return lowest;
}

// How `mesh` turned by `r` rests on a plane under it: the centre of mass's margin inside its
// contacts' polygon.
double restingMargin(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& com, const Eigen::Matrix3d& r,
                     double tolerance) {
  const double lowest = lowestOf(mesh, r);
  std::vector<Eigen::Vector2d> contacts;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d w = r * v;
    if (w.z() <= lowest + tolerance) contacts.push_back(w.head<2>());
  }
  return geometry::depthInside(geometry::convexHull(std::move(contacts)), (r * com).head<2>());
}

}  // namespace

std::vector<Eigen::Matrix3d> restingOrientations(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& com,
                                                 const PutDownSettings& settings) {
  std::vector<Eigen::Vector3d> downs;
  auto add = [&](Eigen::Vector3d d, double within) {
    if (!(d.norm() > 1e-12)) return;
    d.normalize();
    for (const auto& e : downs)
      if (e.dot(d) > std::cos(within)) return;
    downs.push_back(d);
  };
  for (int axis = 0; axis < 3; ++axis) {
    add(Eigen::Vector3d::Unit(axis), 1e-6);
    add(-Eigen::Vector3d::Unit(axis), 1e-6);
  }
  if (!mesh.vertices.empty()) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& v : mesh.vertices) mean += v;
    mean /= static_cast<double>(mesh.vertices.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& v : mesh.vertices) cov += (v - mean) * (v - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    for (int i = 0; i < 3; ++i) {
      add(eig.eigenvectors().col(i), 1e-3);
      add(-eig.eigenvectors().col(i), 1e-3);
    }
  }
  // The faces' own normals, largest faces first: a flat side rests on its face.
  std::vector<std::pair<double, Eigen::Vector3d>> normals;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d n =
        (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    if (n.norm() > 0) normals.emplace_back(n.norm(), n);
  }
  std::stable_sort(normals.begin(), normals.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [area, n] : normals) {
    if (downs.size() >= settings.max_down_directions) break;
    add(n, settings.same_down_angle);  // outward normal: the face is at the bottom when it points down
  }
  std::vector<std::pair<double, Eigen::Matrix3d>> stable;
  for (const auto& d : downs) {
    const Eigen::Matrix3d r = Eigen::Quaterniond::FromTwoVectors(d, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const double margin = restingMargin(mesh, com, r, settings.contact_tolerance);
    if (margin >= settings.min_margin) stable.emplace_back(margin, r);
  }
  std::stable_sort(stable.begin(), stable.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Eigen::Matrix3d> out;
  std::vector<Eigen::Vector3d> kept;  // their down directions (object frame)
  for (const auto& [margin, r] : stable) {
    if (out.size() >= settings.orientations) break;
    const Eigen::Vector3d down = r.transpose() * -Eigen::Vector3d::UnitZ();
    if (std::any_of(kept.begin(), kept.end(),
                    [&](const Eigen::Vector3d& k) { return k.dot(down) > std::cos(settings.distinct_down_angle); }))
      continue;
    kept.push_back(down);
    out.push_back(r);
  }
  return out;
}

std::vector<ObjectPlacement> stablePlacements(const scene::Scene& scene, const geometry::Pose& near,
                                              const PutDownSettings& settings) {
  const auto mesh = collision::surfaceMesh(scene.object.shape.shape);
  if (!mesh || mesh->vertices.empty()) return {};
  const Eigen::Vector3d com = geometry::centreOfMass(*mesh);
  const auto orientations = restingOrientations(*mesh, com, settings);
  const auto faces = supportFaces(scene);
  struct Candidate {
    geometry::Pose pose;
    std::size_t face;
    double score, distance;
  };
  std::vector<Candidate> candidates;
  const double grid = std::max(settings.grid, 1e-3);
  const double reach = settings.max_distance + geometry::boundingRadius(*mesh);  // of the centre of mass from `near`
  const std::size_t yaws = std::max<std::size_t>(1, settings.yaws);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    const double c = std::cos(face.yaw), s = std::sin(face.yaw);
    for (const auto& r0 : orientations) {
      const double lowest = lowestOf(*mesh, r0);  // a turn about the vertical keeps it
      std::vector<Eigen::Vector2d> spots;         // face coordinates of the centre of mass
      for (double u = -face.half.x(); u <= face.half.x() + 1e-9; u += grid)
        for (double v = -face.half.y(); v <= face.half.y() + 1e-9; v += grid) spots.emplace_back(u, v);
      const Eigen::Vector2d inner = face.half - Eigen::Vector2d::Constant(settings.edge_inset);
      if (settings.edge_inset > 0 && inner.x() > 0 && inner.y() > 0) {
        for (double u = -inner.x(); u <= inner.x() + 1e-9; u += grid) {
          spots.emplace_back(u, -inner.y());
          spots.emplace_back(u, inner.y());
        }
        for (double v = -inner.y(); v <= inner.y() + 1e-9; v += grid) {
          spots.emplace_back(-inner.x(), v);
          spots.emplace_back(inner.x(), v);
        }
      }
      for (const auto& spot : spots) {
        // The centre of mass over the spot, the lowest point `clearance` over the face.
        const Eigen::Vector3d over(face.centre.x() + c * spot.x() - s * spot.y(),
                                   face.centre.y() + s * spot.x() + c * spot.y(), face.z + settings.clearance - lowest);
        if ((over - near.translation()).norm() > reach) continue;
        for (std::size_t k = 0; k < yaws; ++k) {
          const double yaw = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(yaws);
          geometry::Pose pose = geometry::Pose::Identity();
          pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * r0;
          const Eigen::Vector3d com_world = pose.linear() * com;
          pose.translation() = over - Eigen::Vector3d(com_world.x(), com_world.y(), 0.0);
          const double distance = (pose.translation() - near.translation()).norm();
          if (distance > settings.max_distance) continue;
          candidates.push_back(
              {pose, f, distance + settings.turn_weight * geometry::rotationAngle(pose, near), distance});
        }
      }
    }
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score < b.score; });
  if (candidates.size() > settings.scored) candidates.resize(settings.scored);
  auto world = scene::buildObjectWorld(scene);
  std::vector<ObjectPlacement> out;
  for (const auto& cand : candidates) {
    const auto rest =
        geometry::restingOn(*mesh, com, cand.pose, faces[cand.face], settings.clearance + settings.contact_tolerance,
                            settings.contact_tolerance, settings.min_margin);
    if (!rest.stable) continue;
    world.world->setPose(world.object, cand.pose);
    if (world.world->firstContact(world.object)) continue;
    out.push_back({cand.pose, faces[cand.face].name, rest.margin, cand.distance});
  }
  return out;
}

std::vector<bool> restingStates(const scene::Scene& scene, const std::vector<geometry::Pose>& path,
                                const PutDownSettings& settings) {
  std::vector<bool> rests(path.size(), false);
  const auto faces = supportFaces(scene);
  if (faces.empty()) return rests;
  const auto mesh = collision::surfaceMesh(scene.object.shape.shape);
  if (!mesh || mesh->vertices.empty()) return rests;
  const Eigen::Vector3d com = geometry::centreOfMass(*mesh);
  const double radius = geometry::boundingRadius(*mesh);
  for (std::size_t i = 0; i < path.size(); ++i)
    for (const auto& face : faces) {
      const double height = path[i].translation().z() - face.z;
      if (height > radius + settings.max_gap || height < -radius) continue;  // nowhere near it
      if (!face.covers(path[i].translation().head<2>(), -radius)) continue;
      if (geometry::restingOn(*mesh, com, path[i], face, settings.max_gap, settings.contact_tolerance,
                              settings.min_margin)
              .stable) {
        rests[i] = true;
        break;
      }
    }
  return rests;
}

}  // namespace tangle::manipulation
