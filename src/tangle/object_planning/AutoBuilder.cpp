#include "tangle/object_planning/AutoBuilder.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <random>
#include <stdexcept>

#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/Planners.h"

namespace tangle::object_planning {

PassageSampling choosePassageSampling(const scene::Scene& scene, const AutoBuildSettings& settings) {
  if (settings.sampling == "general") return generalPassageSampling(scene, settings.scales, settings.general);
  if (settings.sampling != "auto")
    throw std::invalid_argument("unknown sampling '" + settings.sampling + "' (auto or general)");
  if (auto declared = declaredPassageSampling(scene, settings.scales, settings.sampler_parameters)) return *declared;
  return generalPassageSampling(scene, settings.scales, settings.general);
}

AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, ObjectSpace& space, ObjectSpace& certify,
                                          const scene::Scene& scene, const std::vector<ServeRequest>& requests,
                                          const AutoBuildSettings& settings,
                                          const std::function<void(const AutoBuildReport&)>& progress) {
  const PassageSampling sampling = choosePassageSampling(scene, settings);
  const auto uniform = uniformSampler();
  double shares = settings.walk_share;
  for (const auto& weighted : sampling.samplers) {
    if (!(weighted.share >= 0))
      throw std::invalid_argument(std::string("automatic builder: the share of the ") + weighted.sampler->name() +
                                  " sampler is negative");
    shares += weighted.share;
  }
  if (!(settings.walk_share >= 0) || shares > 1 + 1e-9)
    throw std::invalid_argument("automatic builder: the walk and sampler shares add up to " + std::to_string(shares) +
                                " (at most 1; the rest is uniform sampling)");
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  const auto cancelled = [&] { return settings.cancel != nullptr && settings.cancel->load(); };
  auto running = [&] { return elapsed() < settings.time_limit && !cancelled(); };
  std::mt19937 rng(settings.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);

  AutoBuildReport report;
  report.sampling = sampling.name;
  // Every edge kept is certified at a finer resolution than the search's, with the object a
  // little thicker: a discrete check at 2 mm can step over a graze of a thin fixture (found:
  // an edge through 0.8 mm of a 4 mm plate that the 2 mm check passed and the independent
  // check at 0.5 mm did not), and exact tests and the independent check's meshes disagree
  // about poses within ~0.015 mm of touching (found: a vertex). A builder that keeps
  // thousands of edges in the passages meets both.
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
        throw std::invalid_argument("automatic builder: the " + std::string(which) + " of '" + r.name +
                                    "' is in collision with '" + hit + "'");
      if (const auto hit = certify.contactAt(*end); !hit.empty())
        throw std::invalid_argument("automatic builder: the " + std::string(which) + " of '" + r.name +
                                    "' is within the certifying padding (" +
                                    std::to_string(settings.certify_padding * 1e3) + " mm) of '" + hit +
                                    "': nothing linked to it could be certified");
    }
  for (const auto& r : requests) {
    const std::size_t s = roadmap.addVertex(r.start, r.name + ":start");
    roadmap.attach(s, r.start_frame, r.start_local);
    for (auto q : linkableVertices(roadmap, space, r.start, settings.radius, settings.max_neighbors))
      if (q != s) link(s, q);
    const std::size_t g = roadmap.addVertex(r.goal, r.name + ":goal");
    roadmap.attach(g, r.goal_frame, r.goal_local);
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
  // Vertices of the components that hold an unserved start or goal: growing from the ends.
  // Each such component gets the same share, however large (the end trapped in a small
  // component is where the way out must be found, not the open space the other end may have
  // joined), and within it a vertex gets weight 1 / (1 + its edges), PRM's expansion step
  // (Kavraki et al. 1996): the few vertices inside a passage, not the many in open space.
  std::vector<std::size_t> frontier;
  std::vector<double> frontier_weight;            // cumulative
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
  const SamplingContext context{roadmap, space, pickBase};

  // A walk from a vertex (the random-bounce walk of PRM's expansion step, but straight): one
  // small step, drawn once, taken again and again while the object stays free, so the walk
  // goes as far as the passage lets it instead of diffusing about its start. The walk model
  // says what a step is (a plug-in's: in its own coordinates). A vertex is placed
  // where the straight motion from the last placed one stops being free, and at the walk's end.
  auto walk = [&] {
    std::size_t anchor = pickBase();
    const double scale = frontierScale(anchor);
    geometry::Pose current = roadmap.vertices()[anchor].pose;
    const WalkStep step = sampling.walk->start(current, rng);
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
  while (!report.served && running()) {
    for (std::size_t k = 0; k < settings.check_every && running(); ++k) {
      const double which = u(rng);
      if (which < settings.walk_share) {
        walk();
        continue;
      }
      // Each sampler by its share, the rest uniform.
      double at = which - settings.walk_share;
      const PoseSampler* sampler = uniform.get();
      for (const auto& weighted : sampling.samplers) {
        if (at < weighted.share) {
          sampler = weighted.sampler.get();
          break;
        }
        at -= weighted.share;
      }
      const auto candidate = sampler->sample(rng, context);
      if (!candidate) continue;
      const geometry::Pose& pose = *candidate;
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
    for (std::size_t i = 0; i < requests.size() && settings.bridge_time > 0 && running(); ++i) {
      if (roadmap.sameComponent(ends[i].first, ends[i].second)) continue;
      std::vector<std::size_t> from, to;
      for (std::size_t v = 0; v < roadmap.vertices().size(); ++v) {
        if (roadmap.sameComponent(v, ends[i].first))
          from.push_back(v);
        else if (roadmap.sameComponent(v, ends[i].second))
          to.push_back(v);
      }
      const std::size_t a = from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
      std::size_t b = to.front();
      for (auto v : to)
        if (roadmap.distance(roadmap.vertices()[a].pose, roadmap.vertices()[v].pose) <
            roadmap.distance(roadmap.vertices()[a].pose, roadmap.vertices()[b].pose))
          b = v;
      const auto found = planSingleQuery(space, "rrtconnect", roadmap.vertices()[a].pose, roadmap.vertices()[b].pose,
                                         std::min(settings.bridge_time, settings.time_limit - elapsed()), true,
                                         settings.bridge_iterations);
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
