#pragma once
/// \file
/// \brief The robot: an immutable kinematic tree read from URDF (urdfdom) and MoveIt's SRDF
///        (tinyxml2), shareable between threads; scratch data is the caller's (RobotData).

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangle/collision/Shape.h"
#include "tangle/geometry/Pose.h"

namespace tangle::robot {

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

/// \brief A joint of the tree. `variable` indexes the robot's position vector (-1: fixed or mimic).
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;
  int child_link = -1;
  geometry::Pose origin = geometry::Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int variable = -1;
  int mimic_of = -1;  ///< variable this joint follows, or -1
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

/// \brief One collision shape of a link, posed in the link's frame.
struct CollisionElement {
  collision::Shape shape;
  geometry::Pose origin = geometry::Pose::Identity();
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root
  std::vector<CollisionElement> collision;
};

/// \brief A position variable (one per moving, non-mimic joint).
struct Variable {
  std::string name;
  double lower = 0.0, upper = 0.0;  ///< +-inf for continuous joints
  double velocity = 0.0;            ///< the URDF's, or the joint limits file's [rad/s or m/s]; <= 0: none given
  double acceleration = 0.0;        ///< the joint limits file's [rad/s^2 or m/s^2]; 0: none given
  bool continuous = false;
};

/// \brief A planning group: an SRDF chain (base to tip) or a list of joints.
struct Group {
  std::string name;
  std::vector<int> variables;  ///< robot variables of the group, root to tip
  std::string base_link, tip_link;
  int tip = -1;            ///< tip link index (chains)
  std::vector<int> chain;  ///< joints from base to tip (chains), fixed ones included
  std::vector<int> above;  ///< joints from the root down to the chain's base (chains)
};

struct GroupState {
  std::string name, group;
  std::map<std::string, double> values;
};

struct EndEffector {
  std::string name, parent_link, group, parent_group;
};

/// \brief The immutable robot model.
class RobotModel {
 public:
  /// \brief Reads a URDF and its SRDF and, when given, a joint limits file in MoveIt's
  ///        `joint_limits.yaml` format (velocity and acceleration limits that override or add
  ///        to the URDF's). A broken file is a scene::SceneError naming it.
  static std::shared_ptr<const RobotModel> load(const std::filesystem::path& urdf, const std::filesystem::path& srdf,
                                                const std::filesystem::path& joint_limits = {});

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::filesystem::path& urdfFile() const { return urdf_file_; }
  [[nodiscard]] const std::filesystem::path& srdfFile() const { return srdf_file_; }
  [[nodiscard]] const std::filesystem::path& jointLimitsFile() const { return joint_limits_file_; }  ///< empty: none
  [[nodiscard]] const std::vector<Link>& links() const { return links_; }
  [[nodiscard]] const std::vector<Joint>& joints() const { return joints_; }  ///< parents before children
  [[nodiscard]] const std::vector<Variable>& variables() const { return variables_; }
  [[nodiscard]] const std::vector<Group>& groups() const { return groups_; }
  [[nodiscard]] const std::vector<GroupState>& groupStates() const { return states_; }
  [[nodiscard]] const std::vector<EndEffector>& endEffectors() const { return end_effectors_; }
  [[nodiscard]] const std::vector<std::pair<std::string, std::string>>& disabledCollisions() const { return disabled_; }

  /// \brief Lookups; std::out_of_range naming what is missing.
  [[nodiscard]] int linkIndex(const std::string& link) const;
  [[nodiscard]] int variableIndex(const std::string& variable) const;
  [[nodiscard]] const Group& group(const std::string& group) const;

  /// \brief Every variable at 0, clamped into its limits.
  [[nodiscard]] Eigen::VectorXd neutral() const;
  /// \brief `q` with a named group state applied (std::out_of_range when unknown).
  [[nodiscard]] Eigen::VectorXd withState(const std::string& state, Eigen::VectorXd q) const;
  /// \brief `q` with named variables set (std::out_of_range naming an unknown one).
  [[nodiscard]] Eigen::VectorXd withValues(const std::map<std::string, double>& values, Eigen::VectorXd q) const;
  /// \brief True when every variable of `q` lies within its limits (+ tolerance).
  [[nodiscard]] bool withinLimits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  /// \brief Where the robot stands: the world pose of its root link (the identity as loaded).
  ///        Forward kinematics, tip poses and Jacobians are in the world frame through it.
  [[nodiscard]] const geometry::Pose& rootPose() const { return root_pose_; }
  /// \brief This robot standing at `world_T_root` (a copy; the model itself is immutable).
  [[nodiscard]] std::shared_ptr<const RobotModel> placedAt(const geometry::Pose& world_T_root) const;

