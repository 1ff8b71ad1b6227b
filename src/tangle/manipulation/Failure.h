#pragma once
/// \file
/// \brief Why a step, a follow or a stage of level 2 failed, as data: what was being done, the
///        cause, the state, the arm and grasp, the bodies in contact and a number. The planner
///        decides on the fields, never on words; text is made only to explain (describe(),
///        `tangle plan --explain`, the viewer, Python).

#include <cstddef>
#include <optional>
#include <string>

namespace tangle::manipulation {

/// \brief What was being done.
enum class Action {
  Follow,    ///< an arm carries the object along the object path with a grasp
  Room,      ///< the new hand, open at its grasp, beside the holding arm at a handover
  Tuck,      ///< an arm moves to where it tucks away
  Transit,   ///< an arm moves to a state
  Open,      ///< a gripper opens fully
  Close,     ///< the fingers close on the object
  Approach,  ///< an arm comes to its grasp (the open hand there, the straight approach, the transit to it)
  Release,   ///< the fingers open to let go of the object
  Retreat,   ///< the hand backs straight off
  Carry,     ///< the holding arm carries the object to where it puts it down
  Stay,      ///< an arm that cannot tuck away stays where it backed off
  LetGo,     ///< the holding arm lets go and backs off (the lazy strategy's check before a handover)
  Certify,   ///< a take-over's arm paths checked again finely (the paper strategy's confirmation)
  Hold,      ///< the hold the object starts in
};

/// \brief Why it failed.
enum class Cause {
  Unreachable,     ///< no IK solution puts the tool where the grasp needs it
  JointJump,       ///< the next state needs a joint to jump (`value` the jump, `limit` the largest allowed) [rad]
  Collision,       ///< `body` touches `other`
  NoMotion,        ///< no arm motion was found (`detail`: the arm planner's own words)
  FingersBlocked,  ///< the fingers cannot move there without touching something
  Grazes,          ///< a planned arm path touches between its checked states (`value`: the finer resolution [m])
  OutOfTime,       ///< the search's time was up
};

/// \brief Which arm failed, relative to the take-over: the one taking the object, the one
///        holding it before, or another (tucking away at the start, say).
enum class Role { Taker, Holder, Other };

/// \brief One failure. Only the fields its cause and action use are set.
struct Failure {
  Action action = Action::Follow;
  Cause cause = Cause::NoMotion;
  Role role = Role::Taker;
  std::string arm;                   ///< the arm's group
  std::string grasp;                 ///< its grasp, where one is involved
  std::optional<std::size_t> state;  ///< the object path state
  std::string body, other;           ///< Collision: the two bodies in contact
  double value = 0.0;                ///< JointJump: the jump [rad]; Grazes: the resolution [m]
  double limit = 0.0;                ///< JointJump: the largest jump allowed [rad]
  std::string detail;                ///< a lower layer's own words (the arm planner's, the IK's), for people
  bool put_down = false;             ///< at a put-down (the object rests there) rather than a handover
  /// When an arm that could not tuck away could not stay where it was either: why it could not tuck.
  std::optional<std::string> tuck_detail;

  static Failure collision(Action action, std::string body, std::string other, std::optional<std::size_t> state = {});
  static Failure of(Action action, Cause cause, std::string detail = {});
};

const char* toString(Action action);  ///< "follow", "room", "tuck", ...
const char* toString(Cause cause);    ///< "unreachable", "joint_jump", "collision", ...
const char* toString(Role role);      ///< "taker", "holder", "other"

/// \brief The failure for people, as one clause ("right_arm sideways_030 at state 12: l_finger
///        touches table").
std::string describe(const Failure& failure);
/// \brief The cause alone, without the state, arm or grasp, so that failures alike count
///        together ("a collision: l_finger touches table", "out of the arm's reach").
std::string describeCause(const Failure& failure);

}  // namespace tangle::manipulation
