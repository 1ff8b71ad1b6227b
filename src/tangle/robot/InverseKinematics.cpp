#include "tangle/robot/InverseKinematics.h"

#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>

namespace tangle::robot {

const char* toString(IkStatus status) {
  switch (status) {
    case IkStatus::Success:
      return "success";
    case IkStatus::NotConverged:
      return "not_converged";
    case IkStatus::Timeout:
      return "timeout";
  }
  return "unknown";
}

Eigen::VectorXd groupValues(const Group& group, const Eigen::VectorXd& q) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(group.variables.size()));
  for (std::size_t i = 0; i < group.variables.size(); ++i) v[static_cast<Eigen::Index>(i)] = q[group.variables[i]];
  return v;
}

void setGroupValues(const Group& group, const Eigen::VectorXd& values, Eigen::VectorXd& q) {
  for (std::size_t i = 0; i < group.variables.size(); ++i) q[group.variables[i]] = values[static_cast<Eigen::Index>(i)];
}

namespace {

// The chain is evaluated on a full vector: the group's variables are scattered into it.
struct Chain {
  const RobotModel& model;
  const Group& group;
  Eigen::VectorXd full;
  Chain(const RobotModel& m, const Group& g, const Eigen::VectorXd* positions)
      : model(m), group(g), full(positions != nullptr ? *positions : m.neutral()) {
    if (full.size() != static_cast<Eigen::Index>(m.variables().size()))
      throw std::invalid_argument("IK: the robot's positions have " + std::to_string(full.size()) + " values for " +
                                  std::to_string(m.variables().size()) + " variables");
  }
};

Eigen::Matrix<double, 6, 1> poseError(const geometry::Pose& target, const geometry::Pose& current) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

IkResult descend(Chain& chain, const geometry::Pose& target, Eigen::VectorXd q, const IkSettings& s) {
  const auto& vars = chain.model.variables();
  const auto n = static_cast<Eigen::Index>(chain.group.variables.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  geometry::Pose tip;
  IkResult r;
  for (int it = 0; it < s.max_iterations; ++it) {
    setGroupValues(chain.group, q, chain.full);
    tipJacobian(chain.model, chain.group, chain.full, tip, J);
    const Eigen::Matrix<double, 6, 1> e = poseError(target, tip);
    r.position_error = e.head<3>().norm();
    r.orientation_error = e.tail<3>().norm();
    r.iterations = it + 1;
    if (r.position_error < s.position_tolerance && r.orientation_error < s.orientation_tolerance) {
      r.status = IkStatus::Success;
      r.q = q;
      return r;
    }
    // dq = J^T (J J^T + lambda^2 I)^-1 e, scaled so no joint moves more than max_step.
    // A joint at a limit that the step would push further out is taken out of the
    // Jacobian and the step solved again: the others make up for it (clamping alone stalls
    // the descent wherever a limit is active, for example at the edge of the reach).
    Eigen::VectorXd dq;
    for (int pass = 0; pass < 3; ++pass) {
      Eigen::Matrix<double, 6, 6> A = J * J.transpose();
      A.diagonal().array() += s.damping * s.damping;
      dq = J.transpose() * A.ldlt().solve(e);
      bool locked = false;
      for (Eigen::Index i = 0; i < n; ++i) {
        const auto& v = vars[static_cast<std::size_t>(chain.group.variables[static_cast<std::size_t>(i)])];
        if ((q[i] <= v.lower + 1e-9 && dq[i] < 0) || (q[i] >= v.upper - 1e-9 && dq[i] > 0)) {
          if (J.col(i).isZero(0)) continue;
          J.col(i).setZero();
          locked = true;
        }
      }
      if (!locked) break;
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > s.max_step) dq *= s.max_step / largest;
    q += dq;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& v = vars[static_cast<std::size_t>(chain.group.variables[static_cast<std::size_t>(i)])];
      q[i] = std::clamp(q[i], v.lower, v.upper);
    }
  }
  r.status = IkStatus::NotConverged;
  r.q = q;
  r.reason = "did not converge in " + std::to_string(s.max_iterations) + " iterations (position error " +
             std::to_string(r.position_error) + " m, orientation error " + std::to_string(r.orientation_error) +
             " rad)";
  return r;
}

}  // namespace

IkResult solveIkLocal(const RobotModel& model, const Group& group, const geometry::Pose& target,
                      const Eigen::VectorXd& seed, const IkSettings& settings, const Eigen::VectorXd* positions) {
  if (group.chain.empty()) throw std::invalid_argument("IK needs a chain group; '" + group.name + "' is not one");
  Chain chain(model, group, positions);
  return descend(chain, target, seed, settings);
}

IkResult solveIkGlobal(const RobotModel& model, const Group& group, const geometry::Pose& target,
                       const Eigen::VectorXd& seed, const IkSettings& settings, const Eigen::VectorXd* positions) {
  if (group.chain.empty()) throw std::invalid_argument("IK needs a chain group; '" + group.name + "' is not one");
  const auto t0 = std::chrono::steady_clock::now();
  Chain chain(model, group, positions);
  IkResult best = descend(chain, target, seed, settings);
  std::mt19937 rng(settings.seed);
  int restarts = 0;
  while (!best.success()) {
    if (settings.max_restarts > 0 && restarts >= settings.max_restarts) {
      best.status = IkStatus::NotConverged;
      best.reason = "no solution in " + std::to_string(restarts) + " restarts (best position error " +
                    std::to_string(best.position_error) + " m)";
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > settings.time_limit) {
      best.status = IkStatus::Timeout;
      best.reason = "no solution within " + std::to_string(settings.time_limit) + " s (" + std::to_string(restarts) +
                    " restarts; best position error " + std::to_string(best.position_error) + " m)";
      break;
    }
    Eigen::VectorXd start(seed.size());
    for (Eigen::Index i = 0; i < seed.size(); ++i) {
      const auto& v = model.variables()[static_cast<std::size_t>(group.variables[static_cast<std::size_t>(i)])];
      const double lo = v.continuous ? -M_PI : v.lower, hi = v.continuous ? M_PI : v.upper;
      start[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    ++restarts;
    IkResult attempt = descend(chain, target, start, settings);
    if (attempt.success() || attempt.position_error < best.position_error) best = attempt;
  }
  best.restarts = restarts;
  return best;
}

}  // namespace tangle::robot
