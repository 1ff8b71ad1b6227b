#pragma once
/// \file
/// \brief A plan as the validator reads it: its own reading of the plan's JSON
///        (docs/plan-format.md), not the planner's plan::planFromJson, so that a fault in how the
///        planner writes or reads a plan shows up here instead of being read back the same way.
///        It keeps only what the validator checks (no statistics).

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"

namespace tangle::validation {

struct RecordedHold {
  std::string arm, grasp;
};

struct RecordedWaypoint {
  double time = 0.0;
  Eigen::VectorXd q;
  Eigen::VectorXd qd, qdd;  ///< both or neither (empty)
  geometry::Pose object = geometry::Pose::Identity();
};

struct RecordedSegment {
  std::string kind;  ///< transit, approach, grasp, transfer, release or retreat
  std::string arm;
  std::vector<RecordedHold> held_by;
  std::vector<RecordedWaypoint> waypoints;  ///< never empty
};

struct RecordedGrasp {
  std::string name;
  geometry::Pose object_T_tool = geometry::Pose::Identity();
  double finger_closed = 0.0;
};

struct PlanRecord {
  std::string problem, robot;
  std::vector<std::string> variables;
  std::optional<geometry::Pose> robot_pose;
  std::vector<RecordedSegment> segments;
  std::vector<RecordedGrasp> grasps;

  [[nodiscard]] std::size_t waypointCount() const;
  [[nodiscard]] double duration() const;  ///< the last waypoint's time [s]
};

/// \brief Reads a plan's JSON. Anything the format does not allow (a missing or mistyped field,
///        a number that is not finite, a quaternion off unit length by more than 1e-6, a q of
///        the wrong size, an unknown segment kind) throws scene::SceneError naming `source` and
///        the field (`segments[3].waypoints[7].q`).
PlanRecord readPlanRecord(const nlohmann::json& plan, const std::string& source);

/// \brief Reads a plan file (scene::SceneError naming the file when it is not one).
PlanRecord loadPlanRecord(const std::filesystem::path& file);

}  // namespace tangle::validation
