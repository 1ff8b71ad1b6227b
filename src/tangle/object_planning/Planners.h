#pragma once
/// \file
/// \brief OMPL's single-query planners by name, and a solved OMPL path as poses.

#include <ompl/base/Planner.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "tangle/object_planning/ObjectSpace.h"

namespace tangle::object_planning {

/// \brief Names accepted by makePlanner().
std::vector<std::string> plannerNames();

/// \brief Seeds OMPL's process-wide seed generator, from which every planner, sampler and
///        simplifier made afterwards takes its seed: the same seed then gives the same
///        sequence of plans. Callable again (per run, per request); OMPL's complaint that
///        reseeding after use is not its first stream is silenced, as that is the intent.
void seedOmpl(std::uint32_t seed);

/// \brief Held by a call that seeds OMPL and plans (planManipulation) for as long as it runs:
///        OMPL's seed generator is one per process, so two plans at once in one process would
///        draw each other's seeds. Concurrent calls wait for each other; each stays reproducible.
std::mutex& omplSeedMutex();

/// \brief An OMPL geometric planner: rrtconnect, rrt, kpiece1, bitrrt, prm, lazyprm, bitstar.
///        std::invalid_argument listing the names for anything else.
ompl::base::PlannerPtr makePlanner(const std::string& name, const ompl::base::SpaceInformationPtr& si);

/// \brief Outcome of one single-query planning call.
struct SingleQueryResult {
  bool solved = false;  ///< an exact solution was found
  double time_s = 0.0;
  std::vector<geometry::Pose> path;  ///< reference frame, start to goal
  std::string status;                ///< OMPL's status text
  std::size_t iterations = 0;        ///< times the planner asked whether to stop (about one per iteration)
};

/// \brief Plans from start to goal with the named planner for at most `time_limit` seconds
///        and, when `max_iterations` > 0, at most that many iterations (a bound that gives the
///        same answer on a slower machine; the time is then a safety net); `simplify` shortens
///        the path with OMPL's simplifier (validity kept).
///        `range` > 0 sets the RRT planners' step [m of point travel]: a short one finds its way
///        out of a tight passage, where a long step's motion always ends in a wall.
SingleQueryResult planSingleQuery(ObjectSpace& space, const std::string& planner, const geometry::Pose& start,
                                  const geometry::Pose& goal, double time_limit, bool simplify,
                                  std::size_t max_iterations = 0, double range = 0.0);

}  // namespace tangle::object_planning
