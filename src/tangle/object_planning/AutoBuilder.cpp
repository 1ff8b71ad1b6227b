#include "tangle/object_planning/AutoBuilder.h"

#include <algorithm>
#include <chrono>
#include <numbers>
#include <random>
#include <stdexcept>

#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/Planners.h"

namespace tangle::object_planning {
namespace {

// Area-weighted points on the fixtures' surfaces, with outward normals (reference frame).
struct SurfaceSampler {
  std::vector<Eigen::Vector3d> a, b, c, n;
  std::vector<double> cumulative;

  explicit SurfaceSampler(const scene::Scene& scene) {
    const geometry::Pose to_frame = scene.referencePose().inverse(Eigen::Isometry);
    double total = 0;
    for (const auto& o : scene.obstacles) {
      if (!o.fixture) continue;
      const auto* mesh = collision::meshOf(o.shape.shape);
      if (mesh == nullptr) continue;
      const geometry::Pose pose = to_frame * o.pose;
      for (const auto& t : mesh->triangles) {
        const Eigen::Vector3d p0 = pose * mesh->vertices[t[0]], p1 = pose * mesh->vertices[t[1]], p2 = pose * mesh->vertices[t[2]];
        const Eigen::Vector3d cr = (p1 - p0).cross(p2 - p0);
        const double area = 0.5 * cr.norm();
        if (area <= 0) continue;
        a.push_back(p0);
        b.push_back(p1);
        c.push_back(p2);
        n.push_back(cr.normalized());
        total += area;
        cumulative.push_back(total);
      }
    }
  }

  bool empty() const { return cumulative.empty(); }

