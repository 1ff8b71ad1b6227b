#include "tangle/manipulation/Failure.h"

#include "tangle/util/Format.h"

namespace tangle::manipulation {

using util::format;

Failure Failure::collision(Action action, std::string body, std::string other, std::optional<std::size_t> state) {
  Failure f;
  f.action = action;
  f.cause = Cause::Collision;
  f.body = std::move(body);
  f.other = std::move(other);
  f.state = state;
  return f;
}

Failure Failure::of(Action action, Cause cause, std::string detail) {
  Failure f;
  f.action = action;
  f.cause = cause;
  f.detail = std::move(detail);
  return f;
}

const char* toString(Action action) {
  switch (action) {
    case Action::Follow:
      return "follow";
    case Action::Room:
      return "room";
    case Action::Tuck:
      return "tuck";
    case Action::Transit:
      return "transit";
    case Action::Open:
      return "open";
    case Action::Close:
      return "close";
    case Action::Approach:
      return "approach";
    case Action::Release:
      return "release";
    case Action::Retreat:
      return "retreat";
    case Action::Carry:
      return "carry";
    case Action::Stay:
      return "stay";
    case Action::LetGo:
      return "let_go";
    case Action::Certify:
      return "certify";
    case Action::Hold:
      return "hold";
  }
  return "unknown";
}

const char* toString(Cause cause) {
  switch (cause) {
    case Cause::Unreachable:
      return "unreachable";
    case Cause::JointJump:
      return "joint_jump";
    case Cause::Collision:
      return "collision";
    case Cause::NoMotion:
      return "no_motion";
    case Cause::FingersBlocked:
      return "fingers_blocked";
    case Cause::Grazes:
      return "grazes";
    case Cause::OutOfTime:
      return "out_of_time";
  }
  return "unknown";
}

const char* toString(Role role) {
  switch (role) {
    case Role::Taker:
      return "taker";
    case Role::Holder:
      return "holder";
    case Role::Other:
      return "other";
  }
  return "unknown";
}

namespace {

std::string touches(const Failure& f) { return f.body + " touches " + f.other; }

std::string withDetail(const std::string& what, const std::string& detail) {
  return detail.empty() ? what : what + ": " + detail;
}

// Who failed, as the start of a sentence.
std::string subject(const Failure& f) {
  if (f.role == Role::Holder) return f.arm.empty() ? "the holding arm" : "the holding arm (" + f.arm + ")";
  return f.arm.empty() ? "the arm" : f.arm;
}

std::string atState(const Failure& f) { return f.state ? format("state %zu: ", *f.state) : std::string(); }

// What the follow met at a state.
std::string followCause(const Failure& f) {
  switch (f.cause) {
    case Cause::Unreachable:
      return withDetail("out of reach", f.detail);
    case Cause::JointJump:
      return format("needs a joint jump of %.3f rad (limit %.3f)", f.value, f.limit);
    case Cause::Collision:
      return touches(f);
    case Cause::OutOfTime:
      return "out of time";
    default:
      return describeCause(f);
  }
}

std::string describeStep(const Failure& f) {
  const std::string who = subject(f);
  switch (f.action) {
    case Action::Tuck:
      return who + " cannot tuck away: " + describeCause(f);
    case Action::Transit:
      return who + " cannot move there: " + describeCause(f);
    case Action::Open:
      return "the gripper of " + who + " cannot open without touching something";
    case Action::Close:
      return "the fingers of " + who + " cannot close on the object without touching something else";
    case Action::Release:
      return "the fingers of " + who + " cannot open to any opening without touching something" +
             (f.put_down ? " where it puts the object down" : "");
    case Action::Retreat:
      return who + " cannot back off" + (f.put_down ? " from the object it put down" : "") + ": " + describeCause(f);
    case Action::Approach:
      if (f.cause == Cause::Collision) return "the open hand at the grasp touches something (" + touches(f) + ")";
      return describeCause(f);
    case Action::Carry:
      if (f.cause == Cause::Unreachable) return "the holding arm cannot reach where the object is put down";
      if (f.cause == Cause::Collision)
        return "where the object is put down the holding arm touches something (" + touches(f) + ")";
      return withDetail("no motion carries the object to where it is put down", f.detail);
    case Action::Stay:
      return who + " cannot tuck away: " + f.tuck_detail.value_or("no arm motion") +
             "; nor stay where it backed off: " + (f.state ? format("at state %zu ", *f.state) : std::string()) +
             touches(f);
    case Action::LetGo:
      if (f.cause == Cause::FingersBlocked) return "its fingers cannot open without touching something";
      return "the hand cannot back off: " + describeCause(f);
    case Action::Certify:
      return format("an arm path of its take-over grazes an obstacle between its checked states (certified at %.1f mm)",
                    f.value * 1e3);
    default:
      return describeCause(f);
  }
}

}  // namespace

std::string describeCause(const Failure& f) {
  switch (f.cause) {
    case Cause::Unreachable:
      return "out of reach";
    case Cause::JointJump:
      return "a joint jump";
    case Cause::Collision:
      return touches(f);
    case Cause::NoMotion:
      return f.detail.empty() ? std::string("no arm motion") : f.detail;
    case Cause::FingersBlocked:
      return "the fingers cannot move without touching something";
    case Cause::Grazes:
      return format("grazes an obstacle between its checked states (at %.1f mm)", f.value * 1e3);
    case Cause::OutOfTime:
      return f.detail.empty() ? std::string("out of time") : f.detail;
  }
  return "unknown";
}

std::string describe(const Failure& f) {
  switch (f.action) {
    case Action::Follow:
      return atState(f) + followCause(f);
    case Action::Room:
      return atState(f) + "no room beside the holding arm (" + touches(f) + ")";
    case Action::Hold:
      return atState(f) + "the follow from where the arm is jumps";
    default:
      return describeStep(f);
  }
}

}  // namespace tangle::manipulation
