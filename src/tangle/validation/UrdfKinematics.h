#pragma once
/// \file
/// \brief The validator's own forward kinematics: the URDF read again (urdfdom) into a KDL tree
///        (Orocos KDL) and evaluated with it, sharing no kinematics code with the planner (whose
///        robot::RobotModel computes the same poses its own way).

#include <Eigen/Core>
#include <filesystem>
#include <kdl/tree.hpp>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"

namespace tangle::validation {

/// \brief A variable's limits as the URDF states them, velocity and acceleration as the
///        robot's joint limits file (MoveIt's joint_limits.yaml) overrides or adds them.
struct JointLimits {
  double lower = 0.0, upper = 0.0;  ///< +-inf for a continuous joint
  double velocity = 0.0;            ///< 0: none given
  double acceleration = 0.0;        ///< 0: none given
  bool continuous = false;
};

class UrdfKinematics {
 public:
  /// \brief Reads `urdf`; `variables` name the entries of the position vectors given to
  ///        linkPoses() (a plan's variables), each a movable joint of the URDF. A joint that is
  ///        neither one of them nor a mimic of one stays at 0. std::runtime_error naming the
  ///        file when it does not parse or lacks a variable's joint.
  ///        `joint_limits` (may be empty) is read for velocity and acceleration limits.
  UrdfKinematics(const std::filesystem::path& urdf, const std::vector<std::string>& variables,
                 const std::filesystem::path& joint_limits = {});

  /// \brief The world pose of every link, for positions `q` and the root standing at `root`:
  ///        in the order of `links`, the names given (a link the URDF lacks: std::out_of_range).
  ///        One object per thread: it keeps its scratch frames.
  void linkPoses(const Eigen::VectorXd& q, const geometry::Pose& root, const std::vector<int>& order,
                 std::vector<geometry::Pose>& out);

  /// \brief The index linkPoses() uses for a link's name (std::out_of_range when unknown).
  [[nodiscard]] int link(const std::string& name) const;
  [[nodiscard]] std::size_t linkCount() const { return names_.size(); }
  /// \brief The limits of the variable at `variable` (its index in the constructor's list).
  [[nodiscard]] const JointLimits& limits(std::size_t variable) const { return limits_.at(variable); }

 private:
  struct Node {
    int parent = -1;       // node index; -1: the root link
    KDL::Segment segment;  // the joint into this link and the link's frame
    int variable = -1;     // index into q, or -1
    int mimic_of = -1;     // variable this joint follows, or -1
    double multiplier = 1.0, offset = 0.0;
  };
  std::vector<std::string> names_;  // link names, parents before children
  std::vector<Node> nodes_;
  std::vector<KDL::Frame> frames_;   // scratch of linkPoses()
  std::vector<JointLimits> limits_;  // per variable
};

}  // namespace tangle::validation
