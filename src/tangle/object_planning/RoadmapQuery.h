#pragma once
/// \file
/// \brief Answering object queries from a stored roadmap: link start and goal, A* on edge
///        length with lazy re-checking of edges against the current scene (as LazyPRM),
///        simplification that keeps validity, and a path densified at the resolution.

#include <ompl/base/Planner.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/QuerySettings.h"
#include "tangle/object_planning/Roadmap.h"

namespace tangle::object_planning {

/// \brief How a query ended.
enum class QueryStatus { Success, InvalidStart, InvalidGoal, StartNotLinked, GoalNotLinked, NoPath, Timeout };

/// \brief A status's name ("success", "no_path", ...).
const char* toString(QueryStatus status);

/// \brief The answer of a query; poses in the reference frame (RoadmapQuery::query) or the
///        world (RoadmapQuery::queryInWorld).
struct QueryResult {
  QueryStatus status = QueryStatus::NoPath;
  std::string reason;                     ///< for people, when not successful
  std::vector<geometry::Pose> waypoints;  ///< start, roadmap vertices (after simplification), goal
  std::vector<geometry::Pose> dense;      ///< waypoints interpolated at the resolution
  double length = 0.0;                    ///< [m of point travel]
  double time_s = 0.0;
  std::size_t roadmap_vertices_used = 0;
  std::size_t edges_checked = 0;  ///< lazily re-checked against non-fixture obstacles
  std::size_t edges_invalidated = 0;
  std::size_t edges_repaired = 0;  ///< blocked edges replaced by a planned detour
  std::size_t bridges_tried = 0;   ///< detours around a blocked stretch tried (QuerySettings::bridge_time)
  std::size_t bridges_planned = 0;
  std::size_t links_planned = 0;  ///< start or goal linked by a planned motion (QuerySettings::link_iterations)
  bool grew = false;              ///< the roadmap was grown in this scene (QuerySettings::grow_time)
  std::size_t vertices_grown = 0;
  double grow_time_s = 0.0;
  [[nodiscard]] bool success() const { return status == QueryStatus::Success; }
  /// \brief Adds another query's counts (checked, repaired, bridged, linked, grown) to these.
  void addCounts(const QueryResult& other);
};

/// \brief A problem's stops (start, via poses, goal) mapped by `to_frame` (world to the
///        reference frame), for RoadmapQuery::query.
inline std::vector<geometry::Pose> stopsIn(const geometry::Pose& to_frame, const scene::Problem& problem) {
  std::vector<geometry::Pose> stops;
  for (const auto& p : problem.stops()) stops.push_back(to_frame * p);
  return stops;
}

/// \brief Throws std::invalid_argument saying why when `roadmap` was not validated against
///        this scene's object and fixtures (another geometry, or a fixture moved against the
///        reference frame): a query on it would be wrong.
void requireRoadmapFor(const Roadmap& roadmap, const scene::Scene& scene);

/// \brief Queries on one roadmap in one scene. The roadmap was validated against the
///        fixtures; edges are re-checked lazily against the other obstacles, and what was
///        learnt is kept for later queries on this object.
class RoadmapQuery {
 public:
  /// \brief `scene` must match the roadmap's fingerprint (std::invalid_argument otherwise).
  RoadmapQuery(std::shared_ptr<const Roadmap> roadmap, const scene::Scene& scene, ObjectSpaceSettings space = {});
  ~RoadmapQuery();

  /// \brief Plans from start to goal (reference frame).
  QueryResult query(const geometry::Pose& start, const geometry::Pose& goal, const QuerySettings& settings = {});
  /// \brief Plans through `stops` in order (start, via poses, goal; reference frame): one
  ///        query a leg within the one time limit, the legs joined at the via poses (each leg
  ///        simplified on its own, so the path passes every via pose exactly). A failing leg's
  ///        answer names it ("leg 2 of 3").
  QueryResult query(const std::vector<geometry::Pose>& stops, const QuerySettings& settings = {});
  /// \brief query() in the world (the scene's frame, as problem files and level 2 give poses):
  ///        the stops, `settings.avoid` and the answer's waypoints and dense states are world
  ///        poses; the roadmap's reference frame is this query's business.
  QueryResult queryInWorld(const std::vector<geometry::Pose>& stops, QuerySettings settings = {});
  /// \brief queryInWorld() through a problem's start, via poses and goal.
  QueryResult queryInWorld(const scene::Problem& problem, const QuerySettings& settings = {});

  /// \brief Forgets what lazy checking learnt (edges found valid or blocked, repairs) and
  ///        what was grown: the stored roadmap again.
  void forget();

