#pragma once
/// \file
/// \brief Level 2's arm motions, for the take-over steps: planned within the search's time,
///        the same call in the same world answered with the path found before, and (the paper
///        strategy) certified only when the take-over they belong to is about to be followed.

#include <Eigen/Core>
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "tangle/arm_planning/ArmPlanner.h"
#include "tangle/manipulation/Failure.h"
#include "tangle/manipulation/TakeOverSteps.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotCollision.h"

namespace tangle::manipulation::detail {

/// \brief An arm path planned without its certifying check, and the world it was planned in.
struct UncheckedPath {
  std::string group;
  Eigen::VectorXd rest;
  std::vector<Eigen::VectorXd> path;
  std::vector<plan::Hold> holds;
  geometry::Pose resting;
};

class ArmMotionCache final : public ArmMotions {
 public:
  using Clock = std::chrono::steady_clock;

  /// `defer_certification`: plan() returns paths uncertified and keeps them (takeUnchecked).
  ArmMotionCache(robot::RobotCollision& collision, HeldObject& object,
                 const arm_planning::ArmPlanningSettings& settings, bool defer_certification, plan::PlanStats& stats);

  /// \brief Arm motions planned after this get no more time than is left until it.
  void setDeadline(Clock::time_point deadline) { deadline_ = deadline; }

  arm_planning::ArmPlanResult plan(const std::string& group, const Eigen::VectorXd& rest, const Eigen::VectorXd& from,
                                   const Eigen::VectorXd& to) override;
  arm_planning::ArmPlanResult straight(const std::string& group, const Eigen::VectorXd& rest,
                                       const Eigen::VectorXd& from, double distance) override;

  /// \brief The paths plan() returned uncertified since the last call (none unless deferred).
  std::vector<UncheckedPath> takeUnchecked();
  /// \brief Checks `paths` at the certifying resolution, each in its own world: nothing when
  ///        all are free, else the failure (Action::Certify).
  std::optional<Failure> certify(const std::vector<UncheckedPath>& paths);

 private:
  struct Call {
    std::string group;
    Eigen::VectorXd rest, from, to;
    std::vector<plan::Hold> holds;
    Eigen::Matrix4d object;
  };
  std::optional<arm_planning::ArmPlanningSettings> settingsNow() const;
  [[nodiscard]] bool same(const Call& call, const std::string& group, const Eigen::VectorXd& rest,
                          const Eigen::VectorXd& from, const Eigen::VectorXd& to) const;

  robot::RobotCollision& collision_;
  HeldObject& object_;
  const arm_planning::ArmPlanningSettings& settings_;
  bool defer_certification_;
  plan::PlanStats& stats_;
  Clock::time_point deadline_ = Clock::time_point::max();
  std::vector<std::pair<Call, std::vector<Eigen::VectorXd>>> calls_;  // plan()'s successes, and the paths found
  std::vector<UncheckedPath> unchecked_;
};

}  // namespace tangle::manipulation::detail