 private:
  static void readSrdf(RobotModel& model, const std::filesystem::path& urdf_file,
                       const std::filesystem::path& srdf_file);
  static void readSrdfElements(RobotModel& model, const std::filesystem::path& urdf_file,
                               const std::filesystem::path& srdf_file);
  static void readJointLimits(RobotModel& model, const std::filesystem::path& file);

  std::string name_;
  std::filesystem::path urdf_file_, srdf_file_, joint_limits_file_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<Variable> variables_;
  std::vector<Group> groups_;
  std::vector<GroupState> states_;
  std::vector<EndEffector> end_effectors_;
  std::vector<std::pair<std::string, std::string>> disabled_;
  geometry::Pose root_pose_ = geometry::Pose::Identity();
};

/// \brief Caller-owned scratch of forward kinematics: the pose of every link.
/// \brief An arm that can hold things: a chain group with an end effector (SRDF).
struct GripperArm {
  std::string group;                       ///< "left_arm"
  std::string gripper_group;               ///< "left_gripper"
  int finger = -1;                         ///< the gripper's (first) variable
  std::vector<std::string> gripper_links;  ///< the end effector's parent link and all below it
};

/// \brief The robot's gripping arms, in the SRDF's end-effector order.
std::vector<GripperArm> grippingArms(const RobotModel& model);

/// \brief Refuses (scene::SceneError naming the SRDF) a robot that lacks what manipulation
///        needs: an arm with an end effector and a gripper joint, and, with two or more such
///        arms, `rest_state`, a group state that sets every joint of every such arm (where a
///        free arm waits). One arm changes grasps by putting the object down.
void requireGrippingArms(const RobotModel& model, const std::string& rest_state);

/// \brief The links a chain group's joints move: everything below its first joint.
std::vector<int> linksMovedBy(const RobotModel& model, const Group& group);
/// \brief The links whose pose relative to a chain group's tip its variables do not change:
///        everything below its last moving joint (the tip, the gripper). Where the tip is
///        put, they are, whatever the IK branch.
std::vector<int> linksFixedToTip(const RobotModel& model, const Group& group);

/// \brief An upper bound, in every configuration, on the distance from joint `joint`'s origin
///        to any point it moves: its links' collision shapes (bounding spheres) and frames
///        (a tool point), along every path of the tree below it, prismatic travel included.
///        A revolute joint moves no such point faster than this many metres per radian.
double reachBelow(const RobotModel& model, int joint);
/// \brief Per variable of a chain group, root to tip: how far a point its joint moves travels
///        per unit of the variable (reachBelow() for a revolute joint, with `held_radius` more
///        for a body held at the tip; 1 for a prismatic one). Summed over |dq|, a bound on any
///        such point's travel along a straight joint-space motion.
std::vector<double> chainReach(const RobotModel& model, const Group& group, double held_radius = 0.0);

struct RobotData {
  std::vector<geometry::Pose> link_poses;
};

/// \brief Poses of all links for positions `q`, in the world (the root link at rootPose()).
void forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, RobotData& data);
/// \brief `data` holding the poses for `previous`, the poses for `q`: only the links below a
///        joint whose value changed are computed again (the same numbers forwardKinematics()
///        gives). `changed[l]` says whether link l was; returns whether any was.
bool updateForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& previous,
                             RobotData& data, std::vector<char>& changed);

/// \brief Pose of a chain group's tip for positions `q` (only the chain is computed).
geometry::Pose tipPose(const RobotModel& model, const Group& group, const Eigen::VectorXd& q);

/// \brief Tip pose and the 6 x n geometric Jacobian (linear rows first) of a chain group, in
///        the world frame, over the group's variables. Allocation-free given sized outputs.
void tipJacobian(const RobotModel& model, const Group& group, const Eigen::VectorXd& q, geometry::Pose& tip,
                 Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian);

}  // namespace tangle::robot
