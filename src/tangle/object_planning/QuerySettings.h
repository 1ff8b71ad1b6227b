#pragma once
/// \file
/// \brief The settings of level 1's queries (RoadmapQuery.h), in a header of their own: what a
///        settings struct holds needs no planner.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"

namespace tangle::object_planning {

/// \brief Settings of a query.
struct QuerySettings {
  double connect_radius = 0.08;      ///< start and goal link to vertices this near [m of point travel]
  double max_connect_radius = 0.32;  ///< doubled up to this when nothing links
  std::size_t max_connections = 12;  ///< nearest vertices tried for each of start and goal
  bool simplify = true;              ///< shortcut the path (every new segment motion-checked)
  std::size_t shortcut_attempts = 60;
  /// Shortcuts keep the roadmap vertices next to start and goal: that is where a person
  /// placed the way in and out (straight down onto the table), which the object alone
  /// would cut but the hand holding it needs.
  bool keep_end_vertices = true;
  double time_limit = 1.0;  ///< [s]
  /// When the scene blocks a stored edge, plan a detour between its ends (RRTConnect, the
  /// paper's replanning) for at most this many iterations; 0 turns repair off.
  std::size_t repair_iterations = 2000;
  double repair_time = 0.3;  ///< [s] a safety net behind repair_iterations
  /// When every route is blocked, plan a detour (certified) around the first blocked stretch
  /// of the route the stored roadmap would take, between the free vertices on either side of
  /// it (blocked vertices included), for at most this many iterations each; at most
  /// `max_bridges` a query; 0 turns it off.
  std::size_t bridge_iterations = 5000;
  double bridge_time = 1.0;  ///< [s] a safety net behind bridge_iterations
  std::size_t max_bridges = 3;
  /// When start or goal reaches no vertex by a straight motion (a state deep in a passage, as
  /// a replan from a reached state starts), plan a motion (certified) to each of the nearest
  /// `link_candidates` valid vertices, at most `link_iterations` iterations each; 0 turns it off.
  std::size_t link_iterations = 3000;
  double link_time = 0.5;  ///< [s] a safety net behind link_iterations
  std::size_t link_candidates = 4;
  double link_range = 0.01;  ///< [m of point travel] the planner's step: short, for a way out of a passage
  /// When start and goal are still not connected (every route blocked and no detour found,
  /// different components, an end that links to no vertex), grow the roadmap in this scene
  /// with the automatic builder (AutoBuilder.h: the object's passage samplers, walks from
  /// the ends, bridges) until they share a component, for at most this long [s]; 0 turns it
  /// off. Once per RoadmapQuery: the grown roadmap (what this scene leaves free of the
  /// stored one, and what was grown, every edge certified) serves its later queries; the
  /// stored roadmap is not changed.
  double grow_time = 60.0;
  std::size_t grow_bridge_iterations = 5000;  ///< per bridge of the builder (AutoBuildSettings::bridge_iterations)
  const std::atomic<bool>* cancel = nullptr;  ///< set by another thread: stop growing
  std::uint32_t seed = 1;                     ///< for the shortcut choices
  /// Poses to route around (reference frame): roadmap vertices within `avoid_radius` of one
  /// cost `avoid_factor` times as much to pass, so that another route wins where there is
  /// one. Level 2 fills it with the stretch of a path the arms could not carry the object past.
  std::vector<geometry::Pose> avoid;
  double avoid_radius = 0.02;  ///< [m of point travel]
  double avoid_factor = 10.0;
  /// Every motion the query adds (start and goal links, shortcuts) or re-checks (stored edges
  /// against the scene's other obstacles) is checked again this finely when the roadmap's
  /// resolution passes it [m]; 0 turns it off. The independent check's resolution.
  double certify_resolution = 0.0005;
};

}  // namespace tangle::object_planning
