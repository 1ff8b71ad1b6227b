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
  std::size_t passage_links = 2;  ///< a sample linking to at most this many vertices is kept (it extends a passage)
  double straddle_share = 0.15;   ///< samples with the gap across a fixture's surface
  double crossing_share = 0.25;   ///< samples drawn by where the ring crosses a plate fixture (the card)
  double perturb_share = 0.25;    ///< Gaussian or rolling moves of a roadmap vertex
  double walk_share = 0.25;       ///< walks: one small step from a vertex, repeated while free
  double walk_roll_share = 0.3;   ///< of those, walks that roll the ring about its own axis
  double walk_step = 0.5;         ///< a walk's twist step, in sigma_position and sigma_angle
  double walk_roll_step = 0.1;    ///< [rad] a rolling walk's step
  std::size_t walk_steps = 30;    ///< longest walk
  double frontier_share = 0.8;    ///< of those, moves of a vertex in an unserved end's component
  double sigma_position = 0.004;  ///< [m]
  double sigma_angle = 0.08;      ///< [rad]
  std::uint32_t seed = 1;
  double certify_resolution = 0.0005;  ///< every kept edge is re-checked this finely [m] (the independent check's)
  double certify_padding = 0.00005;    ///< ... with the ring's wire this much thicker [m] (withPaddedRing)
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
  std::size_t edges_refused = 0;  ///< edges the search's check passed and the certifying one did not
  std::vector<std::string> unserved;  ///< names of the requests still apart at the end
};

/// \brief A copy of `scene` whose split ring is `padding` [m] thicker (its wire radius).
///        The builder certifies what it keeps against it: the exact ring-card test and the
///        meshes of the independent check differ by up to ~0.015 mm (the polygonal holes), and
///        a pose the builder keeps must be free for both. std::invalid_argument if the object
///        is not a split ring.
scene::Scene withPaddedRing(const scene::Scene& scene, double padding);

/// \brief Grows `roadmap` (which may hold a person's work already) until the requests are
///        served or the time is up. `space` should hold the fixtures. The object must be a
///        split ring (its gap and axis drive two of the samplers); std::invalid_argument otherwise.
///        Every vertex and edge it keeps is certified in `certify` (the same obstacles with the
///        ring padded, withPaddedRing) at `settings.certify_resolution`.
AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, const ObjectSpace& space, const ObjectSpace& certify,
                                          const scene::Scene& scene, const std::vector<ServeRequest>& requests,
                                          const AutoBuildSettings& settings,
                                          const std::function<void(const AutoBuildReport&)>& progress = {});

}  // namespace tangle::object_planning
