#pragma once
/// \file
/// \brief The geometry behind level 2's search: the robot, the scene and one object path as a
///        SearchSpace. Its jobs apart: the follows (FollowCache, measured in parallel by
///        FollowWorkers), the arm motions (ArmMotionCache), and the take-overs composed of the
///        steps of TakeOverSteps.h on the one HeldObject.

#include <Eigen/Core>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangle/manipulation/GraspSet.h"
#include "tangle/manipulation/ManipulationSettings.h"
#include "tangle/manipulation/Search.h"
#include "tangle/manipulation/TakeOverSteps.h"
#include "tangle/manipulation/detail/ArmMotionCache.h"
#include "tangle/manipulation/detail/FollowCache.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/scene/Scene.h"

namespace tangle::manipulation::detail {

/// \brief Progress messages for people.
using Report = std::function<void(const std::string&)>;

class HandoverSpace final : public SearchSpace {
 public:
  using Clock = std::chrono::steady_clock;

  /// `carries`: path states the object gets to from the state before by the holding arm's
  /// planned motion, not along the path: where level 1's path through a placement begins (the
  /// object is put down there, PutDown.h). `problem`, `grasps`, `settings` and `stats` must
  /// outlive it.
  HandoverSpace(std::shared_ptr<const robot::RobotModel> model, const scene::Problem& problem, const GraspSet& grasps,
                std::vector<geometry::Pose> path, const ManipulationSettings& settings, Report report,
                plan::PlanStats& stats, const std::vector<std::size_t>& carries = {});

  /// \brief Follows and arm motions started after this get no more time than is left until it.
  void setDeadline(Clock::time_point deadline);

  [[nodiscard]] std::size_t pathStates() const override { return path_.size(); }
  [[nodiscard]] int arms() const override { return static_cast<int>(arms_.size()); }
  [[nodiscard]] std::size_t grasps() const override { return grasps_.grasps.size(); }
  [[nodiscard]] bool restsAt(std::size_t state) const override { return state < rests_.size() && rests_[state]; }
  /// \brief The take-over planned so far whose grasp carries the object farthest.
  [[nodiscard]] const std::optional<Candidate>& farthestHold() const { return farthest_; }

  std::size_t followLength(const SearchNode& from, int arm, std::size_t grasp, std::size_t at) override;
  void prepareFollows(const SearchNode& from, std::size_t at,
                      const std::vector<std::pair<int, std::size_t>>& asked) override;
  [[nodiscard]] std::optional<Failure> followFailure(const SearchNode& from, int arm, std::size_t grasp,
                                                     std::size_t at) const override;
  TakeOverResult takeOver(const SearchNode& from, const Candidate& c) override;
  std::optional<std::pair<std::size_t, std::size_t>> startHeld(int arm, std::size_t grasp_index) override;
  std::optional<Failure> finish(const SearchNode& node) override;
  std::optional<Failure> confirm(const SearchNode& node) override;
  std::optional<Failure> checkLetGo(const SearchNode& node, std::size_t at) override;
  void noCandidates(const SearchNode& node, std::size_t at, std::size_t best) override;

  /// \brief For people: what stopped the grasps that got the object as far as path state
  ///        `state` and no farther, by cause (or the take-overs there that failed); empty when
  ///        nothing is known.
  [[nodiscard]] std::string blockedAt(std::size_t state) const;
  /// \brief The plan's segments along a chain of the search (root first).
  [[nodiscard]] std::vector<plan::Segment> assemble(const std::vector<SearchNode>& chain) const;

