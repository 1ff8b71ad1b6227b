// `tangle robot ...`: the robot model, forward and inverse kinematics by hand.
#include <cstdio>

#include "commands.h"
#include "tangle/robot/InverseKinematics.h"

namespace tangle::app {
namespace {


struct RobotOptions {
  std::string urdf = bundledUrdf().string(), srdf = bundledSrdf().string(), group = "right_arm", state;
  std::vector<double> values, target;
};

Eigen::VectorXd startPositions(const robot::RobotModel& m, const RobotOptions& o) {
  Eigen::VectorXd q = m.neutral();
  if (!o.state.empty()) q = m.withState(o.state, q);
  return q;
}

void info(const RobotOptions& o) {
  const auto m = robot::RobotModel::load(o.urdf, o.srdf);
  std::printf("robot %s: %zu links, %zu joints, %zu variables\n", m->name().c_str(), m->links().size(), m->joints().size(),
              m->variables().size());
  for (const auto& v : m->variables())
    std::printf("  %-26s %s [%8.4f, %8.4f]  velocity %.3f\n", v.name.c_str(), v.continuous ? "continuous" : "limits    ",
                v.continuous ? -INFINITY : v.lower, v.continuous ? INFINITY : v.upper, v.velocity);
  for (const auto& g : m->groups()) {
    std::printf("group %-14s %zu variables", g.name.c_str(), g.variables.size());
    if (!g.tip_link.empty()) std::printf(", chain %s -> %s", g.base_link.c_str(), g.tip_link.c_str());
    std::printf("\n");
  }
  for (const auto& s : m->groupStates()) std::printf("state %-10s of %s\n", s.name.c_str(), s.group.c_str());
  for (const auto& e : m->endEffectors()) std::printf("end effector %s on %s\n", e.name.c_str(), e.parent_link.c_str());
  std::printf("%zu link pairs never checked for collision\n", m->disabledCollisions().size());
}

void printPose(const char* what, const geometry::Pose& p) {
  const auto q = geometry::orientationOf(p);
  std::printf("%s position [%.6f, %.6f, %.6f] orientation [%.6f, %.6f, %.6f, %.6f] (w, x, y, z)\n", what, p.translation().x(),
              p.translation().y(), p.translation().z(), q.w(), q.x(), q.y(), q.z());
}

void fk(const RobotOptions& o) {
  const auto m = robot::RobotModel::load(o.urdf, o.srdf);
  const auto& g = m->group(o.group);
  Eigen::VectorXd q = startPositions(*m, o);
  if (!o.values.empty()) {
    if (o.values.size() != g.variables.size())
      throw std::runtime_error("group " + g.name + " has " + std::to_string(g.variables.size()) + " variables, got " +
                               std::to_string(o.values.size()) + " values");
    robot::setGroupValues(g, Eigen::Map<const Eigen::VectorXd>(o.values.data(), static_cast<Eigen::Index>(o.values.size())), q);
  }
  if (!m->withinLimits(q)) std::fprintf(stderr, "warning: the positions are outside the joint limits\n");
  printPose((g.tip_link + ":").c_str(), robot::tipPose(*m, g, q));
}

void ik(const RobotOptions& o) {
  const auto m = robot::RobotModel::load(o.urdf, o.srdf);
  const auto& g = m->group(o.group);
  if (o.target.size() != 7) throw std::runtime_error("a target is 7 numbers: x y z qw qx qy qz");
  const geometry::Pose target = geometry::poseFromXyzWxyz({o.target[0], o.target[1], o.target[2]},
                                                          {o.target[3], o.target[4], o.target[5], o.target[6]});
  const Eigen::VectorXd q = startPositions(*m, o);
  robot::IkSettings s;
  s.time_limit = 0.05;
  const auto r = robot::solveIkGlobal(*m, g, target, robot::groupValues(g, q), s);
  if (!r.success()) {
    std::fprintf(stderr, "no IK solution for %s (%s): %s\n", g.name.c_str(), robot::toString(r.status), r.reason.c_str());
    setExitCode(1);
    return;
  }
  std::printf("%s:", g.name.c_str());
  for (Eigen::Index i = 0; i < r.q.size(); ++i) std::printf(" %.6f", r.q[i]);
  std::printf("\n(position error %.2g m, orientation error %.2g rad, %d restarts)\n", r.position_error, r.orientation_error,
              r.restarts);
}

}  // namespace

void addRobotCommands(CLI::App& app) {
  auto* cmd = app.add_subcommand("robot", "The robot model: joints, groups, forward and inverse kinematics");
  cmd->require_subcommand(1);
  static RobotOptions o;
  auto common = [](CLI::App* c) {
    c->add_option("--urdf", o.urdf, "URDF file")->capture_default_str();
    c->add_option("--srdf", o.srdf, "SRDF file")->capture_default_str();
  };
  auto* info_cmd = cmd->add_subcommand("info", "Joints, limits, groups, states");
  common(info_cmd);
  info_cmd->callback([] { info(o); });
  auto* fk_cmd = cmd->add_subcommand("fk", "Tip pose of a group for joint values (default: all zero)");
  common(fk_cmd);
  fk_cmd->add_option("--group", o.group, "chain group")->capture_default_str();
  fk_cmd->add_option("--state", o.state, "start from a named group state");
  fk_cmd->add_option("VALUES", o.values, "the group's joint values, root to tip");
  fk_cmd->callback([] { fk(o); });
  auto* ik_cmd = cmd->add_subcommand("ik", "Joint values that put a group's tip at a pose");
  common(ik_cmd);
  ik_cmd->add_option("--group", o.group, "chain group")->capture_default_str();
  ik_cmd->add_option("--state", o.state, "seed from a named group state");
  ik_cmd->add_option("TARGET", o.target, "x y z qw qx qy qz (root frame)")->required()->expected(7);
  ik_cmd->callback([] { ik(o); });
}

}  // namespace tangle::app
