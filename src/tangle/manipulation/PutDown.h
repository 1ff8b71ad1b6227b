#pragma once
/// \file
/// \brief Putting the object down to take it again with another grasp (the paper: "leave it in
///        a stable or otherwise predictable configuration"): where the object rests stably on
///        the scene's support faces (the upward faces of box obstacles, a table), which states of
///        an object path rest so, and placements near a state where the arms got stuck, for
///        level 1 to route the object through. A one-armed robot changes grasps only so.

#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"
#include "tangle/geometry/Support.h"
#include "tangle/scene/Scene.h"

namespace tangle::manipulation {

struct PutDownSettings {
  /// Object paths through a placement level 2 asks level 1 for in one plan, when its grasps
  /// cannot carry the object farther (first for a one-armed robot, after the other paths for
  /// two arms; the lazy strategy; within ManipulationSettings::max_object_paths). 0: never. Path states that rest
  /// anyway are put-down points whatever this says.
  std::size_t max_paths = 2;
  std::size_t orientations = 6;  ///< stable resting orientations kept, most stable first
  std::size_t yaws = 12;         ///< turns about the vertical tried per orientation
  double grid = 0.03;            ///< [m] between positions tried on a face
  /// [m] Also positions along each edge of a face with the centre of mass this far inside it:
  /// an object over the edge leaves the fingers room under it (the bundled table goals do so).
  double edge_inset = 0.015;
  double max_distance = 0.4;          ///< [m] from where the arms got stuck
  double clearance = 0.0003;          ///< [m] under the object where it is put down (it drops that far)
  double contact_tolerance = 0.0005;  ///< [m] points this near the lowest one touch the face
  double min_margin = 0.005;          ///< [m] the centre of mass at least this far inside what carries it
  double max_gap = 0.001;             ///< [m] a path state this near over a face may rest there
  std::size_t scored = 400;           ///< placements checked (nearest first) for one answer
  std::size_t tried = 4;              ///< of those, reachable and free, asked of level 1
  /// A placement is asked of level 1 only when an arm reaches it with one of this many grasps
  /// of the set (spread over it), IK restarted this often for each.
  std::size_t reach_grasps = 12;
  int reach_ik_restarts = 3;
  /// Placements this near one asked for before ([m], [rad]) are not asked for again.
  double same_place_distance = 0.01;
  double same_place_angle = 0.1;
  /// Down directions tried for resting orientations (the axes, the principal axes, then the
  /// largest faces' normals): at most this many.
  std::size_t max_down_directions = 300;
  /// Face normals closer than this to a direction already tried are not tried again [rad].
  double same_down_angle = 2.0 * std::numbers::pi / 180.0;
  /// Kept resting orientations differ by at least this in their down direction [rad].
  double distinct_down_angle = 10.0 * std::numbers::pi / 180.0;
  /// Placements nearer first: a turn counts as this many metres a radian (the hand turns the
  /// object on the way) [m/rad].
  double turn_weight = 0.02;
};

/// \brief A stable placement of the object.
struct ObjectPlacement {
  geometry::Pose pose = geometry::Pose::Identity();  ///< world
  std::string surface;                               ///< the obstacle it rests on
  double margin = 0.0;                               ///< [m] the centre of mass inside its support
  double distance = 0.0;                             ///< [m] from the pose it was asked near
  /// \brief "on table at (0.412, -0.180, 0.723), 21.3 mm inside its support".
  [[nodiscard]] std::string describe() const;
};

/// \brief The upward faces of the scene's box obstacles (those with a vertical axis).
std::vector<geometry::SupportFace> supportFaces(const scene::Scene& scene);

/// \brief The object's stable resting orientations on a horizontal plane, most stable first:
///        rotations (object to world, before a turn about the vertical) with the object's
///        centre of mass at least `min_margin` inside its contacts' polygon. Down directions
///        tried: the mesh's face normals and its principal and frame axes.
std::vector<Eigen::Matrix3d> restingOrientations(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& com,
                                                 const PutDownSettings& settings);

/// \brief Stable, collision-free placements on the scene's support faces within
///        `settings.max_distance` of `near`, nearest first (position, and a little rotation).
std::vector<ObjectPlacement> stablePlacements(const scene::Scene& scene, const geometry::Pose& near,
                                              const PutDownSettings& settings);

/// \brief For each state of `path` (world poses): whether the object rests there stably on a
///        support face (within `settings.max_gap` over it), so a hand may let go of it there.
std::vector<bool> restingStates(const scene::Scene& scene, const std::vector<geometry::Pose>& path,
                                const PutDownSettings& settings);

}  // namespace tangle::manipulation
