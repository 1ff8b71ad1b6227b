#pragma once
/// \file
/// \brief Grasps for any object: antipodal pairs on the object's surface mesh for a
///        parallel-jaw gripper, several approach directions about each pair's closing line,
///        kept where the robot's own hand (its collision geometry, from the URDF) opens
///        around the object without touching it, approaches it straight, and closes on it.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tangle/collision/Shape.h"
#include "tangle/geometry/Pose.h"
#include "tangle/manipulation/GraspSet.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"

namespace tangle::manipulation {

/// \brief A gripping arm's hand as collision shapes in its tool frame (the arm group's tip),
///        for any finger joint value; and the opening between its pads at the tool point.
class HandModel {
 public:
  /// \brief std::invalid_argument when the tool point does not lie between the fingers
  ///        when they are fully open (the hand cannot hold anything there).
  HandModel(const robot::RobotModel& model, const robot::GripperArm& arm);

  /// \brief The hand's collision shapes, posed in the tool frame, fingers at `finger`.
  [[nodiscard]] std::vector<std::pair<collision::Shape, geometry::Pose>> bodies(double finger) const;
  /// \brief The free width along tool y at the tool point between the pads [m].
  [[nodiscard]] double opening(double finger) const;
  /// \brief The finger value whose opening is `width` (clamped to the joint's range).
  [[nodiscard]] double fingerFor(double width) const;
  [[nodiscard]] double lowestFinger() const { return lower_; }
  [[nodiscard]] double highestFinger() const { return upper_; }
  [[nodiscard]] double maxOpening() const { return opening(upper_); }

 private:
  const robot::RobotModel& model_;
  robot::GripperArm arm_;
  int tool_link_ = -1;
  double lower_ = 0.0, upper_ = 0.0;
};

/// \brief How densely HandDepth samples the object and the hand's bodies.
struct HandDepthSettings {
  double object_spacing = 0.5e-3;         ///< [m] about this far apart over the object's surface ...
  std::size_t min_object_points = 5000;   ///< ... but at least this many points
  std::size_t max_object_points = 50000;  ///< ... and at most this many
  double hand_spacing = 1e-3;             ///< [m] the same over each hand body's surface
  std::size_t min_hand_points = 500;
  std::size_t max_hand_points = 20000;
  double cell = 0.004;  ///< [m] the object's points are binned in cells this big (coarser for a big object)
};

/// \brief How deep a hand's closed fingers press into the object at a grasp, both ways: points
///        spread densely over the object's surface (its mesh's vertices and random points on
///        its triangles, HandDepthSettings apart) inside the hand's bodies, and points on the
///        bodies' surfaces inside the object (a pad's edge cut into a wire). Immutable once built.
class HandDepth {
 public:
  HandDepth(const HandModel& hand, const scene::ManipulatedObject& object, std::uint32_t seed = 1,
            const HandDepthSettings& settings = {});
  /// \brief The deepest the hand at `object_T_tool`, fingers at `finger`, presses into the object [m].
  [[nodiscard]] double operator()(const geometry::Pose& object_T_tool, double finger) const;
  /// \brief The same, for the bodies on each side of the tool point across the closing
  ///        direction (tool -y, tool +y); bodies at the tool point's middle (a palm) count in neither.
  [[nodiscard]] std::pair<double, double> sides(const geometry::Pose& object_T_tool, double finger) const;

 private:
  [[nodiscard]] Eigen::Array3i indexOf(const Eigen::Array3d& x) const;  // unclamped grid index of a point
  [[nodiscard]] std::uint32_t cellOf(const Eigen::Vector3d& v) const;
  // Per hand body (in bodies(finger) order): how deep it presses into the object.
  [[nodiscard]] std::vector<double> perBody(const geometry::Pose& object_T_tool, double finger) const;

