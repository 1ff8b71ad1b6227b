// `tangle robot ...`: the robot model, forward and inverse kinematics by hand.
#include <cmath>
#include <cstdio>

#include "commands.h"
#include "tangle/robot/InverseKinematics.h"

namespace tangle::app {
namespace {

struct RobotOptions {
  RobotChoice robot;
  std::string group, state;
  std::vector<double> values, target;

  [[nodiscard]] std::shared_ptr<const robot::RobotModel> load() const {
    const auto files = robot.files();
    return robot::RobotModel::load(files.urdf, files.srdf, files.joint_limits);
  }
  // The group named, else the first arm with a gripper.
  [[nodiscard]] const robot::Group& chain(const robot::RobotModel& m) const {
    if (!group.empty()) {
      try {
        return m.group(group);
      } catch (const std::out_of_range&) {
        throw scene::SceneError("--group", 0, "", "robot " + m.name() + " has no group '" + group + "'");
      }
    }
    const auto arms = robot::grippingArms(m);
    if (arms.empty())
      throw scene::SceneError("--group", 0, "", "robot " + m.name() + " has no arm with a gripper: name a chain group");
    return m.group(arms.front().group);
  }
};

void list() {
  const auto robots = scene::bundledRobots();
  for (const auto& r : robots) {
    try {
      const auto m = robot::RobotModel::load(r.files.urdf, r.files.srdf, r.files.joint_limits);
      std::printf("%-16s %2zu joint variables, %zu arm(s) with a gripper  %s\n", r.name.c_str(), m->variables().size(),
                  robot::grippingArms(*m).size(), r.files.urdf.c_str());
    } catch (const scene::SceneError& e) {
      std::printf("%-16s cannot load: %s\n", r.name.c_str(), e.what());
    }
  }
  if (robots.empty()) std::printf("no bundled robots found\n");
}

Eigen::VectorXd startPositions(const robot::RobotModel& m, const RobotOptions& o) {
  Eigen::VectorXd q = m.neutral();
  if (!o.state.empty()) {
    try {
      q = m.withState(o.state, q);
    } catch (const std::out_of_range&) {
      throw scene::SceneError("--state", 0, "", "robot " + m.name() + " has no group state '" + o.state + "'");
    }
  }
  return q;
}

void info(const RobotOptions& o) {
  const auto m = o.load();
  std::printf("robot %s: %zu links, %zu joints, %zu variables\n", m->name().c_str(), m->links().size(),
              m->joints().size(), m->variables().size());
  for (const auto& v : m->variables())
    std::printf("  %-26s %s [%8.4f, %8.4f]  velocity %.3f\n", v.name.c_str(),
                v.continuous ? "continuous" : "limits    ", v.continuous ? -INFINITY : v.lower,
                v.continuous ? INFINITY : v.upper, v.velocity);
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
  std::printf("%s position [%.6f, %.6f, %.6f] orientation [%.6f, %.6f, %.6f, %.6f] (w, x, y, z)\n", what,
              p.translation().x(), p.translation().y(), p.translation().z(), q.w(), q.x(), q.y(), q.z());
}

void fk(const RobotOptions& o) {
  requireFinite(o.values, "VALUES");
  const auto m = o.load();
  const auto& g = o.chain(*m);
  Eigen::VectorXd q = startPositions(*m, o);
  if (!o.values.empty()) {
    if (o.values.size() != g.variables.size())
      throw scene::SceneError("VALUES", 0, "",
                              "group " + g.name + " has " + std::to_string(g.variables.size()) + " variables, got " +
                                  std::to_string(o.values.size()) + " values");
    robot::setGroupValues(
        g, Eigen::Map<const Eigen::VectorXd>(o.values.data(), static_cast<Eigen::Index>(o.values.size())), q);
  }
  if (!m->withinLimits(q)) std::fprintf(stderr, "warning: the positions are outside the joint limits\n");
  printPose((g.tip_link + ":").c_str(), robot::tipPose(*m, g, q));
}

void ik(const RobotOptions& o) {
  requirePoseNumbers(o.target, "TARGET");
  const auto m = o.load();
  const auto& g = o.chain(*m);
  const geometry::Pose target = geometry::poseFromXyzWxyz({o.target[0], o.target[1], o.target[2]},
                                                          {o.target[3], o.target[4], o.target[5], o.target[6]});
  const Eigen::VectorXd q = startPositions(*m, o);
  robot::IkSettings s;
  s.time_limit = 0.05;
  const auto r = robot::solveIkGlobal(*m, g, target, robot::groupValues(g, q), s, &q);
  if (!r.success()) {
    std::fprintf(stderr, "no IK solution for %s (%s): %s\n", g.name.c_str(), robot::toString(r.status),
                 r.reason.c_str());
    setExitCode(1);
    return;
  }
  std::printf("%s:", g.name.c_str());
  for (Eigen::Index i = 0; i < r.q.size(); ++i) std::printf(" %.6f", r.q[i]);
  std::printf("\n(position error %.2g m, orientation error %.2g rad, %d restarts)\n", r.position_error,
              r.orientation_error, r.restarts);
}

}  // namespace

void addRobotCommands(CLI::App& app) {
  auto* cmd = app.add_subcommand("robot", "The robot model: joints, groups, forward and inverse kinematics");
  cmd->require_subcommand(1);
  static RobotOptions o;
  auto common = [](CLI::App* c) { o.robot.addOptions(c); };
  auto* list_cmd = cmd->add_subcommand("list", "The bundled robots (robots/NAME.urdf with NAME.srdf)");
  list_cmd->callback([] { list(); });
  auto* info_cmd = cmd->add_subcommand("info", "Joints, limits, groups, states");
  common(info_cmd);
  info_cmd->callback([] { info(o); });
  auto* fk_cmd = cmd->add_subcommand("fk", "Tip pose of a group for joint values (default: all zero)");
  common(fk_cmd);
  fk_cmd->add_option("--group", o.group, "chain group (default: the first arm with a gripper)");
  fk_cmd->add_option("--state", o.state, "start from a named group state");
  fk_cmd->add_option("VALUES", o.values, "the group's joint values, root to tip");
  fk_cmd->callback([] { fk(o); });
  auto* ik_cmd = cmd->add_subcommand("ik", "Joint values that put a group's tip at a pose");
  common(ik_cmd);
  ik_cmd->add_option("--group", o.group, "chain group (default: the first arm with a gripper)");
  ik_cmd->add_option("--state", o.state, "seed from a named group state");
  ik_cmd->add_option("TARGET", o.target, "x y z qw qx qy qz (root frame)")->required()->expected(7);
  ik_cmd->callback([] { ik(o); });
}

}  // namespace tangle::app
