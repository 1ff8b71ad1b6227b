#pragma once
/// \file
/// \brief Timing a plan's geometric path for a robot controller: every segment starts and
///        stops at rest, with continuous joint velocities within the velocity limits and
///        accelerations within the acceleration limits.
///
/// Two ways per segment:
/// - **time-optimal** along a smooth curve through the waypoints (the shape-preserving cubic,
///   PCHIP, per joint over the chord length: continuous velocities, never past a joint limit
///   the waypoints keep): the reachability analysis of TOPP-RA (Pham and Pham 2018) on the
///   waypoints as its grid, with box limits on every joint's velocity and acceleration; the
///   fastest timing of that curve at the grid, slowed as a whole where the executed quintics
///   would pass a limit between waypoints. The curve rounds the corners of the straight moves
///   the planner checked, so the plan that uses it must be checked again (the planner does:
///   the independent validator replays what is executed);
/// - **stop at each waypoint**: every straight move rest to rest along the quintic with zero
///   velocity and acceleration at both ends, exactly the planner's straight moves, slower.
/// Waypoints carry the result (time, qd, qdd); between two of them the executed motion is the
/// quintic that matches position, velocity and acceleration at both (plan::Segment).

#include <Eigen/Core>
#include <cstddef>
#include <set>
#include <string>
#include <vector>

#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"

namespace tangle::trajectory {

/// \brief How a plan is timed.
enum class Timing {
  TimeOptimal,  ///< continuous velocities, accelerations within limits (the default)
  VelocityOnly  ///< positions and times only (no velocities, accelerations): each straight move from rest to rest
                ///< within the limits, as a controller given no velocities executes it
};
/// \brief "time_optimal", "velocity_only".
const char* toString(Timing timing);

/// \brief The timing's settings.
struct TimingSettings {
  Timing timing = Timing::TimeOptimal;
  double velocity_scale = 1.0;      ///< of every joint's velocity limit, in (0, 1]
  double acceleration_scale = 1.0;  ///< of every joint's acceleration limit, in (0, 1]
  /// Used where the robot's joint limits file gives no acceleration (MoveIt's default).
  double default_acceleration = 1.0;
  /// Straight moves where the object does not move are cut into steps of at most this much
  /// joint motion [rad or m, largest joint] before the curve is fitted, so that it leaves the
  /// checked line only near its corners.
  double max_step = 0.05;
  /// The timing aims at this fraction of the (scaled) limits; the executed quintics are then
  /// slowed to keep to the limits themselves.
  double limit_margin = 1.0;

  /// \brief Refuses (std::invalid_argument naming the field) a scale outside (0, 1], a
  ///        non-positive or non-finite number.
  void check() const;
};

/// \brief Per robot variable: the velocity and acceleration limits the timing keeps to
///        (unscaled; a variable without a limit gets 1 and `default_acceleration`).
struct JointLimits {
  std::vector<double> lower, upper;  ///< positions (+-inf for a continuous joint)
  std::vector<double> velocity, acceleration;
};
JointLimits jointLimits(const robot::RobotModel& model, const TimingSettings& settings);

/// \brief The robot's positions, velocities and accelerations at one time.
struct JointState {
  Eigen::VectorXd q, qd, qdd;
};

/// \brief The executed motion between consecutive waypoints at `time` (clamped into their
///        span): the quintic when both give velocities and accelerations; else the straight
///        line at constant speed (no acceleration).
JointState stateBetween(const plan::Waypoint& a, const plan::Waypoint& b, double time);

/// \brief The plan's robot state at `time` from its start (clamped into the plan): what to
///        send a controller or a simulator at its own rate.
JointState stateAt(const plan::Plan& plan, double time);

/// \brief Times one segment's waypoints from rest at `start_time` to rest: time-optimal along
///        the spline through them. False (the waypoints unchanged) when it cannot (fewer than
///        three distinct waypoints, a curve no timing can follow).
bool timeOptimal(std::vector<plan::Waypoint>& waypoints, double start_time, const JointLimits& limits,
                 const TimingSettings& settings);

/// \brief Times one segment's waypoints from `start_time`, stopping at each: every straight
///        move along the rest-to-rest quintic, as short as the limits allow.
void stopAtEachWaypoint(std::vector<plan::Waypoint>& waypoints, double start_time, const JointLimits& limits,
                        const TimingSettings& settings);

/// \brief Times one segment from `start_time` the faster of the two ways: time-optimal along
///        the spline through its waypoints (subdivided at TimingSettings::max_step), or
///        stopping at each waypoint (always, when `stop_at_each`). True when it stops at each.
bool timeSegment(std::vector<plan::Waypoint>& waypoints, double start_time, const JointLimits& limits,
                 const TimingSettings& settings, bool stop_at_each = false);

/// \brief Cuts a segment's straight moves into steps of at most `max_step` where the object
///        does not move (its pose the same at both ends), with at least `min_pieces` pieces in
///        a segment of one move. The new waypoints lie on the moves; times are not set.
void subdivide(std::vector<plan::Waypoint>& waypoints, double max_step, std::size_t min_pieces = 8);

/// \brief Times a whole plan with `settings`: segments listed in `exact` (by index) stop at
///        each waypoint, the others are timed by timeSegment (time-optimal along the spline,
///        or stopping at each waypoint where that is faster or cannot be done). With Timing::VelocityOnly, every
///        segment stops at each waypoint and the velocities and accelerations are left out.
/// \returns the segments that stop at each waypoint.
std::set<std::size_t> timePlan(plan::Plan& plan, const robot::RobotModel& model, const TimingSettings& settings,
                               const std::set<std::size_t>& exact = {});

}  // namespace tangle::trajectory
