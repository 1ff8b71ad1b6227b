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

namespace {

// The walk and the samplers' shares are at most 1 together (the rest is uniform sampling).
void checkShares(const PassageSampling& sampling, double walk_share) {
  double shares = walk_share;
  for (const auto& weighted : sampling.samplers) {
    if (!(weighted.share >= 0))
      throw std::invalid_argument(std::string("automatic builder: the share of the ") + weighted.sampler->name() +
                                  " sampler is negative");
    shares += weighted.share;
  }
  if (!(walk_share >= 0) || shares > 1 + 1e-9)
    throw std::invalid_argument("automatic builder: the walk and sampler shares add up to " + std::to_string(shares) +
                                " (at most 1; the rest is uniform sampling)");
}

// One build: the roadmap grown from the requests' ends by walks, the samplers and bridges, one
// RNG for all its draws.
class Builder {
 public:
  Builder(Roadmap& roadmap, ObjectSpace& space, ObjectSpace& certify, const std::vector<ServeRequest>& requests,
          const AutoBuildSettings& settings, PassageSampling sampling)
      : roadmap_(roadmap),
        space_(space),
        certify_(certify),
        requests_(requests),
        settings_(settings),
        sampling_(std::move(sampling)),
        uniform_(uniformSampler()),
        t0_(std::chrono::steady_clock::now()),
        rng_(settings.seed) {
    report_.sampling = sampling_.name;
  }

