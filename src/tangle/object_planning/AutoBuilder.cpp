#include "tangle/object_planning/AutoBuilder.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/object_planning/RingThreading.h"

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

scene::Scene withPaddedRing(const scene::Scene& scene, double padding) {
  const auto* ring = std::get_if<collision::SplitRing>(&scene.object.shape.shape);
  if (ring == nullptr) throw std::invalid_argument("withPaddedRing: the object is not a split ring");
  scene::Scene padded = scene;
  geometry::RingParams params = ring->params;
  params.minor_radius += padding;
  padded.object.shape.shape = collision::makeSplitRing(params);
  padded.object.shape.ring = params;
  return padded;
}

AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, const ObjectSpace& space, const ObjectSpace& certify,
                                          const scene::Scene& scene, const std::vector<ServeRequest>& requests,
                                          const AutoBuildSettings& settings,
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
  const RingThreading crossings(scene, ring->params);
  const auto& bounds = space.spaceInformation()->getStateSpace()->as<ompl::base::SE3StateSpace>()->getBounds();

  AutoBuildReport report;
  // Every edge kept is certified at a finer resolution than the search's, with the ring a
  // little thicker: a discrete check at 2 mm can step over a graze of the 4 mm card (found:
  // an edge through 0.8 mm of card that the 2 mm check passed and the independent check at
  // 0.5 mm did not), and the exact test and the independent check's meshes disagree about
  // poses within ~0.015 mm of touching (found: a vertex). A builder that keeps thousands of
  // edges in the passages meets both.
  auto link = [&](std::size_t a, std::size_t b) {
    const auto& pa = roadmap.vertices()[a].pose;
    const auto& pb = roadmap.vertices()[b].pose;
    if (!certify.isValid(pa) || !certify.checkMotion(pa, pb, settings.certify_resolution).valid) {
      ++report.edges_refused;
      return false;
    }
    return roadmap.addEdge(a, b, roadmap.distance(pa, pb));
  };

  // The problems' own starts and goals are the seeds: no person's key configurations.
  std::vector<std::pair<std::size_t, std::size_t>> ends;
  for (const auto& r : requests)
    for (const auto* end : {&r.start, &r.goal}) {
      const char* which = end == &r.start ? "start" : "goal";
      if (const auto hit = space.contactAt(*end); !hit.empty())
        throw std::invalid_argument("automatic builder: the " + std::string(which) + " of '" + r.name + "' is in collision with '" + hit + "'");
      if (const auto hit = certify.contactAt(*end); !hit.empty())
        throw std::invalid_argument("automatic builder: the " + std::string(which) + " of '" + r.name + "' is within the certifying padding (" +
                                    std::to_string(settings.certify_padding * 1e3) + " mm) of '" + hit + "': nothing linked to it could be certified");
    }
  for (const auto& r : requests) {
    const std::size_t s = roadmap.addVertex(r.start, r.name + ":start");
    for (auto q : linkableVertices(roadmap, space, r.start, settings.radius, settings.max_neighbors))
      if (q != s) link(s, q);
    const std::size_t g = roadmap.addVertex(r.goal, r.name + ":goal");
    for (auto q : linkableVertices(roadmap, space, r.goal, settings.radius, settings.max_neighbors))
      if (q != g) link(g, q);
    ends.emplace_back(s, g);
  }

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
  // Each such component gets the same share, however large (the end trapped in a small
  // component is where the way out must be found, not the open space the other end may have
  // joined), and within it a vertex gets weight 1 / (1 + its edges), PRM's expansion step
  // (Kavraki et al. 1996): the few vertices inside a passage, not the many in open space.
  std::vector<std::size_t> frontier;
  std::vector<double> frontier_weight;  // cumulative
  std::map<std::size_t, double> component_scale;  // root -> 1 / (sum of its vertices' weights)
  auto addToFrontier = [&](std::size_t v, double scale) {
    frontier.push_back(v);
    frontier_weight.push_back((frontier_weight.empty() ? 0.0 : frontier_weight.back()) +
                              scale / (1.0 + static_cast<double>(roadmap.adjacent(v).size())));
  };
  auto refreshFrontier = [&] {
    frontier.clear();
    frontier_weight.clear();
    component_scale.clear();
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (!roadmap.sameComponent(ends[i].first, ends[i].second)) {
        component_scale[roadmap.component(ends[i].first)] = 0.0;
        component_scale[roadmap.component(ends[i].second)] = 0.0;
      }
    std::vector<std::size_t> members;
    for (std::size_t v = 0; v < roadmap.vertices().size(); ++v)
      if (auto it = component_scale.find(roadmap.component(v)); it != component_scale.end()) {
        it->second += 1.0 / (1.0 + static_cast<double>(roadmap.adjacent(v).size()));
        members.push_back(v);
      }
    for (auto& [root, sum] : component_scale) sum = 1.0 / sum;
    for (auto v : members) addToFrontier(v, component_scale.at(roadmap.component(v)));
  };
  // The share of a new vertex linked to `v`: its component's, if that is on the frontier.
  auto frontierScale = [&](std::size_t v) {
    const auto it = component_scale.find(roadmap.component(v));
    return it == component_scale.end() ? 0.0 : it->second;
  };
  auto pickBase = [&] {
    if (!frontier.empty() && u(rng) < settings.frontier_share) {
      const double pick = u(rng) * frontier_weight.back();
      return frontier[static_cast<std::size_t>(std::lower_bound(frontier_weight.begin(), frontier_weight.end(), pick) -
                                               frontier_weight.begin())];
    }
    return std::uniform_int_distribution<std::size_t>(0, roadmap.vertices().size() - 1)(rng);
  };
  auto perturbedPose = [&] {
    const geometry::Pose base = roadmap.vertices()[pickBase()].pose;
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
    return crossings.empty() ? moved : crossings.keepGapOnCrossing(base, moved);
  };

  // A walk from a vertex (the random-bounce walk of PRM's expansion step, but straight): one
  // small step, drawn once, taken again and again while the object stays free, so the walk
  // goes as far as the passage lets it instead of diffusing about its start. A step is either
  // a Gaussian twist, with the gap kept on its crossing of the card (so a walk slides the gap
  // along the card), or a roll about the ring's own axis, which moves only the gap (how the
  // gap gets from one crossing to the other, CenterHook's way out). A vertex is placed where
  // the straight motion from the last placed one stops being free, and at the walk's end.
  auto walk = [&] {
    std::size_t anchor = pickBase();
    const double scale = frontierScale(anchor);
    geometry::Pose current = roadmap.vertices()[anchor].pose;
    const bool roll = u(rng) < settings.walk_roll_share;
    const double roll_angle = (u(rng) < 0.5 ? 1 : -1) * settings.walk_roll_step;
    const double sp = settings.walk_step * settings.sigma_position, sa = settings.walk_step * settings.sigma_angle;
    const Eigen::Vector3d dp = sp * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    const Eigen::Vector3d w = sa * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    // A threaded ring walks in its crossings' numbers (each crossing slides over the plate,
    // the plane tilts, the gap stays on its crossing or moves along the ring): the passages
    // are wide there and narrow in SE(3)'s own coordinates.
    auto threaded = crossings.empty() ? std::nullopt : crossings.threading(current);
    const int gap_at = threaded ? crossings.gapAt(*threaded) : -1;
    const double gap_offset = !threaded         ? 0.0
                              : gap_at == 1     ? threaded->gap_from_a - ringAngleBetween(threaded->a, threaded->b, R)
                                                : threaded->gap_from_a;
    const Eigen::Vector2d da = sp * Eigen::Vector2d(gauss(rng), gauss(rng)), db = sp * Eigen::Vector2d(gauss(rng), gauss(rng));
    const double dtilt = sa * gauss(rng), dgap = sa * gauss(rng);
    auto step = [&](const geometry::Pose& from) -> std::optional<geometry::Pose> {
      geometry::Pose to = from;
      if (roll) {
        to.linear() = Eigen::AngleAxisd(roll_angle, from.linear().col(2)) * from.linear();
        return to;
      }
      if (threaded) {
        auto& t = *threaded;
        t.a += da;
        t.b += db;
        t.tilt += dtilt;
        const double c = (t.b - t.a).norm();
        if (c < 1e-3 || c > 2 * R) return std::nullopt;
        t.gap_from_a = gap_at == 0 ? gap_offset : gap_at == 1 ? ringAngleBetween(t.a, t.b, R) + gap_offset : t.gap_from_a + dgap;
        return crossings.pose(t);
      }
      to.translation() += dp;
      if (w.norm() > 0) to.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()) * from.linear();
      return to;
    };
    auto place = [&](const geometry::Pose& pose) {
      const auto near = linkableVertices(roadmap, space, pose, settings.radius, settings.max_neighbors);
      const std::size_t v = roadmap.addVertex(pose);
      link(anchor, v);
      for (auto q : near)
        if (q != anchor) link(v, q);
      if (scale > 0) addToFrontier(v, scale);
      anchor = v;
    };
    bool moved = false;
    for (std::size_t k = 0; k < settings.walk_steps; ++k) {
      const auto next = step(current);
      ++report.samples;
      if (!next || !space.inBounds(*next) || !space.isValid(*next) || !space.checkMotion(current, *next).valid) break;
      if (moved && !space.checkMotion(roadmap.vertices()[anchor].pose, *next).valid) place(current);
      current = *next;
      moved = true;
    }
    if (moved) place(current);
  };

  report.served = served();
  refreshFrontier();
  while (!report.served && elapsed() < settings.time_limit) {
    for (std::size_t k = 0; k < settings.check_every && elapsed() < settings.time_limit; ++k) {
      const double which = u(rng);
      if (which < settings.walk_share) {
        walk();
        continue;
      }
      const double straddle = surface.empty() ? 0.0 : settings.straddle_share;
      const double crossing = crossings.empty() ? 0.0 : settings.crossing_share;
      const double at = which - settings.walk_share;
      const geometry::Pose pose = at < straddle                                     ? straddlePose()
                                  : at < straddle + crossing                        ? crossings.sample(rng)
                                  : at < straddle + crossing + settings.perturb_share ? perturbedPose()
                                                                                      : uniformPose();
      if (!space.inBounds(pose) || !space.isValid(pose)) continue;
      // Keep a sample when it opens a new region, joins components, or links to only a few
      // vertices (it extends a passage); in open space keep one in ten (sparse roadmap).
      const auto near = linkableVertices(roadmap, space, pose, settings.radius, settings.max_neighbors);
      ++report.samples;
      bool joins_components = near.empty();
      for (std::size_t i = 1; i < near.size() && !joins_components; ++i)
        joins_components = !roadmap.sameComponent(near[0], near[i]);
      if (!joins_components && near.size() > settings.passage_links && u(rng) > 0.1) continue;
      const double scale = near.empty() ? 0.0 : frontierScale(near[0]);
      const std::size_t v = roadmap.addVertex(pose);
      for (auto q : near) link(v, q);
      if (scale > 0) addToFrontier(v, scale);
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
        link(previous, v);
        previous = v;
      }
      link(previous, b);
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
