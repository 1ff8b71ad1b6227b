#pragma once
/// \file
/// \brief Building a roadmap with no person: narrow-passage samplers (PassageSamplers.h),
///        walks from the vertices of unserved ends, uniform samples and planner bridges,
///        until every given problem is served.

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tangle/object_planning/ObjectSpace.h"
#include "tangle/object_planning/PassageSamplers.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/util/SettingsTable.h"

namespace tangle::object_planning {

/// \brief Settings of the automatic builder.
struct AutoBuildSettings {
  double time_limit = 300.0;  ///< [s]
  double radius = 0.06;       ///< connection radius [m of point travel]
  std::size_t max_neighbors = 12;
  std::size_t passage_links = 2;  ///< a sample linking to at most this many vertices is kept (it extends a passage)
  double crowded_keep = 0.1;      ///< the share of other samples (more links, one component) kept anyway, in [0, 1]
  /// "auto": the sampler plug-in the scene declares (`sampling:`), else the general samplers;
  /// "general": the general ones for any object.
  std::string sampling = "auto";
  /// Values of the declared plug-in's parameters, over the scene's (`--sampler-param`).
  SamplerParameters sampler_parameters;
  GeneralSamplerShares general;  ///< shares of the general samplers
  SamplerScales scales;          ///< sigmas of Gaussian steps and walks, contact gap
  double walk_share = 0.25;      ///< walks: one small step from a vertex, repeated while free
  std::size_t walk_steps = 30;   ///< longest walk
  double frontier_share = 0.8;   ///< of the vertex picks, those in an unserved end's component
  std::uint32_t seed = 1;
  double certify_resolution = 0.0005;  ///< every kept edge is re-checked this finely [m] (the independent check's)
  double certify_padding = 0.00005;    ///< ... with the object this much thicker [m] (withPaddedObject)
  std::size_t check_every = 200;       ///< samples between checks of the problems
  double bridge_time = 0.5;            ///< planner time to bridge an unserved problem's components per check [s]
  /// The bridging planner's iterations (0: no cap, bridge_time alone): with a cap, a bridge
  /// found or not does not depend on how busy the machine is, so the roadmap is the same for a seed.
  std::size_t bridge_iterations = 0;
  /// Set by another thread to stop the builder early (it reports what it has).
  const std::atomic<bool>* cancel = nullptr;
};

/// \brief The tunables of AutoBuildSettings by name ("scales.sigma_position"), with their
///        defaults, ranges, units and docs: what `tangle settings build` lists and `tangle
///        roadmap build --set` writes.
const std::vector<util::SettingField<AutoBuildSettings>>& autoBuildSettingsTable();

/// \brief The samplers `settings.sampling` chooses for the scene (std::invalid_argument
///        naming an unknown choice).
PassageSampling choosePassageSampling(const scene::Scene& scene, const AutoBuildSettings& settings);

/// \brief A start and goal to serve (reference frame), with a name.
struct ServeRequest {
  ServeRequest() = default;
  ServeRequest(std::string name_, const geometry::Pose& start_, const geometry::Pose& goal_)
      : name(std::move(name_)), start(start_), goal(goal_) {}
  std::string name;
  geometry::Pose start = geometry::Pose::Identity();  ///< reference frame
  geometry::Pose goal = geometry::Pose::Identity();
  /// An end written in another obstacle's frame (a goal on the table): that frame and the
  /// pose there; its vertex is attached to it (RoadmapVertex::frame). Empty: the reference frame.
  std::string start_frame, goal_frame;
  geometry::Pose start_local = geometry::Pose::Identity(), goal_local = geometry::Pose::Identity();
};

/// \brief What the builder did.
struct AutoBuildReport {
  std::string sampling;  ///< the samplers used (PassageSampling::name)
  bool served = false;   ///< every request's start and goal share a component
  double time_s = 0.0;
  std::size_t samples = 0;  ///< valid samples tried as vertices
  std::size_t vertices = 0;
  std::size_t edges = 0;
  std::size_t edges_refused = 0;      ///< edges the search's check passed and the certifying one did not
  std::vector<std::string> unserved;  ///< names of the requests still apart at the end
};

/// \brief Grows `roadmap` (which may hold a person's work already) until the requests are
///        served or the time is up, with the samplers choosePassageSampling() gives. Every
///        vertex and edge it keeps is certified in `certify` (the same obstacles with the
///        object padded, withPaddedObject) at `settings.certify_resolution`. A start or goal
///        in collision, or shares (walk and samplers) that add up to more than 1, is
///        std::invalid_argument saying so.
AutoBuildReport buildRoadmapAutomatically(Roadmap& roadmap, ObjectSpace& space, ObjectSpace& certify,
                                          const scene::Scene& scene, const std::vector<ServeRequest>& requests,
                                          const AutoBuildSettings& settings,
                                          const std::function<void(const AutoBuildReport&)>& progress = {});

}  // namespace tangle::object_planning
