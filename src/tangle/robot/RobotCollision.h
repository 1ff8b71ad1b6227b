#pragma once
/// \file
/// \brief Collision of the robot: its links against the scene, against the other arm and
///        themselves (except the SRDF's disabled pairs), and a held object attached to a
///        gripper (touching that gripper is allowed only while it is held). One object per
///        thread: it owns its collision world as scratch; the model is shared.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangle/collision/CollisionWorld.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"

namespace tangle::robot {

/// \brief A pair in contact, by name.
struct RobotContact {
  std::string a, b;
};

class RobotCollision {
 public:
  /// \brief The robot among the scene's obstacles; the scene's object starts free (not held),
  ///        placed at `object_pose` as an obstacle, or left out when `object_pose` is empty.
  RobotCollision(std::shared_ptr<const RobotModel> model, const scene::Scene& scene,
                 const std::optional<geometry::Pose>& object_pose = std::nullopt);

  /// \brief Moves the robot's links to positions `q` (all variables).
  void setPositions(const Eigen::VectorXd& q);
  /// \brief Places the links where `link_poses` (world, one per model link, in its order) says:
  ///        for a caller with kinematics of its own (the validator's).
  void setLinkPoses(const std::vector<geometry::Pose>& link_poses);
  /// \brief Attaches the object to `link` at `link_T_object`; touching the gripper that holds
  ///        it (`gripper_links`) is allowed, anything else is a collision.
  void attachObject(const std::string& link, const geometry::Pose& link_T_object,
                    const std::vector<std::string>& gripper_links);
  /// \brief Releases the object where it is (it becomes an obstacle again).
  void detachObject();
  /// \brief Places the free object (not held).
  void setObjectPose(const geometry::Pose& pose);

  /// \brief Restricts firstContact() to pairs with a body of these links (and the held
  ///        object): what a single-arm planner moves. Empty: every pair.
  void setMovingLinks(const std::vector<int>& links);

  /// \brief The first pair in contact for the current positions, or nothing.
  [[nodiscard]] std::optional<RobotContact> firstContact();
  /// \brief The first pair in contact for the current positions between a body of `links`
  ///        (the held object counting as one of the link holding it) and a body of these links
  ///        or one outside the moving links: the contacts that stay wherever the moving links
  ///        not in `links` are. Needs setMovingLinks(), and `links` among the moving ones.
  [[nodiscard]] std::optional<RobotContact> firstContactOf(const std::vector<int>& links);
  /// \brief Every pair in contact (for reasons and tests; slower than firstContact()).
  [[nodiscard]] std::vector<RobotContact> allContacts() const;
  /// \brief setPositions(q) and no contact.
  [[nodiscard]] bool isValid(const Eigen::VectorXd& q);

  /// \brief Whether states 1..steps of a motion are all free (state 0, its start, is the
  ///        caller's), `state(s)` giving state s's positions (all variables); no point of a
  ///        moving body moves more than `step_travel` [m] from one state to the next. The
  ///        answer is that of checking every state, but a stretch of states where no moving
  ///        body's bounding box comes within its travel of another body's is free as a whole
  ///        (none of its states is computed), and the others are checked with only the pairs
  ///        that near (coarse to fine). Needs setMovingLinks(); leaves the robot at the last
  ///        state computed.
  [[nodiscard]] bool statesFree(std::size_t steps, double step_travel,
                                const std::function<const Eigen::VectorXd&(std::size_t)>& state);

  /// \brief Separation of a link's collision bodies from the object (<= 0 touching;
  ///        infinity when the link has none or there is no object), whatever is allowed.
  [[nodiscard]] double distanceToObject(int link) const;

  [[nodiscard]] const RobotModel& model() const { return *model_; }
  [[nodiscard]] std::optional<geometry::Pose> objectPose() const;
  /// \brief Radius about the object's origin that holds it (0 without an object).
  [[nodiscard]] double heldObjectRadius() const { return object_ ? world_->boundingRadius(*object_) : 0.0; }
  [[nodiscard]] std::size_t checks() const { return checks_; }

 private:
  // A pair firstContact() checks with moving links set, in its order, and how many of the
  // two bodies move (0: the resting object against a fixed body).
  struct Candidate {
    collision::BodyId a, b;
    int movers;
  };
  [[nodiscard]] const std::vector<Candidate>& candidates();
  // Index in candidates() of the first pair of two bodies that do not move in contact (the
  // resting object against a fixed body), or its size: known until the object moves.
  [[nodiscard]] std::size_t stationaryHit();
  void applyAllowed();
  std::shared_ptr<const RobotModel> model_;
  std::unique_ptr<collision::CollisionWorld> world_;
  std::vector<collision::BodyId> link_body_start_;  // per link: first body
  struct LinkBody {
    collision::BodyId body;
    int link;
    geometry::Pose origin;
  };
  std::vector<LinkBody> link_bodies_;
  std::vector<collision::BodyId> obstacles_;
  std::optional<collision::BodyId> object_;
  int held_by_ = -1;  // link index
  geometry::Pose link_T_object_ = geometry::Pose::Identity();
  std::vector<int> gripper_links_;
  std::vector<collision::BodyId> moving_;     // empty: all pairs; sorted
  std::vector<int> moving_links_;             // the links of moving_, sorted
  std::vector<std::vector<Candidate>> near_;  // statesFree()'s scratch, per depth
  std::vector<Candidate> candidates_;         // built when first needed after a change
  bool candidates_valid_ = false;
  std::size_t stationary_hit_ = 0;
  bool stationary_valid_ = false;
  RobotData data_;
  Eigen::VectorXd positions_;  // of data_ (empty: not known, as after setLinkPoses)
  std::vector<char> changed_;  // per link: moved by the last setPositions
  bool links_allowed_ = false;
  std::size_t checks_ = 0;
};

}  // namespace tangle::robot