  AutoBuildReport run(const std::function<void(const AutoBuildReport&)>& progress) {
    seedEnds();
    report_.served = served();
    refreshFrontier();
    const SamplingContext context{roadmap_, space_, [this] { return pickBase(); }};
    while (!report_.served && running()) {
      for (std::size_t k = 0; k < settings_.check_every && running(); ++k) sampleOnce(context);
      bridgeUnserved();
      report_.served = served();
      refreshFrontier();
      measure();
      if (progress) progress(report_);
    }
    measure();
    return report_;
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  bool running() const {
    return elapsed() < settings_.time_limit && !(settings_.cancel != nullptr && settings_.cancel->load());
  }
  void measure() {
    report_.time_s = elapsed();
    report_.vertices = roadmap_.vertices().size();
    report_.edges = roadmap_.edges().size();
  }

  // Every edge kept is certified at a finer resolution than the search's, with the object a
  // little thicker: a discrete check at 2 mm can step over a graze of a thin fixture (found:
  // an edge through 0.8 mm of a 4 mm plate that the 2 mm check passed and the independent
  // check at 0.5 mm did not), and exact tests and the independent check's meshes disagree
  // about poses within ~0.015 mm of touching (found: a vertex). A builder that keeps
  // thousands of edges in the passages meets both.
  bool link(std::size_t a, std::size_t b) {
    const auto& pa = roadmap_.vertices()[a].pose;
    const auto& pb = roadmap_.vertices()[b].pose;
    if (!certify_.isValid(pa) || !certify_.checkMotion(pa, pb, settings_.certify_resolution).valid) {
      ++report_.edges_refused;
      return false;
    }
    return roadmap_.addEdge(a, b, roadmap_.distance(pa, pb));
  }

  // The problems' own starts and goals are the seeds: no person's key configurations.
  void seedEnds() {
    for (const auto& r : requests_)
      for (const auto* end : {&r.start, &r.goal}) {
        const char* which = end == &r.start ? "start" : "goal";
        if (const auto hit = space_.contactAt(*end); !hit.empty())
          throw std::invalid_argument("automatic builder: the " + std::string(which) + " of '" + r.name +
                                      "' is in collision with '" + hit + "'");
        if (const auto hit = certify_.contactAt(*end); !hit.empty())
          throw std::invalid_argument("automatic builder: the " + std::string(which) + " of '" + r.name +
                                      "' is within the certifying padding (" +
                                      std::to_string(settings_.certify_padding * 1e3) + " mm) of '" + hit +
                                      "': nothing linked to it could be certified");
      }
    for (const auto& r : requests_) {
      const std::size_t s = roadmap_.addVertex(r.start, r.name + ":start", VertexSource::Builder);
      roadmap_.attach(s, r.start_frame, r.start_local);
      for (auto q : linkableVertices(roadmap_, space_, r.start, settings_.radius, settings_.max_neighbors))
        if (q != s) link(s, q);
      const std::size_t g = roadmap_.addVertex(r.goal, r.name + ":goal", VertexSource::Builder);
      roadmap_.attach(g, r.goal_frame, r.goal_local);
      for (auto q : linkableVertices(roadmap_, space_, r.goal, settings_.radius, settings_.max_neighbors))
        if (q != g) link(g, q);
      ends_.emplace_back(s, g);
    }
  }

  bool served() {
    report_.unserved.clear();
    for (std::size_t i = 0; i < requests_.size(); ++i)
      if (!roadmap_.sameComponent(ends_[i].first, ends_[i].second)) report_.unserved.push_back(requests_[i].name);
    return report_.unserved.empty();
  }

  // Vertices of the components that hold an unserved start or goal: growing from the ends.
  // Each such component gets the same share, however large (the end trapped in a small
  // component is where the way out must be found, not the open space the other end may have
  // joined), and within it a vertex gets weight 1 / (1 + its edges), PRM's expansion step
  // (Kavraki et al. 1996): the few vertices inside a passage, not the many in open space.
  void addToFrontier(std::size_t v, double scale) {
    frontier_.push_back(v);
    frontier_weight_.push_back((frontier_weight_.empty() ? 0.0 : frontier_weight_.back()) +
                               scale / (1.0 + static_cast<double>(roadmap_.adjacent(v).size())));
  }
  void refreshFrontier() {
    frontier_.clear();
    frontier_weight_.clear();
    component_scale_.clear();
    for (std::size_t i = 0; i < requests_.size(); ++i)
      if (!roadmap_.sameComponent(ends_[i].first, ends_[i].second)) {
        component_scale_[roadmap_.component(ends_[i].first)] = 0.0;
        component_scale_[roadmap_.component(ends_[i].second)] = 0.0;
      }
    std::vector<std::size_t> members;
    for (std::size_t v = 0; v < roadmap_.vertices().size(); ++v)
      if (auto it = component_scale_.find(roadmap_.component(v)); it != component_scale_.end()) {
        it->second += 1.0 / (1.0 + static_cast<double>(roadmap_.adjacent(v).size()));
        members.push_back(v);
      }
    for (auto& [root, sum] : component_scale_) sum = 1.0 / sum;
    for (auto v : members) addToFrontier(v, component_scale_.at(roadmap_.component(v)));
  }
  // The share of a new vertex linked to `v`: its component's, if that is on the frontier.
  double frontierScale(std::size_t v) const {
    const auto it = component_scale_.find(roadmap_.component(v));
    return it == component_scale_.end() ? 0.0 : it->second;
  }
  std::size_t pickBase() {
    if (!frontier_.empty() && u_(rng_) < settings_.frontier_share) {
      const double pick = u_(rng_) * frontier_weight_.back();
      return frontier_[static_cast<std::size_t>(
          std::lower_bound(frontier_weight_.begin(), frontier_weight_.end(), pick) - frontier_weight_.begin())];
    }
    return std::uniform_int_distribution<std::size_t>(0, roadmap_.vertices().size() - 1)(rng_);
  }

  // A walk from a vertex (the random-bounce walk of PRM's expansion step, but straight): one
  // small step, drawn once, taken again and again while the object stays free, so the walk
  // goes as far as the passage lets it instead of diffusing about its start. The walk model
  // says what a step is (a plug-in's: in its own coordinates). A vertex is placed where the
  // straight motion from the last placed one stops being free, and at the walk's end.
  void walk() {
    std::size_t anchor = pickBase();
    const double scale = frontierScale(anchor);
    geometry::Pose current = roadmap_.vertices()[anchor].pose;
    const WalkStep step = sampling_.walk->start(current, rng_);
    auto place = [&](const geometry::Pose& pose) {
      const auto near = linkableVertices(roadmap_, space_, pose, settings_.radius, settings_.max_neighbors);
      const std::size_t v = roadmap_.addVertex(pose, {}, VertexSource::Builder);
      link(anchor, v);
      for (auto q : near)
        if (q != anchor) link(v, q);
      if (scale > 0) addToFrontier(v, scale);
      anchor = v;
    };
    bool moved = false;
    for (std::size_t k = 0; k < settings_.walk_steps; ++k) {
      const auto next = step(current);
      ++report_.samples;
      if (!next || !space_.inBounds(*next) || !space_.isValid(*next) || !space_.checkMotion(current, *next).valid)
        break;
      if (moved && !space_.checkMotion(roadmap_.vertices()[anchor].pose, *next).valid) place(current);
      current = *next;
      moved = true;
    }
    if (moved) place(current);
  }

  // One draw: a walk by its share, else each sampler by its share, the rest uniform. A sample
  // is kept when it opens a new region, joins components, or links to only a few vertices (it
  // extends a passage); in open space one in ten (a sparse roadmap).
  void sampleOnce(const SamplingContext& context) {
    const double which = u_(rng_);
    if (which < settings_.walk_share) {
      walk();
      return;
    }
    double at = which - settings_.walk_share;
    const PoseSampler* sampler = uniform_.get();
    for (const auto& weighted : sampling_.samplers) {
      if (at < weighted.share) {
        sampler = weighted.sampler.get();
        break;
      }
      at -= weighted.share;
    }
    const auto candidate = sampler->sample(rng_, context);
    if (!candidate) return;
    const geometry::Pose& pose = *candidate;
    if (!space_.inBounds(pose) || !space_.isValid(pose)) return;
    const auto near = linkableVertices(roadmap_, space_, pose, settings_.radius, settings_.max_neighbors);
    ++report_.samples;
    bool joins_components = near.empty();
    for (std::size_t i = 1; i < near.size() && !joins_components; ++i)
      joins_components = !roadmap_.sameComponent(near[0], near[i]);
    if (!joins_components && near.size() > settings_.passage_links && u_(rng_) > settings_.crowded_keep) return;
    const double scale = near.empty() ? 0.0 : frontierScale(near[0]);
    const std::size_t v = roadmap_.addVertex(pose, {}, VertexSource::Builder);
    for (auto q : near) link(v, q);
    if (scale > 0) addToFrontier(v, scale);
  }

  // Bridge each unserved request's two components with a short planner call between a random
  // vertex of one and the nearest of the other (GrowRoadmap's RunPlanner, automated).
  void bridgeUnserved() {
    for (std::size_t i = 0; i < requests_.size() && settings_.bridge_time > 0 && running(); ++i) {
      if (roadmap_.sameComponent(ends_[i].first, ends_[i].second)) continue;
      std::vector<std::size_t> from, to;
      for (std::size_t v = 0; v < roadmap_.vertices().size(); ++v) {
        if (roadmap_.sameComponent(v, ends_[i].first))
          from.push_back(v);
        else if (roadmap_.sameComponent(v, ends_[i].second))
          to.push_back(v);
      }
      const std::size_t a = from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng_)];
      std::size_t b = to.front();
      for (auto v : to)
        if (roadmap_.distance(roadmap_.vertices()[a].pose, roadmap_.vertices()[v].pose) <
            roadmap_.distance(roadmap_.vertices()[a].pose, roadmap_.vertices()[b].pose))
          b = v;
      const auto found = planSingleQuery(space_, "rrtconnect", roadmap_.vertices()[a].pose, roadmap_.vertices()[b].pose,
                                         std::min(settings_.bridge_time, settings_.time_limit - elapsed()), true,
                                         settings_.bridge_iterations);
      if (!found.solved) continue;
      std::size_t previous = a;
      for (std::size_t k = 1; k + 1 < found.path.size(); ++k) {
        const std::size_t v = roadmap_.addVertex(found.path[k], {}, VertexSource::Builder);
        link(previous, v);
        previous = v;
      }
      link(previous, b);
    }
  }

  Roadmap& roadmap_;
  ObjectSpace& space_;
  ObjectSpace& certify_;
  const std::vector<ServeRequest>& requests_;
  const AutoBuildSettings& settings_;
  const PassageSampling sampling_;
  const std::shared_ptr<const PoseSampler> uniform_;
  const std::chrono::steady_clock::time_point t0_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
  AutoBuildReport report_;
  std::vector<std::pair<std::size_t, std::size_t>> ends_;  // per request: its start's and goal's vertices
  std::vector<std::size_t> frontier_;
  std::vector<double> frontier_weight_;            // cumulative
  std::map<std::size_t, double> component_scale_;  // root -> 1 / (sum of its vertices' weights)
};

}  // namespace

AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, ObjectSpace& space, ObjectSpace& certify,
                                          const scene::Scene& scene, const std::vector<ServeRequest>& requests,
                                          const AutoBuildSettings& settings,
                                          const std::function<void(const AutoBuildReport&)>& progress) {
  PassageSampling sampling = choosePassageSampling(scene, settings);
  checkShares(sampling, settings.walk_share);
  return Builder(roadmap, space, certify, requests, settings, std::move(sampling)).run(progress);
}

}  // namespace tangle::object_planning
