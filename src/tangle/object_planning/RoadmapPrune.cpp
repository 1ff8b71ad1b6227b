#include "tangle/object_planning/RoadmapPrune.h"

#include <functional>
#include <limits>
#include <queue>
#include <set>
#include <stdexcept>
#include <string>

namespace tangle::object_planning {

namespace {

// The cheapest route from `from` to `to` (vertex indices, both ends included); edges at a
// vertex in `penalised` cost `penalty` times their length. Empty when there is none.
std::vector<std::size_t> cheapestRoute(const Roadmap& g, std::size_t from, std::size_t to,
                                       const std::vector<char>& penalised, double penalty) {
  const std::size_t n = g.vertices().size();
  std::vector<double> cost(n, std::numeric_limits<double>::infinity());
  std::vector<std::size_t> parent(n, SIZE_MAX);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  cost[from] = 0.0;
  open.push({0.0, from});
  while (!open.empty()) {
    const auto [c, v] = open.top();
    open.pop();
    if (c > cost[v]) continue;
    if (v == to) break;
    for (const auto& [u, e] : g.adjacent(v)) {
      const double factor = penalised[u] != 0 || penalised[v] != 0 ? penalty : 1.0;
      const double next = c + g.edges()[e].length * factor;
      if (next < cost[u]) {
        cost[u] = next;
        parent[u] = v;
        open.push({next, u});
      }
    }
  }
  if (from != to && parent[to] == SIZE_MAX) return {};
  std::vector<std::size_t> route{to};
  while (route.back() != from) route.push_back(parent[route.back()]);
  return {route.rbegin(), route.rend()};
}

}  // namespace

PruneReport pruneToRoutes(Roadmap& roadmap, const std::vector<std::pair<std::size_t, std::size_t>>& ends,
                          const PruneSettings& settings) {
  const std::size_t n = roadmap.vertices().size();
  PruneReport report;
  report.vertices_before = n;
  report.edges_before = roadmap.edges().size();
  std::vector<char> keep(n, 0);
  for (std::size_t v = 0; v < n; ++v)
    if (!roadmap.vertices()[v].label.empty()) keep[v] = 1;
  std::vector<std::size_t> frontier;
  for (const auto& [a, b] : ends) {
    if (a >= n || b >= n)
      throw std::invalid_argument("prune: an end (vertex " + std::to_string(std::max(a, b)) +
                                  ") is not in the roadmap (" + std::to_string(n) + " vertices)");
    if (!roadmap.sameComponent(a, b)) {
      ++report.pairs_unserved;
      continue;
    }
    std::vector<char> penalised(n, 0);
    std::set<std::vector<std::size_t>> seen;
    for (std::size_t k = 0; k < std::max<std::size_t>(1, settings.routes); ++k) {
      const auto route = cheapestRoute(roadmap, a, b, penalised, settings.penalty);
      if (route.empty() || !seen.insert(route).second) break;  // no other route differs
      ++report.routes;
      for (const std::size_t v : route) {
        if (keep[v] != 2) frontier.push_back(v);
        keep[v] = 2;
        if (v != a && v != b) penalised[v] = 1;
      }
    }
  }
  // The neighbourhood of the routes, `hops` edges deep.
  for (std::size_t hop = 0; hop < settings.hops; ++hop) {
    std::vector<std::size_t> next;
    for (const std::size_t v : frontier)
      for (const auto& [u, e] : roadmap.adjacent(v))
        if (keep[u] != 2) {
          keep[u] = 2;
          next.push_back(u);
        }
    frontier = std::move(next);
  }
  roadmap.removeVerticesIf([&](std::size_t v) { return keep[v] == 0; });
  report.vertices = roadmap.vertices().size();
  report.edges = roadmap.edges().size();
  return report;
}

}  // namespace tangle::object_planning
