#pragma once
/// \file
/// \brief Building a roadmap with no person: narrow-passage sampling that aims the object's
///        missing arc at the fixtures' surfaces, plus Gaussian and rolling perturbations of
///        the roadmap's vertices and uniform samples, until every given problem is served.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/Roadmap.h"

namespace tangle::object_planning {

/// \brief Settings of the automatic builder.
struct AutoBuildSettings {
  double time_limit = 300.0;      ///< [s]
  double radius = 0.06;           ///< connection radius [m of point travel]
  std::size_t max_neighbors = 12;
  double straddle_share = 0.4;    ///< samples with the gap across a fixture's surface
  double perturb_share = 0.4;     ///< Gaussian or rolling moves of a roadmap vertex
  double frontier_share = 0.8;    ///< of those, moves of a vertex in an unserved end's component
  double sigma_position = 0.004;  ///< [m]
  double sigma_angle = 0.08;      ///< [rad]
  std::uint32_t seed = 1;
  std::size_t check_every = 200;  ///< samples between checks of the problems
  double bridge_time = 0.5;       ///< planner time to bridge an unserved problem's components per check [s]
};

/// \brief A start and goal to serve (reference frame), with a name.
struct ServeRequest {
  std::string name;
  geometry::Pose start = geometry::Pose::Identity();
  geometry::Pose goal = geometry::Pose::Identity();
};

/// \brief What the builder did.
struct AutoBuildReport {
  bool served = false;            ///< every request's start and goal share a component
  double time_s = 0.0;
  std::size_t samples = 0;        ///< valid samples tried as vertices
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::vector<std::string> unserved;  ///< names of the requests still apart at the end
};

/// \brief Grows `roadmap` (which may hold a person's work already) until the requests are
///        served or the time is up. `space` should hold the fixtures. The object must be a
///        split ring (its gap and axis drive two of the samplers); std::invalid_argument otherwise.
AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, const ObjectSpace& space, const scene::Scene& scene,
                                          const std::vector<ServeRequest>& requests, const AutoBuildSettings& settings,
                                          const std::function<void(const AutoBuildReport&)>& progress = {});

}  // namespace tangle::object_planning
