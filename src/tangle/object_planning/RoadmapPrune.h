#pragma once
/// \file
/// \brief A sparse roadmap from a dense one: the short routes between the problems' ends and
///        what lies next to them (an automatically built roadmap holds tens of thousands of
///        vertices, most of them in open space no route passes).

#include <cstddef>
#include <utility>
#include <vector>

#include "tangle/object_planning/Roadmap.h"

namespace tangle::object_planning {

/// \brief Settings of pruneToRoutes.
struct PruneSettings {
  /// Routes kept per pair of ends: the shortest, then each next one shortest with the edges
  /// at earlier routes' vertices costing `penalty` times as much (so that they differ: a
  /// changed scene that blocks one route may leave another).
  std::size_t routes = 4;
  double penalty = 3.0;
  /// Vertices this many edges from a kept route are kept too (room to repair and shortcut).
  std::size_t hops = 1;
};

/// \brief What pruneToRoutes kept.
struct PruneReport {
  std::size_t vertices_before = 0, edges_before = 0;
  std::size_t vertices = 0, edges = 0;
  std::size_t routes = 0;          ///< distinct routes kept over all pairs
  std::size_t pairs_unserved = 0;  ///< pairs of ends in different components (nothing kept for them)
};

/// \brief Keeps the vertices of the routes between each pair of `ends` (vertex indices), their
///        neighbours within `settings.hops` edges and every labelled vertex, with the stored
///        edges among them; drops the rest (vertex indices change). Nothing is re-checked: the
///        kept edges were valid before. An end out of range is std::invalid_argument.
PruneReport pruneToRoutes(Roadmap& roadmap, const std::vector<std::pair<std::size_t, std::size_t>>& ends,
                          const PruneSettings& settings = {});

}  // namespace tangle::object_planning
