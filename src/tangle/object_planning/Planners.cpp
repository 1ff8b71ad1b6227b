#include "tangle/object_planning/Planners.h"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <stdexcept>

namespace tangle::object_planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;

void seedOmpl(std::uint32_t seed) {
  const auto level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(level);
}

std::mutex& omplSeedMutex() {
  static std::mutex m;  // guards OMPL's own process-wide seed generator
  return m;
}

std::vector<std::string> plannerNames() {
  return {"rrtconnect", "rrt", "kpiece1", "bitrrt", "prm", "lazyprm", "bitstar"};
}

ob::PlannerPtr makePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "rrt") return std::make_shared<og::RRT>(si);
  if (name == "kpiece1") return std::make_shared<og::KPIECE1>(si);
  if (name == "bitrrt") return std::make_shared<og::BiTRRT>(si);
  if (name == "prm") return std::make_shared<og::PRM>(si);
  if (name == "lazyprm") return std::make_shared<og::LazyPRM>(si);
  if (name == "bitstar") return std::make_shared<og::BITstar>(si);
  std::string names;
  for (const auto& n : plannerNames()) names += (names.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown planner '" + name + "' (expected one of: " + names + ")");
}

SingleQueryResult planSingleQuery(ObjectSpace& space, const std::string& planner_name, const geometry::Pose& start,
                                  const geometry::Pose& goal, double time_limit, bool simplify,
                                  std::size_t max_iterations, double range) {
  const auto& si = space.spaceInformation();
  ob::ScopedState<> s(si), g(si);
  space.toState(start, s.get());
  space.toState(goal, g.get());
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s, g);
  auto planner = makePlanner(planner_name, si);
  if (range > 0 && planner->params().hasParam("range")) planner->params().setParam("range", std::to_string(range));
  planner->setProblemDefinition(pdef);
  planner->setup();
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(std::max(0.0, time_limit)));
  SingleQueryResult out;
  const ob::PlannerTerminationCondition ptc([&] {
    ++out.iterations;
    return (max_iterations > 0 && out.iterations > max_iterations) || std::chrono::steady_clock::now() > deadline;
  });
  const ob::PlannerStatus status = planner->solve(ptc);
  out.status = status.asString();
  out.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (out.solved) {
    auto& path = *pdef->getSolutionPath()->as<og::PathGeometric>();
    if (simplify) {
      og::PathSimplifier simplifier(si);
      simplifier.reduceVertices(path);
      simplifier.shortcutPath(path);
    }
    for (std::size_t i = 0; i < path.getStateCount(); ++i) out.path.push_back(space.toPose(path.getState(i)));
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tangle::object_planning
