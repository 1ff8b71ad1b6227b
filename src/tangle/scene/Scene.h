#pragma once
/// \file
/// \brief The scene and problem model: obstacles, the manipulated object, named poses,
///        problems. Immutable once loaded; shared by the planners.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangle/collision/CollisionWorld.h"
#include "tangle/collision/ContactTests.h"
#include "tangle/geometry/Pose.h"

namespace tangle::scene {

/// \brief A shape as written in a file, with the collision shape built from it.
struct ShapeSpec {
  std::string type;                 ///< the file's `type:` (docs/scene-format.md)
  collision::Shape shape;           ///< what the collision layer uses, parameters and all
  std::filesystem::path mesh_file;  ///< set for type mesh
  /// What loading did to or found in the mesh, for a person: triangles turned to a consistent,
  /// outward winding, or an open surface (empty when the mesh is closed and was wound right).
  std::string mesh_note;
  bool mesh_closed = true;  ///< false: some edge of the mesh is not shared by exactly two triangles
};

/// \brief A fixed obstacle.
struct Obstacle {
  std::string name;
  ShapeSpec shape;
  geometry::Pose pose = geometry::Pose::Identity();  ///< in the world frame
  /// Part of the object roadmap's reference geometry: the roadmap is validated
  /// against fixtures only, and other obstacles are checked lazily at query time.
  bool fixture = false;
};

/// \brief The object the robot manipulates.
struct ManipulatedObject {
  std::string name;
  ShapeSpec shape;
  std::filesystem::path
      grasps_file;  ///< empty when the scene names none; may not exist yet (manipulation::loadGraspSetFor checks)
};

/// \brief The robot's description files.
struct RobotFiles {
  std::filesystem::path urdf;
  std::filesystem::path srdf;
  std::filesystem::path joint_limits;  ///< MoveIt's joint_limits.yaml format; empty: none (the URDF's velocities only)
};

/// \brief An object pose given in the frame of an obstacle (or the world).
struct NamedPose {
  std::string frame;  ///< obstacle name, or "world"
  geometry::Pose pose = geometry::Pose::Identity();
};

/// \brief A whole scene: everything but the task.
/// \brief A plug-in a scene declares for its object (the automatic builder's samplers, by the
///        plug-in's name), with the parameter values the file gives.
struct PluginDeclaration {
  std::string plugin;
  std::map<std::string, double> parameters;
  std::string where;  ///< "file:line: field" of the declaration, for errors
};

struct Scene {
  std::filesystem::path file;
  std::string name;
  std::optional<RobotFiles> robot;
  /// Where the robot stands: the world pose of its root link.
  geometry::Pose robot_pose = geometry::Pose::Identity();
  std::vector<Obstacle> obstacles;
  ManipulatedObject object;
  /// Name of the obstacle whose frame the roadmap lives in (and named poses default to);
  /// empty: world.
  std::string reference_frame;
  /// Named object poses.
  std::map<std::string, NamedPose> poses;
  /// The scene's stored object roadmap (may not exist yet); empty when the scene names none.
  std::filesystem::path roadmap_file;
  /// The samplers the automatic builder uses for this object (`sampling:`); none: the
  /// general ones.
  std::optional<PluginDeclaration> sampling;
  /// The contact-test plug-ins the scene declares (`contact_tests:`), by name.
  std::vector<std::string> contact_plugins;
  /// The table every collision world of this scene uses: the general one with the declared
  /// plug-ins' tests.
  std::shared_ptr<const collision::ContactTests> contact_tests = collision::defaultContactTests();

  /// \brief World pose of the reference frame.
  [[nodiscard]] geometry::Pose referencePose() const;
  /// \brief World pose of an obstacle's frame; "world" or "" is the identity.
  [[nodiscard]] geometry::Pose framePose(const std::string& frame) const;
  /// \brief World pose of a named pose (std::out_of_range when unknown).
  [[nodiscard]] geometry::Pose worldPose(const std::string& name) const;
  /// \brief The obstacle called `name`, or nullptr.
  [[nodiscard]] const Obstacle* findObstacle(const std::string& name) const;
};

/// \brief The robot's start: a named group state of the semantic file, joint values, or both
///        (joint values override the state's).
struct RobotStart {
  std::string state;
  std::map<std::string, double> joints;
};

/// \brief A problem's leave to move the robot: where it stands may be searched (moved and turned
///        on its floor), and the joints no arm moves (a torso lift) with it. Unset values are
///        the planner's defaults (manipulation::RobotPlacementSettings).
struct RobotPlacementSpec {
  bool search = true;
  std::optional<double> max_shift;  ///< [m], at most kMaxPlacementShift
  std::optional<double> max_turn;   ///< [rad], at most pi
  std::vector<std::string> joints;
};
inline constexpr double kMaxPlacementShift = 5.0;

/// \brief The longest time limit a problem may ask for (a day): beyond it a number is a typo.
inline constexpr double kMaxTimeLimit = 86400.0;
/// Most via poses a problem may name.
inline constexpr std::size_t kMaxVia = 64;

/// \brief One planning problem: move the object from start to goal.
struct Problem {
  std::filesystem::path file;
  std::string name;
  std::shared_ptr<const Scene> scene;
  geometry::Pose start = geometry::Pose::Identity();  ///< object pose, world frame
  geometry::Pose goal = geometry::Pose::Identity();   ///< object pose, world frame
  std::string start_label;                            ///< the pose's name, or "inline"
  std::string goal_label;
  /// The frames start and goal are written in (an obstacle's name, or "world"): a named
  /// pose's frame, the reference frame for an inline pose.
  std::string start_frame, goal_frame;
  /// Object poses the path must pass, in order, between start and goal (world frame): e.g.
  /// off a fixture, so that turning the object over means taking it out first. With labels and
  /// frames as for start and goal.
  std::vector<geometry::Pose> via;
  std::vector<std::string> via_labels, via_frames;
  std::optional<RobotFiles> robot;                    ///< the problem's own robot; else the scene's (scene::robotFor)
  std::optional<geometry::Pose> robot_pose;           ///< where the robot stands, if not where the scene says
  std::optional<RobotPlacementSpec> robot_placement;  ///< set: the planner may choose where it stands
  RobotStart robot_start;
  /// The SRDF group state a free arm waits in, out of the object's way (the paper tucks it).
  std::string rest_state = "tucked";
  double time_limit = 60.0;  ///< seconds for the whole plan

  /// \brief The world pose of the robot's root link: the problem's, else the scene's.
  [[nodiscard]] geometry::Pose robotPose() const {
    return robot_pose ? *robot_pose : scene ? scene->robot_pose : geometry::Pose::Identity();
  }

  /// \brief Start, the via poses, goal: where the object path goes through, in order (world).
  [[nodiscard]] std::vector<geometry::Pose> stops() const {
    std::vector<geometry::Pose> s{start};
    s.insert(s.end(), via.begin(), via.end());
    s.push_back(goal);
    return s;
  }
};

/// \brief A collision world of the object among the scene's obstacles.
struct ObjectWorld {
  std::unique_ptr<collision::CollisionWorld> world;
  collision::BodyId object = 0;
  std::vector<collision::BodyId> obstacles;
};

/// \brief Which obstacles an object world holds.
enum class ObstacleSet { All, FixturesOnly };

/// \brief Builds the object's collision world. The object starts at the reference frame's origin.
ObjectWorld buildObjectWorld(const Scene& scene, ObstacleSet set = ObstacleSet::All);

}  // namespace tangle::scene
