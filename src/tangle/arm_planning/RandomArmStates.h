#pragma once
/// \file
/// \brief Random valid arm configurations with the tool near a point (for tests and benchmarks).

#include <random>
#include <vector>

#include "tangle/arm_planning/ArmPlanner.h"

namespace tangle::arm_planning {

/// \brief `count` collision-free configurations of the planner's group whose tool lies within
///        `radius` of `centre` (world), drawn by sampling joint values uniformly.
inline std::vector<Eigen::VectorXd> randomStatesNear(ArmPlanner& planner, const robot::RobotModel& model,
                                                     const Eigen::VectorXd& rest, const Eigen::Vector3d& centre,
                                                     double radius, std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  const auto& g = planner.group();
  Eigen::VectorXd full = rest;
  for (int attempt = 0; out.size() < count && attempt < 200000; ++attempt) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(g.variables.size()));
    for (std::size_t i = 0; i < g.variables.size(); ++i) {
      const auto& v = model.variables()[static_cast<std::size_t>(g.variables[i])];
      const double c = rest[g.variables[i]];
      const double lo = v.continuous ? c - 3.14159 : v.lower, hi = v.continuous ? c + 3.14159 : v.upper;
      q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    robot::setGroupValues(g, q, full);
    if ((robot::tipPose(model, g, full).translation() - centre).norm() > radius) continue;
    if (planner.isValid(q)) out.push_back(q);
  }
  return out;
}

}  // namespace tangle::arm_planning
