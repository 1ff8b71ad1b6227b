#pragma once
/// \file
/// \brief The follows level 2's search asked for, kept so that each is measured once, and the
///        collision models that measure a take-over point's follows at once on every core.

#include <Eigen/Core>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <tuple>
#include <utility>
#include <vector>

#include "tangle/manipulation/Follow.h"
#include "tangle/robot/RobotCollision.h"
#include "tangle/scene/Scene.h"

namespace tangle::manipulation::detail {

class FollowCache {
 public:
  /// (search node, arm, grasp, path state): the follow the search asked for.
  using Key = std::tuple<std::size_t, int, std::size_t, std::size_t>;

  [[nodiscard]] const FollowResult* find(const Key& key) const;
  const FollowResult& store(const Key& key, FollowResult follow);
  /// \brief Every follow the search asked for.
  [[nodiscard]] const std::map<Key, FollowResult>& asked() const { return asked_; }

  /// \brief One IK branch's follow depends only on the robot's rest state (the other arms
  ///        tucked: the same at every node but the root), the hold, the state and the branch:
  ///        the one measured before for (arm, grasp, at, attempt) at `rest`, or null.
  [[nodiscard]] const FollowResult* known(int arm, std::size_t grasp, std::size_t at, std::size_t attempt,
                                          const Eigen::VectorXd& rest) const;
  const FollowResult& remember(int arm, std::size_t grasp, std::size_t at, std::size_t attempt, Eigen::VectorXd rest,
                               FollowResult follow);

  /// \brief Keeps a follow of the hold the object starts in (its address stays valid).
  FollowResult& keepHeld(FollowResult follow) { return held_.emplace_back(std::move(follow)); }

 private:
  std::map<Key, FollowResult> asked_;
  std::map<std::tuple<int, std::size_t, std::size_t, std::size_t>,
           std::vector<std::pair<Eigen::VectorXd, FollowResult>>>
      branches_;  // (arm, grasp, state, attempt) -> (rest, follow)
  std::deque<FollowResult> held_;
};

/// \brief Collision models of their own for threads that follow at once: each job writes only
///        its own results and its thread's model.
class FollowWorkers {
 public:
  FollowWorkers(std::shared_ptr<const robot::RobotModel> model, const scene::Scene& scene, geometry::Pose object,
                std::size_t threads);
  [[nodiscard]] std::size_t threads() const { return threads_; }
  /// \brief Runs `job(i, collision)` for every i < n on min(n, threads) threads (the caller's
  ///        one of them); the first exception a job threw is thrown again after all joined.
  void run(std::size_t n, const std::function<void(std::size_t, robot::RobotCollision&)>& job);

 private:
  std::shared_ptr<const robot::RobotModel> model_;
  const scene::Scene& scene_;
  geometry::Pose object_;
  std::size_t threads_;
  std::vector<std::unique_ptr<robot::RobotCollision>> collisions_;  // made when first needed
};

}  // namespace tangle::manipulation::detail