 private:
  struct Node {
    Eigen::VectorXd q;                    // after the take-over: the new arm at its grasp
    std::vector<plan::Segment> segments;  // the take-over
    const FollowResult* follow = nullptr;
    int arm = -1;
    std::size_t grasp = 0;
    std::size_t at = 0;
    std::vector<UncheckedPath> unchecked;  // arm paths to certify before it is followed (confirm)
    bool held_at_start = false;            // the hold the object starts in (startHeld), not a take-over
  };
  // A take-over being composed: the robot state, the holds and the segments so far.
  struct TakeOver {
    bool root = false, put_down = false, carry = false;
    Eigen::VectorXd q;
    std::vector<plan::Hold> old_hold;
    std::vector<plan::Segment> segments;
    void add(StepResult& step);
  };
  // The steps of a take-over, in order; each nothing when it worked, else why not.
  std::optional<Failure> putDown(const SearchNode& from, const Candidate& c, TakeOver& t);
  std::optional<Failure> openHands(const Candidate& c, TakeOver& t);
  std::optional<Failure> approachAndClose(const Candidate& c, const FollowResult& f, TakeOver& t);
  std::optional<Failure> oldArmAway(const SearchNode& from, const Candidate& c, const FollowResult& f, TakeOver& t);
  TakeOverResult failedTakeOver(const Candidate& c, bool put_down, Failure why);

  FollowResult measureFollow(
      robot::RobotCollision& collision, const SearchNode& from, int arm, std::size_t grasp, std::size_t at,
      const std::function<FollowResult(std::size_t, const Eigen::VectorXd&, const Eigen::VectorXd&)>& follow) const;
  std::optional<Failure> roomBesideHolder(robot::RobotCollision& collision, const SearchNode& from, int arm,
                                          std::size_t at, const Eigen::VectorXd& grasp_values,
                                          bool& every_branch) const;
  FollowResult followFrom(robot::RobotCollision& collision, int arm, std::size_t grasp, std::size_t at,
                          const Eigen::VectorXd& rest, const Eigen::VectorXd& seed) const;
  std::optional<Failure> clearOfFollow(const Eigen::VectorXd& q, const robot::GripperArm& holder,
                                       const std::vector<plan::Hold>& holds, std::size_t at, const FollowResult& f);
  std::optional<Failure> carryTo(const SearchNode& from, std::size_t to, Eigen::VectorXd& q,
                                 const std::vector<plan::Hold>& holds, std::vector<plan::Segment>& segments);
  std::size_t pushNode(Node node);
  void tuck(Eigen::VectorXd& q, int arm) const;
  Eigen::VectorXd restFor(const SearchNode& from, int arm, std::size_t at) const;
  [[nodiscard]] std::size_t lastHeld(const SearchNode& n) const;
  [[nodiscard]] Eigen::VectorXd stateAt(const SearchNode& n, std::size_t k) const;
  void report(const std::string& message) const {
    if (report_) report_(message);
  }

  std::shared_ptr<const robot::RobotModel> model_;
  const scene::Problem& problem_;
  const GraspSet& grasps_;
  std::vector<geometry::Pose> path_;
  const ManipulationSettings& settings_;
  Report report_;
  plan::PlanStats& stats_;
  std::vector<robot::GripperArm> arms_;
  std::vector<std::vector<int>> moved_by_arm_, fixed_to_tool_;  // per arm: linksMovedBy, linksFixedToTip of its group
  robot::RobotCollision collision_;
  std::vector<bool> rests_;                                    // per path state: the object rests there stably
  std::map<std::size_t, std::vector<geometry::Pose>> pieces_;  // carried put-down state -> the path before it
  Eigen::VectorXd start_, tucked_;
  std::optional<HeldObject> object_;
  std::optional<ArmMotionCache> motions_;
  std::optional<TakeOverSteps> steps_;
  FollowCache follows_;
  FollowWorkers workers_;
  Clock::time_point deadline_ = Clock::time_point::max();
  std::vector<Node> nodes_;
  std::map<std::size_t, std::vector<plan::Segment>> finish_;                      // node -> its release at the goal
  std::map<std::pair<std::size_t, std::size_t>, std::optional<Failure>> let_go_;  // (node, state) -> why not
  std::map<std::size_t, std::pair<std::size_t, Failure>> failed_take_overs_;      // state -> (count, the last)
  std::optional<Candidate> farthest_;
};

}  // namespace tangle::manipulation::detail
