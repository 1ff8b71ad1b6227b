#include "tangle/object_planning/RoadmapQuery.h"

#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <stdexcept>

#include "tangle/object_planning/AutoBuilder.h"
#include "tangle/object_planning/FitRoadmap.h"
#include "tangle/object_planning/GrowRoadmap.h"
#include "tangle/object_planning/Planners.h"
#include "tangle/util/Format.h"

namespace tangle::object_planning {

void QueryResult::addCounts(const QueryResult& other) {
  edges_checked += other.edges_checked;
  edges_invalidated += other.edges_invalidated;
  edges_repaired += other.edges_repaired;
  bridges_tried += other.bridges_tried;
  bridges_planned += other.bridges_planned;
  links_planned += other.links_planned;
  grew = grew || other.grew;
  vertices_grown += other.vertices_grown;
  grow_time_s += other.grow_time_s;
}

const char* toString(QueryStatus status) {
  switch (status) {
    case QueryStatus::Success:
      return "success";
    case QueryStatus::InvalidStart:
      return "invalid_start";
    case QueryStatus::InvalidGoal:
      return "invalid_goal";
    case QueryStatus::StartNotLinked:
      return "start_not_linked";
    case QueryStatus::GoalNotLinked:
      return "goal_not_linked";
    case QueryStatus::NoPath:
      return "no_path";
    case QueryStatus::Timeout:
      return "timeout";
  }
  return "unknown";
}

void requireRoadmapFor(const Roadmap& roadmap, const scene::Scene& scene) {
  if (const auto why = roadmapStaleness(roadmap, scene); !why.empty())
    throw std::invalid_argument("the roadmap is stale for this scene: " + why +
                                " (fitRoadmap revalidates it in memory; tangle roadmap revalidate writes it)");
}

RoadmapQuery::RoadmapQuery(std::shared_ptr<const Roadmap> roadmap, const scene::Scene& scene, ObjectSpaceSettings space)
    : roadmap_(std::move(roadmap)) {
  space.resolution = roadmap_->provenance().resolution;
  requireRoadmapFor(*roadmap_, scene);
  full_ = std::make_unique<ObjectSpace>(scene, Obstacles::All, space);
  others_ = std::make_unique<ObjectSpace>(scene, Obstacles::NonFixtures, space);
  // Vertices attached to another obstacle's frame (a goal on the table) go where that
  // obstacle is in this scene; they and their edges are then checked against everything.
  const geometry::Pose to_reference = scene.referencePose().inverse(Eigen::Isometry);
  std::shared_ptr<Roadmap> placed;
  moved_.assign(roadmap_->vertices().size(), false);
  for (std::size_t v = 0; v < roadmap_->vertices().size(); ++v) {
    const auto& vertex = roadmap_->vertices()[v];
    if (vertex.frame.empty()) continue;
    geometry::Pose frame;
    try {
      frame = scene.framePose(vertex.frame);
    } catch (const std::out_of_range&) {
      throw std::invalid_argument(
          "roadmap vertex " + std::to_string(v) + (vertex.label.empty() ? "" : " ('" + vertex.label + "')") +
          " belongs to the frame of '" + vertex.frame + "', which scene " + scene.name + " does not have");
    }
    const geometry::Pose here = to_reference * frame * vertex.local;
    if (roadmap_->distance(here, vertex.pose) < 1e-9) continue;
    if (!placed) placed = std::make_shared<Roadmap>(*roadmap_);
    placed->moveVertex(v, here);
    moved_[v] = true;
  }
  if (placed) roadmap_ = std::move(placed);
  stored_ = roadmap_;
  stored_moved_ = moved_;
  scene_ = std::make_shared<const scene::Scene>(scene);
  forget();
}

RoadmapQuery::~RoadmapQuery() = default;

void RoadmapQuery::forget() {
  roadmap_ = stored_;
  moved_ = stored_moved_;
  grow_tried_ = false;
  const Known start = others_->hasObstacles() ? Known::Unknown : Known::Valid;
  vertex_known_.assign(roadmap_->vertices().size(), start);
  edge_known_.assign(roadmap_->edges().size(), start);
  for (std::size_t v = 0; v < moved_.size(); ++v)
    if (moved_[v]) vertex_known_[v] = Known::Unknown;
  for (std::size_t e = 0; e < roadmap_->edges().size(); ++e)
    if (moved(e)) edge_known_[e] = Known::Unknown;
  detours_.clear();
  bridges_.clear();
  bridge_tried_.clear();
}

bool RoadmapQuery::moved(std::size_t edge) const {
  const auto& e = roadmap_->edges()[edge];
  return moved_[e.a] || moved_[e.b];
}

bool RoadmapQuery::vertexValid(std::size_t v) {
  if (vertex_known_[v] == Known::Unknown)
    vertex_known_[v] =
        (moved_[v] ? *full_ : *others_).isValid(roadmap_->vertices()[v].pose) ? Known::Valid : Known::Invalid;
  return vertex_known_[v] == Known::Valid;
}

namespace {

// A motion the query adds or trusts: checked at the roadmap's resolution (which finds most
// collisions early) and, when that passes, again at the certifying one, so that a graze the
// coarse steps would step over never reaches a path.
bool certified(ObjectSpace& space, const geometry::Pose& a, const geometry::Pose& b, const QuerySettings& settings) {
  if (!space.checkMotion(a, b).valid) return false;
  return settings.certify_resolution <= 0 || settings.certify_resolution >= space.settings().resolution ||
         space.checkMotion(a, b, settings.certify_resolution).valid;
}

}  // namespace

bool RoadmapQuery::edgeValid(std::size_t e, QueryResult& result, const QuerySettings& settings, double time_left) {
  if (edge_known_[e] == Known::Unknown) {
    const auto& edge = roadmap_->edges()[e];
    const geometry::Pose& a = roadmap_->vertices()[edge.a].pose;
    const geometry::Pose& b = roadmap_->vertices()[edge.b].pose;
    ++result.edges_checked;
    const bool ok =
        vertexValid(edge.a) && vertexValid(edge.b) && certified(moved(e) ? *full_ : *others_, a, b, settings);
    edge_known_[e] = ok ? Known::Valid : Known::Invalid;
    if (!ok) {
      ++result.edges_invalidated;
      // Replan between the ends (when both are free): usually a short detour in open space.
      const double budget = std::min(settings.repair_time, time_left);
      if (settings.repair_iterations > 0 && budget > 0 && vertex_known_[edge.a] == Known::Valid &&
          vertex_known_[edge.b] == Known::Valid) {
        auto detour = planSingleQuery(*full_, "rrtconnect", a, b, budget, true, settings.repair_iterations);
        if (detour.solved) {
          detours_[e] = std::move(detour.path);
          edge_known_[e] = Known::Repaired;
          ++result.edges_repaired;
        }
      }
    }
  }
  return edge_known_[e] == Known::Valid || edge_known_[e] == Known::Repaired;
}

bool RoadmapQuery::bridge(const RouteSearch& search, QueryResult& result, const QuerySettings& settings,
                          double time_left) {
  const auto stored = search(true);
  if (!stored) return false;
  const auto& route =
      stored->first;  // named, not bound: the lambdas below capture them (clang 14 cannot capture bindings)
  const auto& through = stored->second;
  const Roadmap& g = *roadmap_;
  auto blocked = [&](std::size_t i) {  // the edge into route[i]
    return through[i] < g.edges().size() && edge_known_[through[i]] == Known::Invalid;
  };
  // The first stretch not tried yet whose vertices or edges are blocked, between free
  // vertices a and b.
  std::size_t a = SIZE_MAX, b = SIZE_MAX;
  for (std::size_t i = 0; i + 1 < route.size();) {
    if (!blocked(i + 1) && vertexValid(route[i + 1])) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j + 1 < route.size() && (!vertexValid(route[j]) || blocked(j + 1)))
      ++j;                                     // blocked edges in a row: one detour
    if (!vertexValid(route[j])) return false;  // the route's last vertex links to the goal: free
    if (bridge_tried_.insert({std::min(route[i], route[j]), std::max(route[i], route[j])}).second) {
      a = route[i];
      b = route[j];
      break;
    }
    i = j;
  }
  if (a == SIZE_MAX) return false;
  ++result.bridges_tried;
  const double budget = std::min(settings.bridge_time, time_left);
  if (budget <= 0 || settings.bridge_iterations == 0) return false;
  // The planner's usual step first (open space); then a short one (a detour that squeezes
  // past the obstacle in a tight place).
  auto detour = planSingleQuery(*full_, "rrtconnect", g.vertices()[a].pose, g.vertices()[b].pose, budget, true,
                                settings.bridge_iterations);
  if (!detour.solved && settings.link_range > 0 && time_left - detour.time_s > 0)
    detour = planSingleQuery(*full_, "rrtconnect", g.vertices()[a].pose, g.vertices()[b].pose,
                             std::min(settings.bridge_time, time_left - detour.time_s), true,
                             settings.bridge_iterations, settings.link_range);
  if (!detour.solved) return false;
  double length = 0.0;
  for (std::size_t k = 1; k < detour.path.size(); ++k) {
    if (!certified(*full_, detour.path[k - 1], detour.path[k], settings)) return false;
    length += full_->distance(detour.path[k - 1], detour.path[k]);
  }
  bridges_.push_back({a, b, std::move(detour.path), length});
  ++result.bridges_planned;
  return true;
}

