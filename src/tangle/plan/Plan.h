#pragma once
/// \file
/// \brief A manipulation plan as data: segments of timed waypoints (every robot variable and
///        the object's pose), who holds the object in each, and the planner's statistics;
///        read and written as JSON (docs/plan-format.md) and exported per arm in the shape of
///        a ROS trajectory_msgs/JointTrajectory. Shared by the planner that writes plans and
///        the validator that checks them; it holds no planning code.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tangle/geometry/Pose.h"

namespace tangle::plan {

/// \brief What a segment does. `Grasp` closes a gripper on the object, `Release` opens one.
enum class SegmentKind { Transit, Approach, Grasp, Transfer, Release, Retreat };

/// \brief "transit", "approach", ...
const char* toString(SegmentKind kind);
/// \brief The kind named `name`, or nothing.
std::optional<SegmentKind> segmentKindFromString(std::string_view name);

/// \brief An arm holding the object with a named grasp.
struct Hold {
  std::string arm;    ///< a chain group of the robot ("left_arm")
  std::string grasp;  ///< a grasp of the scene's grasp file, or of the plan's own `grasps`
};

/// \brief A grasp the plan defines itself, beside the scene's grasp file's: one the planner
///        generated from the object's shape when the file's did not do.
struct PlanGrasp {
  std::string name;
  geometry::Pose object_T_tool = geometry::Pose::Identity();  ///< the tool frame in the object's frame
  double finger_closed = 0.0;                                 ///< the finger value holding the object
};

/// \brief One timed state: every robot variable (the plan's `variables` order) and the object.
struct Waypoint {
  double time = 0.0;  ///< from the plan's start [s]
  Eigen::VectorXd q;
  geometry::Pose object = geometry::Pose::Identity();  ///< world frame
  /// The robot's joint velocities and accelerations there (both or neither; empty: not given).
  Eigen::VectorXd qd, qdd;
};

/// \brief Consecutive waypoints. Between two that give velocities and accelerations the robot
///        moves along the quintic polynomial in time that matches position, velocity and
///        acceleration at both (what a JointTrajectory controller executes); between two that
///        do not, along the straight joint-space line (docs/plan-format.md).
struct Segment {
  SegmentKind kind = SegmentKind::Transit;
  std::string arm;            ///< the arm that moves (empty: none)
  std::vector<Hold> held_by;  ///< rigidly holding the object throughout (empty: it rests)
  std::vector<Waypoint> waypoints;
};

/// \brief What planning cost (times in seconds).
struct PlanStats {
  double total_time_s = 0.0;
  double object_planning_time_s = 0.0;
  double following_time_s = 0.0;
  double arm_planning_time_s = 0.0;
  double validation_time_s = 0.0;  ///< the planner's own check of the plan, after total_time_s
  std::size_t grasps = 0;          ///< grasps used, the first included
  std::size_t grasp_switches = 0;  ///< handovers and put-downs: every grasp after the first
  std::size_t put_downs = 0;       ///< grasp switches by putting the object down and taking it again
  std::size_t backtracks = 0;
  std::size_t arm_planner_calls = 0;
  std::size_t ik_calls = 0;
  std::size_t follow_calls = 0;
  std::size_t threads = 1;       ///< threads that measured follows at once (ManipulationSettings::threads)
  std::size_t object_paths = 0;  ///< object paths level 2 tried (more than 1: it asked level 1 for another)
  std::size_t stopping_segments =
      0;  ///< segments timed to stop at each waypoint (the smooth curve of the others was checked and kept)
  std::vector<std::string> grasp_sequence;  ///< "arm:grasp@state", in order
  std::string placement;                    ///< what the robot placement search found, when it ran
};

/// \brief A whole plan.
struct Plan {
  std::string problem;                 ///< the problem's name
  std::string robot;                   ///< the robot's name
  std::vector<std::string> variables;  ///< names of the waypoints' q entries
  /// Where the robot stands (the world pose of its root link); none: where the problem says.
  std::optional<geometry::Pose> robot_pose;
  std::string strategy;
  std::uint32_t seed = 0;
  std::vector<Segment> segments;
  std::vector<PlanGrasp> grasps;  ///< grasps not in the scene's grasp file that holds use
  PlanStats stats;

  /// \brief Number of waypoints over all segments.
  [[nodiscard]] std::size_t waypointCount() const;
  /// \brief The last waypoint's time [s] (0 for an empty plan).
  [[nodiscard]] double duration() const;
};

/// \brief JSON of a plan (docs/plan-format.md).
nlohmann::json toJson(const Plan& plan);
/// \brief A plan from JSON; a malformed one throws scene::SceneError (a std::runtime_error) naming `source` and the
/// field.
Plan planFromJson(const nlohmann::json& json, const std::string& source);

/// \brief Writes the plan atomically.
void savePlan(const Plan& plan, const std::filesystem::path& file);
/// \brief Reads a plan; a missing or malformed file throws scene::SceneError naming it (the CLI's exit code 2).
Plan loadPlan(const std::filesystem::path& file);

/// \brief Times the waypoints: each step takes as long as its slowest joint needs at
///        `velocity_scale` of its limit (`max_velocity`, one per variable), at least `min_step`.
void retime(Plan& plan, const std::vector<double>& max_velocity, double velocity_scale = 0.5, double min_step = 0.01);

/// \brief One arm's (and its gripper's) part of the plan shaped as a ROS
///        trajectory_msgs/JointTrajectory: joint_names, points with positions, velocities,
///        accelerations (the plan's, when its waypoints give them) and time_from_start {sec,
///        nanosec}. `joints` name the variables to export.
nlohmann::json jointTrajectory(const Plan& plan, const std::vector<std::string>& joints);

}  // namespace tangle::plan