  /// \brief The space of every obstacle (this query's: its checks use its collision world).
  [[nodiscard]] ObjectSpace& fullSpace() { return *full_; }
  [[nodiscard]] const ObjectSpace& fullSpace() const { return *full_; }
  /// \brief The roadmap as placed in this scene: vertices attached to another obstacle's
  ///        frame (RoadmapVertex::frame) where that obstacle is.
  [[nodiscard]] const Roadmap& roadmap() const { return *roadmap_; }

 private:
  enum class Known : std::uint8_t { Unknown, Valid, Invalid, Repaired };
  QueryResult queryOnce(const geometry::Pose& start, const geometry::Pose& goal, const QuerySettings& settings);
  std::string grow(const geometry::Pose& start, const geometry::Pose& goal, const QuerySettings& settings,
                   QueryResult& result);
  bool edgeValid(std::size_t edge, QueryResult& result, const QuerySettings& settings, double time_left);
  bool vertexValid(std::size_t vertex);
  using Route =
      std::pair<std::vector<std::size_t>, std::vector<std::size_t>>;  // vertices, and the edge (or bridge) into each
  using RouteSearch = std::function<std::optional<Route>(bool stored)>;
  bool bridge(const RouteSearch& search, QueryResult& result, const QuerySettings& settings, double time_left);
  using Clock = std::chrono::steady_clock;
  // Vertices linked to the start and to the goal, with the planned motion to each linked by one.
  using Links = std::map<std::size_t, std::vector<geometry::Pose>>;
  struct Ends {
    std::vector<std::size_t> from, to;
    Links start_links, goal_links;
    std::size_t cross_links_tried = 0;
  };
  std::optional<std::pair<QueryStatus, std::string>> linkEnds(const geometry::Pose& start, const geometry::Pose& goal,
                                                              const QuerySettings& settings, QueryResult& result,
                                                              Clock::time_point t0, Ends& ends);
  [[nodiscard]] std::optional<Route> searchRoute(const geometry::Pose& start, const geometry::Pose& goal,
                                                 const Ends& ends, const std::vector<double>& penalty,
                                                 const std::vector<double>& goal_cost, bool stored) const;
  [[nodiscard]] std::vector<geometry::Pose> routePoses(const geometry::Pose& start, const geometry::Pose& goal,
                                                       const Route& route, const Ends& ends) const;
  std::variant<std::vector<geometry::Pose>, std::pair<QueryStatus, std::string>> throughRoadmap(
      const geometry::Pose& start, const geometry::Pose& goal, const QuerySettings& settings, QueryResult& result,
      Clock::time_point t0);
  [[nodiscard]] double pathLength(const std::vector<geometry::Pose>& path) const;
  [[nodiscard]] bool moved(std::size_t edge) const;  // an end was placed in this scene's frame of its obstacle

  std::shared_ptr<const Roadmap> roadmap_;
  std::shared_ptr<const Roadmap> stored_;      // as placed in this scene, before any growing
  std::shared_ptr<const scene::Scene> scene_;  // for growing the roadmap in it
  bool grow_tried_ = false;
  std::unique_ptr<ObjectSpace> full_;    // everything: links of start and goal, shortcuts
  std::unique_ptr<ObjectSpace> others_;  // non-fixtures: the lazy re-check of stored edges
  std::vector<Known> edge_known_;
  std::vector<Known> vertex_known_;
  std::vector<bool> moved_,
      stored_moved_;  // vertices attached to a frame that is elsewhere in this scene than when stored
  std::map<std::size_t, std::vector<geometry::Pose>> detours_;  // edge -> a..b, for repaired edges
  struct Bridge {
    std::size_t a, b;
    std::vector<geometry::Pose> path;  // a..b
    double length;
  };
  std::vector<Bridge> bridges_;  // detours around blocked stretches, used as edges
  std::set<std::pair<std::size_t, std::size_t>> bridge_tried_;
};

/// \brief The stored-roadmap query as an OMPL planner ("TangleRoadmap"), so that OMPL's
///        benchmark runs it beside OMPL's planners under the same validity checks. The space
///        information must be an ObjectSpace's over the same scene. It does not grow the
///        roadmap (QuerySettings::grow_time): OMPL's termination condition bounds a run.
ompl::base::PlannerPtr makeRoadmapPlanner(ObjectSpace& space, std::shared_ptr<const Roadmap> roadmap,
                                          const scene::Scene& scene, QuerySettings settings = {});

}  // namespace tangle::object_planning