QueryResult RoadmapQuery::queryInWorld(const std::vector<geometry::Pose>& stops, QuerySettings settings) {
  const geometry::Pose& frame = full_->frame();
  const geometry::Pose to_frame = frame.inverse(Eigen::Isometry);
  std::vector<geometry::Pose> in_frame;
  in_frame.reserve(stops.size());
  for (const auto& p : stops) in_frame.push_back(to_frame * p);
  for (auto& p : settings.avoid) p = to_frame * p;
  QueryResult r = query(in_frame, settings);
  for (auto& p : r.waypoints) p = frame * p;
  for (auto& p : r.dense) p = frame * p;
  return r;
}

QueryResult RoadmapQuery::queryInWorld(const scene::Problem& problem, const QuerySettings& settings) {
  return queryInWorld(problem.stops(), settings);
}

QueryResult RoadmapQuery::query(const std::vector<geometry::Pose>& stops, const QuerySettings& settings) {
  if (stops.size() < 2) throw std::invalid_argument("RoadmapQuery::query: needs a start and a goal");
  if (stops.size() == 2) return query(stops.front(), stops.back(), settings);
  const auto t0 = std::chrono::steady_clock::now();
  QueryResult all;
  const std::size_t legs = stops.size() - 1;
  for (std::size_t leg = 0; leg < legs; ++leg) {
    QuerySettings s = settings;
    s.time_limit = std::max(
        0.0, settings.time_limit - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    s.seed = settings.seed + static_cast<std::uint32_t>(leg);
    auto r = query(stops[leg], stops[leg + 1], s);
    all.addCounts(r);
    all.roadmap_vertices_used += r.roadmap_vertices_used;
    all.length += r.length;
    if (!r.success()) {
      all.status = r.status;
      all.reason = "leg " + std::to_string(leg + 1) + " of " + std::to_string(legs) + " (" +
                   (leg == 0 ? "start" : "via " + std::to_string(leg)) + " to " +
                   (leg + 1 == legs ? "goal" : "via " + std::to_string(leg + 1)) + "): " + r.reason;
      all.waypoints.clear();
      all.dense.clear();
      all.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return all;
    }
    // joined at the via pose: each leg starts where the one before ended
    const std::size_t skip = leg == 0 ? 0 : 1;
    all.waypoints.insert(all.waypoints.end(),
                         r.waypoints.begin() + static_cast<std::ptrdiff_t>(std::min(skip, r.waypoints.size())),
                         r.waypoints.end());
    all.dense.insert(all.dense.end(), r.dense.begin() + static_cast<std::ptrdiff_t>(std::min(skip, r.dense.size())),
                     r.dense.end());
  }
  all.status = QueryStatus::Success;
  all.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return all;
}

QueryResult RoadmapQuery::query(const geometry::Pose& start, const geometry::Pose& goal,
                                const QuerySettings& settings) {
  QueryResult first = queryOnce(start, goal, settings);
  const bool unconnected = first.status == QueryStatus::NoPath || first.status == QueryStatus::StartNotLinked ||
                           first.status == QueryStatus::GoalNotLinked;
  if (first.success() || !unconnected || settings.grow_time <= 0 || grow_tried_) return first;
  const std::string grown = grow(start, goal, settings, first);
  if (!first.grew) {
    first.reason += "; " + grown;
    return first;
  }
  QueryResult r = queryOnce(start, goal, settings);
  if (!r.success()) r.reason = first.reason + "; " + grown + "; then: " + r.reason;
  r.addCounts(first);
  r.time_s += first.time_s;
  return r;
}

std::string RoadmapQuery::grow(const geometry::Pose& start, const geometry::Pose& goal, const QuerySettings& settings,
                               QueryResult& result) {
  grow_tried_ = true;
  const auto t0 = std::chrono::steady_clock::now();
  const Roadmap& g = *roadmap_;
  // What this scene leaves of the roadmap: its free vertices, the edges certified here, and
  // the planned detours and bridges as chains of vertices.
  auto kept = std::make_shared<Roadmap>(g.provenance());
  std::vector<std::size_t> index(g.vertices().size(), SIZE_MAX);
  for (std::size_t v = 0; v < g.vertices().size(); ++v) {
    if (!vertexValid(v)) continue;
    const auto& x = g.vertices()[v];
    index[v] = kept->addVertex(x.pose, x.label, x.source);
    if (!x.frame.empty()) kept->attach(index[v], x.frame, x.local);
  }
  auto chain = [&](std::size_t a, std::size_t b, const std::vector<geometry::Pose>& path) {
    std::size_t previous = index[a];
    for (std::size_t k = 1; k + 1 < path.size(); ++k) {
      const std::size_t v = kept->addVertex(path[k], {}, VertexSource::Detour);
      kept->addEdge(previous, v, kept->distance(kept->vertices()[previous].pose, path[k]));
      previous = v;
    }
    kept->addEdge(previous, index[b], kept->distance(kept->vertices()[previous].pose, kept->vertices()[index[b]].pose));
  };
  for (std::size_t e = 0; e < g.edges().size(); ++e) {
    const auto& edge = g.edges()[e];
    if (index[edge.a] == SIZE_MAX || index[edge.b] == SIZE_MAX) continue;
    if (edge_known_[e] == Known::Unknown) {
      ++result.edges_checked;
      edge_known_[e] =
          certified(moved(e) ? *full_ : *others_, g.vertices()[edge.a].pose, g.vertices()[edge.b].pose, settings)
              ? Known::Valid
              : Known::Invalid;
      if (edge_known_[e] == Known::Invalid) ++result.edges_invalidated;
    }
    if (edge_known_[e] == Known::Valid)
      kept->addEdge(index[edge.a], index[edge.b], edge.length);
    else if (edge_known_[e] == Known::Repaired)
      chain(edge.a, edge.b, detours_.at(e));
  }
  for (const auto& br : bridges_) chain(br.a, br.b, br.path);
  const std::size_t before = kept->vertices().size();

  AutoBuildSettings build;
  build.time_limit = settings.grow_time;
  build.seed = settings.seed;
  build.bridge_iterations = settings.grow_bridge_iterations;
  build.cancel = settings.cancel;
  if (settings.certify_resolution > 0) build.certify_resolution = settings.certify_resolution;
  AutoBuildReport report;
  try {
    const scene::Scene padded = withPaddedObject(*scene_, build.certify_padding);
    ObjectSpace certify(padded, Obstacles::All, full_->settings());
    report = buildRoadmapAutomatically(*kept, *full_, certify, *scene_, {ServeRequest("query", start, goal)}, build);
  } catch (const std::invalid_argument& e) {
    return std::string("the roadmap could not be grown here: ") + e.what();
  }
  result.grew = true;
  result.vertices_grown = kept->vertices().size() - before;
  result.grow_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Every vertex and edge of the grown roadmap is free in this scene: kept ones were checked
  // here, grown ones certified against everything.
  roadmap_ = std::move(kept);
  moved_.assign(roadmap_->vertices().size(), false);
  vertex_known_.assign(roadmap_->vertices().size(), Known::Valid);
  edge_known_.assign(roadmap_->edges().size(), Known::Valid);
  detours_.clear();
  bridges_.clear();
  bridge_tried_.clear();
  const bool stopped = settings.cancel != nullptr && settings.cancel->load();
  return util::format("the roadmap grown in this scene (%s samplers) by %zu vertices in %.1f s: start and goal %s",
                      report.sampling.c_str(), result.vertices_grown, result.grow_time_s,
                      report.served ? "joined"
                      : stopped     ? "still apart when cancelled"
                                    : "still apart at the time limit");
}

namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::optional<std::pair<QueryStatus, std::string>> RoadmapQuery::linkEnds(const geometry::Pose& start,
                                                                          const geometry::Pose& goal,
                                                                          const QuerySettings& settings,
                                                                          QueryResult& result, Clock::time_point t0,
                                                                          Ends& ends) {
  const Roadmap& g = *roadmap_;
  double linked_radius = settings.connect_radius;
  std::string link_tried;
  // Planned links from `p` to the nearest valid vertices `accept` takes (at most
  // link_candidates tried), added to `out` and `planned`; how many were tried.
  const auto planLinks = [&](const geometry::Pose& p, Links& planned, const std::function<bool(std::size_t)>& accept,
                             std::vector<std::size_t>& out) {
    std::size_t tried = 0;
    for (std::size_t v : g.within(p, std::numeric_limits<double>::infinity(), g.vertices().size())) {
      if (tried >= settings.link_candidates) break;
      if (!accept(v) || !vertexValid(v)) continue;
      ++tried;
      const double budget = std::min(settings.link_time, settings.time_limit - since(t0));
      if (budget <= 0) break;
      auto motion = planSingleQuery(*full_, "rrtconnect", p, g.vertices()[v].pose, budget, true,
                                    settings.link_iterations, settings.link_range);
      if (!motion.solved) continue;
      bool ok = true;
      for (std::size_t k = 1; ok && k < motion.path.size(); ++k)
        ok = certified(*full_, motion.path[k - 1], motion.path[k], settings);
      if (!ok) continue;
      out.push_back(v);
      planned[v] = std::move(motion.path);
      ++result.links_planned;
    }
    return tried;
  };
  // Vertices linked to `p`: straight motions within a radius doubled until some are found,
  // else planned ones to the nearest.
  const auto link = [&](const geometry::Pose& p, Links& planned) {
    std::vector<std::size_t> out;
    for (double r = settings.connect_radius; out.empty() && r <= settings.max_connect_radius + 1e-12; r *= 2) {
      linked_radius = r;
      for (std::size_t v : g.within(p, r, settings.max_connections))
        if (vertexValid(v) && certified(*full_, p, g.vertices()[v].pose, settings)) out.push_back(v);
    }
    if (!out.empty() || settings.link_iterations == 0) return out;
    const std::size_t tried = planLinks(
        p, planned, [](std::size_t) { return true; }, out);
    link_tried = tried > 0 ? ", nor " + std::to_string(tried) + " nearest by a planned motion" : "";
    return out;
  };
  ends.from = link(start, ends.start_links);
  if (ends.from.empty())
    return std::pair{QueryStatus::StartNotLinked, "no roadmap vertex within " + std::to_string(linked_radius) +
                                                      " m is reachable from the start by a straight motion" +
                                                      link_tried};
  ends.to = link(goal, ends.goal_links);
  if (ends.to.empty())
    return std::pair{QueryStatus::GoalNotLinked, "no roadmap vertex within " + std::to_string(linked_radius) +
                                                     " m is reachable from the goal by a straight motion" + link_tried};
  // Start and goal linked only to different components (the scene's other obstacles can block
  // the links a free state had to the component it belongs to): planned links from each to the
  // nearest vertices of the other's components.
  auto componentsOf = [&](const std::vector<std::size_t>& vs) {
    std::set<std::size_t> c;
    for (auto v : vs) c.insert(g.component(v));
    return c;
  };
  if (settings.link_iterations > 0) {
    const auto cs = componentsOf(ends.from), cg = componentsOf(ends.to);
    if (std::none_of(cs.begin(), cs.end(), [&](std::size_t c) { return cg.count(c) > 0; })) {
      ends.cross_links_tried += planLinks(
          goal, ends.goal_links, [&](std::size_t v) { return cs.count(g.component(v)) > 0; }, ends.to);
      ends.cross_links_tried += planLinks(
          start, ends.start_links, [&](std::size_t v) { return cg.count(g.component(v)) > 0; }, ends.from);
    }
  }
  return std::nullopt;
}

double RoadmapQuery::pathLength(const std::vector<geometry::Pose>& path) const {
  double length = 0.0;
  for (std::size_t k = 1; k < path.size(); ++k) length += full_->distance(path[k - 1], path[k]);
  return length;
}

// A* over the roadmap plus a virtual start (index n) and goal (n + 1). Bridges (detours planned
// around a blocked stretch) count as edges; their index in the route's `through` is past the
// roadmap's. `stored`: as if nothing but the fixtures were there (every stored edge usable),
// for finding what to bridge.
std::optional<RoadmapQuery::Route> RoadmapQuery::searchRoute(const geometry::Pose& start, const geometry::Pose& goal,
                                                             const Ends& ends, const std::vector<double>& penalty,
                                                             const std::vector<double>& goal_cost, bool stored) const {
  const Roadmap& g = *roadmap_;
  const std::size_t n = g.vertices().size(), source = n, target = n + 1, edges = g.edges().size();
  auto heuristic = [&](std::size_t v) { return v >= n ? 0.0 : g.distance(g.vertices()[v].pose, goal); };
  std::vector<double> cost(n + 2, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(n + 2, SIZE_MAX), via(n + 2, SIZE_MAX);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  cost[source] = 0;
  open.emplace(0.0, source);
  while (!open.empty()) {
    const double f = open.top().first;
    const std::size_t u = open.top().second;  // not a structured binding: clang 14 cannot capture those
    open.pop();
    if (u == target) break;
    if (f > cost[u] + heuristic(u) + 1e-12) continue;
    auto relax = [&](std::size_t v, double w, std::size_t edge) {
      if (cost[u] + w < cost[v]) {
        cost[v] = cost[u] + w;
        parent[v] = u;
        via[v] = edge;
        open.emplace(cost[v] + heuristic(v), v);
      }
    };
    if (u == source) {
      for (auto v : ends.from)
        relax(v,
              penalty[v] * (ends.start_links.count(v) ? pathLength(ends.start_links.at(v))
                                                      : g.distance(start, g.vertices()[v].pose)),
              SIZE_MAX);
      continue;
    }
    if (std::isfinite(goal_cost[u])) relax(target, goal_cost[u], SIZE_MAX);
    for (const auto& [v, e] : g.adjacent(u))
      if (stored || edge_known_[e] != Known::Invalid)
        relax(v, std::max(penalty[u], penalty[v]) * g.edges()[e].length, e);
    if (!stored)
      for (std::size_t b = 0; b < bridges_.size(); ++b) {
        const auto& br = bridges_[b];
        if (br.a == u || br.b == u)
          relax(br.a == u ? br.b : br.a, std::max(penalty[br.a], penalty[br.b]) * br.length, edges + b);
      }
  }
  if (parent[target] == SIZE_MAX) return std::nullopt;
  std::vector<std::size_t> route, through;
  for (std::size_t v = parent[target]; v != source; v = parent[v]) {
    route.push_back(v);
    through.push_back(via[v]);
  }
  std::reverse(route.begin(), route.end());
  std::reverse(through.begin(), through.end());
  return std::make_pair(route, through);
}

// The poses along a route: the start, its planned link, each vertex with the detour or bridge
// that reaches it, the goal's link, the goal.
std::vector<geometry::Pose> RoadmapQuery::routePoses(const geometry::Pose& start, const geometry::Pose& goal,
                                                     const Route& found, const Ends& ends) const {
  const Roadmap& g = *roadmap_;
  const std::size_t edges = g.edges().size();
  const auto& [route, through] = found;
  std::vector<geometry::Pose> waypoints{start};
  if (const auto l = ends.start_links.find(route[0]); l != ends.start_links.end())
    waypoints.insert(waypoints.end(), l->second.begin() + 1, l->second.end() - 1);
  waypoints.push_back(g.vertices()[route[0]].pose);
  for (std::size_t i = 1; i < route.size(); ++i) {
    const std::size_t e = through[i];
    std::vector<geometry::Pose> detour;
    bool forward = true;
    if (e >= edges) {
      detour = bridges_[e - edges].path;
      forward = bridges_[e - edges].a == route[i - 1];
    } else if (edge_known_[e] == Known::Repaired) {
      detour = detours_.at(e);
      forward = g.edges()[e].a == route[i - 1];
    }
    if (!detour.empty()) {  // stored a -> b; walk it the way the route goes
      if (!forward) std::reverse(detour.begin(), detour.end());
      waypoints.insert(waypoints.end(), detour.begin() + 1, detour.end() - 1);
    }
    waypoints.push_back(g.vertices()[route[i]].pose);
  }
  if (const auto l = ends.goal_links.find(route.back()); l != ends.goal_links.end())
    waypoints.insert(waypoints.end(), l->second.rbegin() + 1, l->second.rend() - 1);
  waypoints.push_back(goal);
  // A start or goal that is itself a roadmap vertex would give a zero-length segment.
  waypoints.erase(
      std::unique(waypoints.begin(), waypoints.end(),
                  [&](const geometry::Pose& a, const geometry::Pose& b) { return full_->distance(a, b) < 1e-9; }),
      waypoints.end());
  return waypoints;
}

// The route through the roadmap, lazily re-checking the edges of each candidate, as LazyPRM
// does; where every route is blocked, detours around the first blocked stretch. The poses, or
// the status and reason of failing.
std::variant<std::vector<geometry::Pose>, std::pair<QueryStatus, std::string>> RoadmapQuery::throughRoadmap(
    const geometry::Pose& start, const geometry::Pose& goal, const QuerySettings& settings, QueryResult& result,
    Clock::time_point t0) {
  Ends ends;
  if (auto failed = linkEnds(start, goal, settings, result, t0, ends)) return *failed;
  const Roadmap& g = *roadmap_;
  const std::size_t n = g.vertices().size(), edges = g.edges().size();
  std::vector<double> penalty(n, 1.0);  // settings.avoid: passing near those poses costs more
  if (!settings.avoid.empty())
    for (std::size_t v = 0; v < n; ++v)
      for (const auto& p : settings.avoid)
        if (g.distance(g.vertices()[v].pose, p) <= settings.avoid_radius) {
          penalty[v] = std::max(1.0, settings.avoid_factor);
          break;
        }
  std::vector<double> goal_cost(n, std::numeric_limits<double>::infinity());
  for (auto v : ends.to)
    goal_cost[v] = penalty[v] * (ends.goal_links.count(v) ? pathLength(ends.goal_links.at(v))
                                                          : g.distance(g.vertices()[v].pose, goal));
  const RouteSearch search = [&](bool stored) { return searchRoute(start, goal, ends, penalty, goal_cost, stored); };
  std::size_t bridged = 0;
  while (true) {
    if (since(t0) > settings.time_limit)
      return std::pair{QueryStatus::Timeout, std::string("no path within the time limit")};
    const auto found = search(false);
    if (!found) {
      // Every route is blocked: plan a detour around the first blocked stretch of the route
      // the stored roadmap would take, between the free vertices on either side of it.
      // (Edges found blocked by an earlier query of this scene count: they are known.)
      const bool blocked =
          std::any_of(edge_known_.begin(), edge_known_.end(), [](Known k) { return k == Known::Invalid; });
      if (blocked && bridged < settings.max_bridges &&
          bridge(search, result, settings, settings.time_limit - since(t0))) {
        ++bridged;
        continue;
      }
      return std::pair{
          QueryStatus::NoPath,
          blocked
              ? "start and goal are linked but every roadmap route is blocked by the scene's other obstacles" +
                    std::string(bridged > 0 || result.bridges_tried > 0
                                    ? " (" + std::to_string(result.bridges_tried) +
                                          " detours around blocked stretches tried, " +
                                          std::to_string(result.bridges_planned) + " planned)"
                                    : "")
              : "start and goal link to different connected components of the roadmap" +
                    std::string(ends.cross_links_tried > 0 ? " (and " + std::to_string(ends.cross_links_tried) +
                                                                 " planned links to the other's component found none)"
                                                           : "")};
    }
    const auto& [route, through] = *found;
    bool all_valid = true;
    for (std::size_t i = 1; i < route.size(); ++i)
      if (through[i] < edges && !edgeValid(through[i], result, settings, settings.time_limit - since(t0)))
        all_valid = false;
    if (!all_valid) continue;  // an edge was found blocked: search again without it
    result.roadmap_vertices_used = route.size();
    return routePoses(start, goal, *found, ends);
  }
}

QueryResult RoadmapQuery::queryOnce(const geometry::Pose& start, const geometry::Pose& goal,
                                    const QuerySettings& settings) {
  const auto t0 = Clock::now();
  QueryResult result;
  auto done = [&](QueryStatus status, std::string reason) {
    result.status = status;
    result.reason = std::move(reason);
    result.time_s = since(t0);
    return result;
  };
  if (const auto hit = full_->contactAt(start); !hit.empty())
    return done(QueryStatus::InvalidStart, "start is in collision with '" + hit + "'");
  if (const auto hit = full_->contactAt(goal); !hit.empty())
    return done(QueryStatus::InvalidGoal, "goal is in collision with '" + hit + "'");

  std::vector<geometry::Pose> waypoints;
  if (certified(*full_, start, goal, settings)) {
    waypoints = {start, goal};
  } else {
    auto routed = throughRoadmap(start, goal, settings, result, t0);
    if (auto* failed = std::get_if<std::pair<QueryStatus, std::string>>(&routed))
      return done(failed->first, std::move(failed->second));
    waypoints = std::move(std::get<std::vector<geometry::Pose>>(routed));
  }

  if (settings.simplify && waypoints.size() > 2) {
    // Shortcuts between random pairs of waypoints, each checked against the whole scene.
    std::mt19937 rng(settings.seed);
    for (std::size_t attempt = 0; attempt < settings.shortcut_attempts && waypoints.size() > 2; ++attempt) {
      if (since(t0) > settings.time_limit) break;
      const std::size_t lo = settings.keep_end_vertices ? 1 : 0;
      const std::size_t hi = waypoints.size() - 1 - lo;
      if (hi < lo + 2) break;
      std::uniform_int_distribution<std::size_t> pick(lo, hi);
      std::size_t i = pick(rng), j = pick(rng);
      if (i > j) std::swap(i, j);
      if (j < i + 2) continue;
      if (certified(*full_, waypoints[i], waypoints[j], settings))
        waypoints.erase(waypoints.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                        waypoints.begin() + static_cast<std::ptrdiff_t>(j));
    }
  }
  result.waypoints = waypoints;
  result.dense.push_back(waypoints.front());
  for (std::size_t i = 1; i < waypoints.size(); ++i) {
    result.length += full_->distance(waypoints[i - 1], waypoints[i]);
    const std::size_t steps =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(full_->distance(waypoints[i - 1], waypoints[i]) /
                                                                    full_->settings().resolution)));
    for (std::size_t k = 1; k <= steps; ++k)
      result.dense.push_back(
          geometry::interpolate(waypoints[i - 1], waypoints[i], static_cast<double>(k) / static_cast<double>(steps)));
  }
  return done(QueryStatus::Success, "");
}