  std::pair<Eigen::Vector3d, Eigen::Vector3d> sample(std::mt19937& rng) const {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double pick = u(rng) * cumulative.back();
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
    double s = u(rng), t = u(rng);
    if (s + t > 1) { s = 1 - s; t = 1 - t; }
    return {a[i] + s * (b[i] - a[i]) + t * (c[i] - a[i]), n[i]};
  }
};

Eigen::Vector3d unitAround(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Vector3d any = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = axis.cross(any).normalized(), e2 = axis.cross(e1);
  return std::cos(angle) * e1 + std::sin(angle) * e2;
}

}  // namespace

AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, const ObjectSpace& space, const scene::Scene& scene,
                                          const std::vector<ServeRequest>& requests, const AutoBuildSettings& settings,
                                          const std::function<void(const AutoBuildReport&)>& progress) {
  const auto* ring = std::get_if<collision::SplitRing>(&scene.object.shape.shape);
  if (ring == nullptr) throw std::invalid_argument("the automatic builder needs a split ring as the object");
  const double R = ring->params.major_radius;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::mt19937 rng(settings.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const SurfaceSampler surface(scene);
  const auto& bounds = space.spaceInformation()->getStateSpace()->as<ompl::base::SE3StateSpace>()->getBounds();

  // The problems' own starts and goals are the seeds: no person's key configurations.
  std::vector<std::pair<std::size_t, std::size_t>> ends;
  for (const auto& r : requests) {
    if (!space.isValid(r.start) || !space.isValid(r.goal))
      throw std::invalid_argument("automatic builder: request '" + r.name + "' has an end in collision with a fixture");
    const std::size_t s = roadmap.addVertex(r.start, r.name + ":start");
    connectVertex(roadmap, space, s, settings.radius, settings.max_neighbors);
    const std::size_t g = roadmap.addVertex(r.goal, r.name + ":goal");
    connectVertex(roadmap, space, g, settings.radius, settings.max_neighbors);
    ends.emplace_back(s, g);
  }

  AutoBuildReport report;
  auto served = [&] {
    report.unserved.clear();
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (!roadmap.sameComponent(ends[i].first, ends[i].second)) report.unserved.push_back(requests[i].name);
    return report.unserved.empty();
  };
  auto uniformPose = [&] {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i) p[i] = bounds.low[i] + u(rng) * (bounds.high[i] - bounds.low[i]);
    return geometry::makePose(p, Eigen::Quaterniond(Eigen::Vector4d(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized()));
  };
  // The missing arc across a fixture's surface: the ring's tangent at the gap along the
  // surface normal, its gap point just under the surface, turned at random about the normal.
  auto straddlePose = [&] {
    auto [p, n] = surface.sample(rng);
    const Eigen::Vector3d gap_point = p - n * (u(rng) * 0.004) + 0.001 * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d yr = u(rng) < 0.5 ? n : Eigen::Vector3d(-n);
    const Eigen::Vector3d xr = unitAround(yr, 2 * std::numbers::pi * u(rng));
    Eigen::Matrix3d rot;
    rot.col(0) = xr;
    rot.col(1) = yr;
    rot.col(2) = xr.cross(yr);
    geometry::Pose pose = geometry::Pose::Identity();
    pose.linear() = rot;
    pose.translation() = gap_point - R * xr;
    return pose;
  };
  // Near a vertex: a Gaussian step, or a roll about the ring's own axis (its symmetry: the
  // ring then takes almost the same space, so threaded configurations stay threaded).
  // Vertices of the components that hold an unserved start or goal: growing from the ends.
  std::vector<std::size_t> frontier;
  auto refreshFrontier = [&] {
    frontier.clear();
    std::vector<std::size_t> roots;
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (!roadmap.sameComponent(ends[i].first, ends[i].second)) {
        roots.push_back(roadmap.component(ends[i].first));
        roots.push_back(roadmap.component(ends[i].second));
      }
    for (std::size_t v = 0; v < roadmap.vertices().size(); ++v)
      if (std::find(roots.begin(), roots.end(), roadmap.component(v)) != roots.end()) frontier.push_back(v);
  };
  auto perturbedPose = [&] {
    std::size_t base_vertex;
    if (!frontier.empty() && u(rng) < settings.frontier_share) {
      std::uniform_int_distribution<std::size_t> pick(0, frontier.size() - 1);
      base_vertex = frontier[pick(rng)];
    } else {
      std::uniform_int_distribution<std::size_t> pick(0, roadmap.vertices().size() - 1);
      base_vertex = pick(rng);
    }
    const geometry::Pose base = roadmap.vertices()[base_vertex].pose;
    if (u(rng) < 0.5) {
      const Eigen::Vector3d axis = base.linear().col(2);
      geometry::Pose rolled = base;
      rolled.linear() = Eigen::AngleAxisd((u(rng) - 0.5) * std::numbers::pi, axis) * base.linear();
      return rolled;
    }
    // Small steps thread the passages; large ones cross open space in few vertices.
    const double scale = u(rng) < 0.5 ? 1.0 : 10.0;
    const Eigen::Vector3d w(gauss(rng), gauss(rng), gauss(rng));
    geometry::Pose moved = base;
    moved.translation() += scale * settings.sigma_position * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    moved.linear() = Eigen::AngleAxisd(scale * settings.sigma_angle * w.norm(), w.normalized()) * base.linear();
    return moved;
  };

  report.served = served();
  refreshFrontier();
  while (!report.served && elapsed() < settings.time_limit) {
    for (std::size_t k = 0; k < settings.check_every && elapsed() < settings.time_limit; ++k) {
      const double which = u(rng);
      const geometry::Pose pose = which < settings.straddle_share && !surface.empty() ? straddlePose()
                                  : which < settings.straddle_share + settings.perturb_share ? perturbedPose()
                                                                                              : uniformPose();
      if (!space.inBounds(pose) || !space.isValid(pose)) continue;
      // Keep a sample only when it links to something or opens a new region (sparse roadmap).
      const auto near = linkableVertices(roadmap, space, pose, settings.radius, settings.max_neighbors);
      ++report.samples;
      bool joins_components = near.empty();
      for (std::size_t i = 1; i < near.size() && !joins_components; ++i)
        joins_components = !roadmap.sameComponent(near[0], near[i]);
      if (!joins_components && !near.empty() && u(rng) > 0.1) continue;
      const std::size_t v = roadmap.addVertex(pose);
      for (auto q : near) roadmap.addEdge(v, q, roadmap.distance(pose, roadmap.vertices()[q].pose));
      if (!near.empty() && std::find(frontier.begin(), frontier.end(), near[0]) != frontier.end()) frontier.push_back(v);
    }
    // Bridge each unserved request's two components with a short planner call between a
    // random vertex of one and the nearest of the other (GrowRoadmap's RunPlanner, automated).
    for (std::size_t i = 0; i < requests.size() && settings.bridge_time > 0 && elapsed() < settings.time_limit; ++i) {
      if (roadmap.sameComponent(ends[i].first, ends[i].second)) continue;
      std::vector<std::size_t> from, to;
      for (std::size_t v = 0; v < roadmap.vertices().size(); ++v) {
        if (roadmap.sameComponent(v, ends[i].first)) from.push_back(v);
        else if (roadmap.sameComponent(v, ends[i].second)) to.push_back(v);
      }
      const std::size_t a = from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
      std::size_t b = to.front();
      for (auto v : to)
        if (roadmap.distance(roadmap.vertices()[a].pose, roadmap.vertices()[v].pose) <
            roadmap.distance(roadmap.vertices()[a].pose, roadmap.vertices()[b].pose))
          b = v;
      const auto found = planSingleQuery(space, "rrtconnect", roadmap.vertices()[a].pose, roadmap.vertices()[b].pose,
                                         std::min(settings.bridge_time, settings.time_limit - elapsed()), true);
      if (!found.solved) continue;
      std::size_t previous = a;
      for (std::size_t k = 1; k + 1 < found.path.size(); ++k) {
        const std::size_t v = roadmap.addVertex(found.path[k]);
        roadmap.addEdge(previous, v, roadmap.distance(roadmap.vertices()[previous].pose, found.path[k]));
        previous = v;
      }
      roadmap.addEdge(previous, b, roadmap.distance(roadmap.vertices()[previous].pose, roadmap.vertices()[b].pose));
    }
    report.served = served();
    refreshFrontier();
    report.time_s = elapsed();
    report.vertices = roadmap.vertices().size();
    report.edges = roadmap.edges().size();
    if (progress) progress(report);
  }
  report.time_s = elapsed();
  report.vertices = roadmap.vertices().size();
  report.edges = roadmap.edges().size();
  return report;
}

}  // namespace tangle::object_planning
