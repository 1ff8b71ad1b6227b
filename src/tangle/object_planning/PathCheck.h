#pragma once
/// \file
/// \brief An independent check of an object path: every obstacle and the object as plain
///        FCL meshes (none of the exact pair tests the planners use), at a resolution
///        finer than the planners'.

#include <string>
#include <vector>

#include "tangle/scene/Scene.h"

namespace tangle::object_planning {

/// \brief Outcome of checkObjectPath().
struct PathCheckResult {
  bool valid = true;
  std::size_t states_checked = 0;
  std::size_t segment = 0;  ///< first segment in collision (index of its end waypoint)
  double at = 0.0;          ///< fraction of that segment
  std::string obstacle;     ///< what the object hits there
  std::string reason;       ///< for people
};

/// \brief Checks the straight segments between world-frame waypoints at `resolution` [m of
///        point travel] with FCL meshes of every shape (collision::trueSurfaceShape: procedural
///        shapes meshed finely on their true surface, not the enclosing meshes the planner
///        checks against); also rejects
///        segments turning more than `max_rotation` [rad].
PathCheckResult checkObjectPath(const scene::Scene& scene, const std::vector<geometry::Pose>& waypoints,
                                double resolution = 0.0005, double max_rotation = 2.0943951023931953);

}  // namespace tangle::object_planning