namespace {

class RoadmapPlanner final : public ompl::base::Planner {
 public:
  RoadmapPlanner(ObjectSpace& space, std::shared_ptr<const Roadmap> roadmap, const scene::Scene& scene,
                 QuerySettings settings)
      : ompl::base::Planner(space.spaceInformation(), "TangleRoadmap"),
        space_(space),
        query_(std::move(roadmap), scene, space.settings()),
        settings_(settings) {
    settings_.grow_time = 0.0;  // OMPL's termination condition bounds a run; growing would not heed it
  }

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override {
    checkValidity();
    const ompl::base::State* start = pis_.nextStart();
    const ompl::base::State* goal = pis_.nextGoal(ptc);
    if (start == nullptr || goal == nullptr) return ompl::base::PlannerStatus::INVALID_START;
    const auto result = query_.query(space_.toPose(start), space_.toPose(goal), settings_);
    if (!result.success()) {
      OMPL_INFORM("%s: %s", getName().c_str(), result.reason.c_str());
      return result.status == QueryStatus::Timeout ? ompl::base::PlannerStatus::TIMEOUT
                                                   : ompl::base::PlannerStatus::ABORT;
    }
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    ompl::base::State* state = si_->allocState();
    for (const auto& p : result.waypoints) {
      space_.toState(p, state);
      path->append(state);
    }
    si_->freeState(state);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ompl::base::PlannerStatus::EXACT_SOLUTION;
  }

  void clear() override {
    ompl::base::Planner::clear();
    query_.forget();  // each run starts from the stored roadmap alone
  }

 private:
  ObjectSpace& space_;
  RoadmapQuery query_;
  QuerySettings settings_;
};

}  // namespace

ompl::base::PlannerPtr makeRoadmapPlanner(ObjectSpace& space, std::shared_ptr<const Roadmap> roadmap,
                                          const scene::Scene& scene, QuerySettings settings) {
  return std::make_shared<RoadmapPlanner>(space, std::move(roadmap), scene, settings);
}

}  // namespace tangle::object_planning
