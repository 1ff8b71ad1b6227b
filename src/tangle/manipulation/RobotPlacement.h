#pragma once
/// \file
/// \brief Where the robot should stand: a search over its base pose on the floor (moved and
///        turned in the plane of the problem's pose) and the joints no arm or gripper moves (a
///        torso lift), scored by how much of the object path its arms reach, collision-free,
///        with the grasp set. Level 2 then plans with the robot placed there.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "tangle/manipulation/GraspSet.h"
#include "tangle/robot/InverseKinematics.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"

namespace tangle::manipulation {

struct RobotPlacementSettings {
  bool search = false;                   ///< off: the robot stands where the problem says
  double max_shift = 0.3;                ///< [m] along x and along y of the problem's pose
  double max_turn = 0.5235987755982988;  ///< [rad] about its vertical, either way (30 deg)
  /// Joints no arm or gripper moves, searched within their limits (the PR2's torso lift).
  /// Empty: every such joint.
  std::vector<std::string> joints;
  std::size_t candidates = 48;    ///< placements drawn (seeded) besides the problem's own
  std::size_t path_samples = 16;  ///< object path states, evenly spread, each is scored on
  std::size_t grasps_tried = 12;  ///< of the grasp set, spread over it, per state and arm
  int ik_restarts = 3;            ///< of the IK per grasp (a count: the same on any machine)
  /// Level 2 dead-ends where the best placement puts the robot: the next best are tried, at
  /// most this many, within the same time limit.
  std::size_t fallbacks = 2;
  /// Among placements that reach as much, the least moved wins: a turn counts as this many
  /// metres of shift a radian [m/rad].
  double turn_weight = 0.1;
};

/// \brief One placement and its score.
struct RobotPlacement {
  geometry::Pose robot_pose = geometry::Pose::Identity();  ///< world pose of the robot's root
  std::map<std::string, double> joints;                    ///< the searched joints' values
  double shift = 0.0;                                      ///< [m] from the problem's pose, in its plane
  double turn = 0.0;                                       ///< [rad] from the problem's pose, about its vertical
  bool start_free = false;                                 ///< the robot's start configuration there touches nothing
  std::size_t reached = 0;      ///< sampled path states some arm reaches with some grasp, touching nothing
  std::size_t arm_reaches = 0;  ///< (state, arm) pairs reached: where handovers can happen
  std::size_t samples = 0;      ///< path states scored (fewer when it could not beat the best)
  std::size_t arms = 0;

  /// \brief "at x -0.318 m, y +0.019 m, heading -3.2 deg, torso_lift_joint 0.073: 16 of 16 path states in reach (32 arm
  /// reaches of 32)".
  [[nodiscard]] std::string describe() const;
};

struct RobotPlacementResult {
  RobotPlacement asked;   ///< where the problem puts the robot
  RobotPlacement chosen;  ///< the best; `asked` unless another is strictly better
  /// Those strictly better than `asked`, best first (`chosen` first), at most 1 + fallbacks.
  std::vector<RobotPlacement> ranked;
  std::size_t evaluated = 0;
  std::size_t ik_calls = 0;
  [[nodiscard]] bool moved() const { return chosen.shift > 0 || chosen.turn != 0 || chosen.joints != asked.joints; }
  [[nodiscard]] std::string summary() const;
};

/// \brief Whether an arm reaches an object pose with one of a few grasps (spread over the set):
///        the global IK (a bounded number of restarts), within the limits, the arm closed on the
///        object touching nothing. For scoring placements (of the robot, of the object), not
///        planning. `grasps` must outlive it.
class GraspReach {
 public:
  GraspReach(const robot::RobotModel& model, const GraspSet& grasps, std::size_t grasps_tried, int ik_restarts,
             std::uint32_t seed);
  /// \brief `placed`: the model where it stands (the one `data` holds the kinematics of, with
  ///        `rest`); `collision`: a world of it, whose object is moved to `object`.
  bool reaches(const robot::RobotModel& placed, robot::RobotCollision& collision, const robot::RobotData& data,
               std::size_t arm, const geometry::Pose& object, const Eigen::VectorXd& rest);
  /// \brief The same with grasp `grasp` of the set only; with `opens`, the fingers must also
  ///        open there to the set's narrowest opening touching nothing but the object (to let go).
  bool reachesWith(const robot::RobotModel& placed, robot::RobotCollision& collision, const robot::RobotData& data,
                   std::size_t arm, const geometry::Pose& object, const Eigen::VectorXd& rest, std::size_t grasp,
                   bool opens = false);
  [[nodiscard]] const std::vector<robot::GripperArm>& arms() const { return arms_; }
  [[nodiscard]] std::size_t ikCalls() const { return ik_calls_; }

 private:
  const GraspSet& grasps_;
  std::vector<robot::GripperArm> arms_;
  std::vector<std::size_t> tried_;  // indices into grasps_.grasps
  std::vector<int> first_joint_;    // per arm: the chain's first moving joint
  std::vector<double> reach_;       // per arm: how far from it anything of the arm gets
  robot::IkSettings ik_;
  std::size_t ik_calls_ = 0;
};

/// \brief Scores the problem's placement and, unless its arms reach every sampled state with
///        both arms, `settings.candidates` others drawn with `seed`; the best by (start free,
///        states reached, arm reaches, least moved). `path`: the object path (world poses).
///        The robot's start configuration is the problem's, the free arm's at `rest_state`.
RobotPlacementResult searchRobotPlacement(const scene::Problem& problem, const robot::RobotModel& model,
                                          const GraspSet& grasps, const std::vector<geometry::Pose>& path,
                                          const RobotPlacementSettings& settings, std::uint32_t seed);

/// \brief The variables a placement sets: `settings.joints`, else every variable with finite
///        limits that no gripping arm or its gripper moves. std::invalid_argument naming a
///        joint the robot lacks or one an arm moves.
std::vector<int> placementJoints(const robot::RobotModel& model, const RobotPlacementSettings& settings);

/// \brief The problem with the robot where `placement` puts it (robot_pose and start joints).
scene::Problem placedProblem(const scene::Problem& problem, const RobotPlacement& placement);

}  // namespace tangle::manipulation
