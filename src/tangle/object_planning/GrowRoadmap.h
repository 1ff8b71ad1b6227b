#pragma once
/// \file
/// \brief Algorithm 1 of the paper (GrowRoadmap): a person places a start and a goal; the
///        pair is kept only when it is not already linked to one connected component.

#include <string>
#include <vector>

#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/Roadmap.h"

namespace tangle::object_planning {

/// \brief Settings of GrowRoadmap.
struct GrowSettings {
  double radius = 0.06;                ///< r: neighbourhood of start and goal [m of point travel]
  std::size_t max_neighbors = 12;      ///< nearest vertices tried within r
  double planner_time = 5.0;           ///< RunPlanner's time bound [s]
  std::string planner = "rrtconnect";  ///< the OMPL planner RunPlanner uses
  bool simplify = true;                ///< shorten what the planner finds before keeping it
};

/// \brief What one GrowRoadmap step did.
struct GrowReport {
  bool added = false;      ///< false: discarded (both ends link to one component)
  bool connected = false;  ///< start and goal share a component afterwards
  bool planner_ran = false;
  bool planner_solved = false;
  std::size_t vertices_added = 0;
  std::size_t edges_added = 0;
  std::size_t start_vertex = SIZE_MAX, goal_vertex = SIZE_MAX;  ///< the pair's vertices, when added
  double time_s = 0.0;
  std::vector<std::size_t> components;  ///< maximal connected component sizes after the step
  std::string note;                     ///< for people: why it was discarded, or what happened
};

/// \brief Vertices within `radius` of `pose` that a valid straight motion reaches, nearest first.
std::vector<std::size_t> linkableVertices(const Roadmap& roadmap, ObjectSpace& space, const geometry::Pose& pose,
                                          double radius, std::size_t limit);

/// \brief Links a roadmap vertex to its linkable neighbours; returns the edges added.
std::size_t connectVertex(Roadmap& roadmap, ObjectSpace& space, std::size_t vertex, double radius, std::size_t limit);

/// \brief One step of Algorithm 1 on `roadmap` (reference frame, checked by `space`, which
///        should hold the fixtures). Start and goal must be valid (std::invalid_argument).
///        `keep` adds the pair even when it would be discarded (an alternative route).
GrowReport growRoadmap(Roadmap& roadmap, ObjectSpace& space, const geometry::Pose& start, const geometry::Pose& goal,
                       const GrowSettings& settings, const std::string& start_label = {},
                       const std::string& goal_label = {}, bool keep = false);

/// \brief What revalidate() dropped.
struct RevalidateReport {
  std::size_t vertices_dropped = 0;
  std::size_t edges_dropped = 0;
};

/// \brief Re-checks every vertex and edge against `space` (the scene's fixtures), drops what
///        fails, and records the scene's geometry as the roadmap's new provenance.
RevalidateReport revalidate(Roadmap& roadmap, ObjectSpace& space, const scene::Scene& scene);

/// \brief What a roadmap checked in `space` (on `scene`'s fixtures) records of it: an empty
///        roadmap for the scene starts with this.
RoadmapProvenance provenanceFor(ObjectSpace& space, const scene::Scene& scene);

}  // namespace tangle::object_planning