  const HandModel& hand_;
  collision::Shape object_;
  std::vector<Eigen::Vector3d> points_;  // on the object's surface, in its frame, sorted by grid cell
  Eigen::AlignedBox3d box_;              // the object's, in its frame
  // A uniform grid over box_: cell (i, j, k) holds points_[cell_start_[c], cell_start_[c + 1]),
  // c = (i * cells_.y() + j) * cells_.z() + k, so a body visits only the cells near it.
  double cell_ = 0.004;
  Eigen::Array3i cells_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::vector<Eigen::Vector3d>> body_points_;  // per hand body: on its surface, in its frame
  // The object's signed distance at the centres of a finer grid over box_: a point in a cell
  // whose centre is farther out than the cell's half diagonal is outside, and is not asked.
  [[nodiscard]] bool mayBeInside(const Eigen::Vector3d& x) const;
  double sd_cell_ = 0.0005;
  Eigen::Array3i sd_cells_{1, 1, 1};
  std::vector<float> centre_distance_;
};

/// \brief Settings of the generator.
struct GraspGenerationSettings {
  std::size_t surface_samples = 3000;  ///< points of the surface tried as one side of a pair
  std::size_t max_grasps = 32;
  double friction_coefficient = 0.4;  ///< each normal within atan(mu) of the closing line
  std::size_t approaches = 8;         ///< approach directions tried about each pair's closing line
  std::size_t grasps_per_point = 2;   ///< of those, most kept at one pair
  double squeeze = 0.0005;            ///< [m] how far closed fingers press into the object, at the deepest point
  double clearance = 0.003;           ///< [m] per side, open fingers beside the object at the grasp
  /// [m] the closed hand presses into the object at most this deep anywhere (the squeeze at
  /// the pair, more where the object widens or curves under a straight pad): well inside the
  /// validator's limit, for the two measure it differently (sampled points here, its own meshes there).
  double max_depth = 0.0012;
  double min_width = 0.001;          ///< [m] thinner pairs are skipped (a sharp edge)
  double pre_grasp_distance = 0.08;  ///< [m] the straight approach, checked against the object
  double min_position_gap = 0.008;   ///< [m] kept grasps differ by this much in position ...
  double min_angle_gap = 0.5;        ///< [rad] ... or in orientation
  /// [s] trying grasps stops here: the grasps found by then are kept (none found: the error
  /// says the limit was reached). Sampling the pairs is bounded by surface_samples.
  double time_limit = 120.0;
  std::uint32_t seed = 1;
};

/// \brief The largest surface_samples accepted (each sample casts a ray through the mesh).
inline constexpr std::size_t kMaxGraspSurfaceSamples = 1'000'000;

/// \brief std::invalid_argument naming the field when a setting cannot work: counts of zero or
///        beyond their bounds, numbers not finite or negative, a max_depth below the squeeze
///        (the fingers press the squeeze at every grasp, so none would be kept).
void checkGraspGenerationSettings(const GraspGenerationSettings& settings);

/// \brief What the generator tried, for a person to read (and an empty set's error).
struct GraspGenerationReport {
  std::size_t pairs = 0;           ///< surface points whose ray through the object left it
  std::size_t antipodal = 0;       ///< of those, within the friction cone
  std::size_t too_wide = 0;        ///< wider than the open hand allows
  std::size_t too_thin = 0;        ///< thinner than min_width, or the fingers cannot close that far
  std::size_t candidates = 0;      ///< grasp frames tried (pairs x approaches)
  std::size_t hand_in_object = 0;  ///< the open hand touched the object at the grasp or on the approach
  std::size_t one_sided = 0;       ///< the pads could not both press on the object, centred or not
  std::size_t too_deep = 0;        ///< the closed hand pressed deeper into the object than max_depth
  std::size_t similar = 0;         ///< too close to a kept grasp
  std::size_t kept = 0;
  bool stopped_at_time_limit = false;  ///< the time limit ended the trying (see kept)
  [[nodiscard]] std::string summary() const;
};

/// \brief Generates a grasp set for `object` and `arm`'s hand. The set's finger_open is the
///        widest kept grasp's width plus the clearance, each grasp's finger_closed where the
///        closing fingers first press the squeeze into the object (its width less twice the
///        squeeze across a straight wire; wider where it bends between the pads). An empty result is a
///        scene::SceneError naming the object and saying why (the report's counts: gripper too small, no antipodal
///        pairs, ...). Settings that cannot work are std::invalid_argument
///        (checkGraspGenerationSettings). `progress`, when given, is called with the counts so
///        far about once a second while grasps are tried.
GraspSet generateGrasps(const scene::ManipulatedObject& object, const robot::RobotModel& model,
                        const robot::GripperArm& arm, const GraspGenerationSettings& settings,
                        GraspGenerationReport* report = nullptr,
                        const std::function<void(const GraspGenerationReport&)>& progress = {});

}  // namespace tangle::manipulation
