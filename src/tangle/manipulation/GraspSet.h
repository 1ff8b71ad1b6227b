#pragma once
/// \file
/// \brief The finite grasp set of an object (the paper used 24): tool frames
///        in the object's frame, with the pre-grasp offset and the finger openings.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"
#include "tangle/scene/Scene.h"

namespace tangle::manipulation {

/// \brief One grasp: the gripper's tool frame in the object's frame (tool x approaches,
///        tool y is the fingers' closing direction).
struct Grasp {
  std::string name;
  geometry::Pose object_T_tool = geometry::Pose::Identity();
  /// The finger joint value when this grasp holds, where it differs from the set's (an
  /// object of many thicknesses: generated grasps carry their own).
  std::optional<double> finger_closed;
};

/// \brief A grasp set file (format: docs/grasp-format.md).
struct GraspSet {
  std::filesystem::path file;
  std::string object;
  double pre_grasp_distance = 0.08;  ///< [m] back along tool x
  double finger_open = 0.045;        ///< finger joint value [m]
  double finger_closed = 0.0;        ///< finger joint value when holding [m]
  /// Openings tried, widest first, where an open hand must fit beside the object (an
  /// approach, a release): from the file, else finger_open and a third of the way down.
  std::vector<double> finger_openings;
  /// How far outside the object's surface a grasp's tool point may lie [m] (it should be on
  /// or in what the fingers close on).
  double fit_tolerance = 0.001;
  std::vector<Grasp> grasps;

  /// \brief The finger joint value when `grasp` holds the object.
  [[nodiscard]] double closedFor(const Grasp& grasp) const { return grasp.finger_closed.value_or(finger_closed); }
  /// \brief The tool frame of the pre-grasp: the grasp moved back along its approach axis.
  [[nodiscard]] geometry::Pose preGrasp(const Grasp& grasp) const;
};

/// \brief Reads a grasp set; a bad file is a scene::SceneError naming file, field and line.
GraspSet loadGraspSet(const std::filesystem::path& file);

/// \brief Refuses (scene::SceneError naming the grasp file and the grasp) a set that does not fit
///        `object`: another object's name, or a tool point farther than fit_tolerance outside
///        the object's surface (a grasp that would close on air).
void requireGraspsFit(const GraspSet& grasps, const scene::ManipulatedObject& object);

/// \brief Writes a grasp set in the format loadGraspSet reads (atomically; `header` lines
///        become comments at the top).
void saveGraspSet(const GraspSet& grasps, const std::filesystem::path& file,
                  const std::vector<std::string>& header = {});

/// \brief The grasp file a scene's object names, read and checked against the object.
GraspSet loadGraspSetFor(const scene::Scene& scene);

}  // namespace tangle::manipulation
