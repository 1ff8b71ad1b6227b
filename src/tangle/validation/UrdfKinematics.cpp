#include "tangle/validation/UrdfKinematics.h"

#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <limits>
#include <map>
#include <stdexcept>

namespace tangle::validation {

namespace {

KDL::Frame frameOf(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// The joint into a link as KDL has it: its axis expressed in the parent link's frame at the
// joint's origin (as kdl_parser builds it).
KDL::Joint jointOf(const urdf::Joint& j) {
  const KDL::Frame origin = frameOf(j.parent_to_joint_origin_transform);
  const KDL::Vector axis = origin.M * KDL::Vector(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, origin.p, axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, origin.p, axis, KDL::Joint::TransAxis);
    default:
      return KDL::Joint(j.name, KDL::Joint::Fixed);
  }
}

geometry::Pose poseOf(const KDL::Frame& f) {
  geometry::Pose p = geometry::Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) p.linear()(r, c) = f.M(r, c);
    p.translation()[r] = f.p[r];
  }
  return p;
}

}  // namespace

UrdfKinematics::UrdfKinematics(const std::filesystem::path& urdf_file, const std::vector<std::string>& variables,
                               const std::filesystem::path& joint_limits) {
  const auto model = urdf::parseURDFFile(urdf_file.string());
  if (!model || !model->getRoot()) throw std::runtime_error("the validator cannot read the URDF " + urdf_file.string());
  std::map<std::string, int> variable;
  for (std::size_t i = 0; i < variables.size(); ++i) {
    variable[variables[i]] = static_cast<int>(i);
    const auto j = model->getJoint(variables[i]);
    if (!j || j->type == urdf::Joint::FIXED || j->type == urdf::Joint::FLOATING || j->type == urdf::Joint::PLANAR)
      throw std::runtime_error(urdf_file.string() + ": no movable joint '" + variables[i] +
                               "' for the plan's variable of that name");
    JointLimits l;
    l.continuous = j->type == urdf::Joint::CONTINUOUS;
    const double inf = std::numeric_limits<double>::infinity();
    l.lower = l.continuous ? -inf : (j->limits ? j->limits->lower : 0.0);
    l.upper = l.continuous ? inf : (j->limits ? j->limits->upper : 0.0);
    l.velocity = j->limits ? j->limits->velocity : 0.0;
    limits_.push_back(l);
  }
  if (!joint_limits.empty()) {
    // joint_limits: {JOINT: {has_velocity_limits, max_velocity, has_acceleration_limits, max_acceleration}}
    try {
      const YAML::Node file = YAML::LoadFile(joint_limits.string());
      for (const auto& entry : file["joint_limits"]) {
        const auto it = variable.find(entry.first.as<std::string>());
        if (it == variable.end()) continue;  // a joint the plan does not move
        auto& l = limits_[static_cast<std::size_t>(it->second)];
        const YAML::Node e = entry.second;
        if (e["has_velocity_limits"] && e["has_velocity_limits"].as<bool>())
          l.velocity = e["max_velocity"].as<double>();
        if (e["has_acceleration_limits"] && e["has_acceleration_limits"].as<bool>())
          l.acceleration = e["max_acceleration"].as<double>();
        if (!(l.velocity >= 0.0 && l.acceleration >= 0.0 && std::isfinite(l.velocity) && std::isfinite(l.acceleration)))
          throw std::runtime_error("joint " + entry.first.as<std::string>() +
                                   ": a limit is not a finite positive number");
      }
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("the validator cannot read the joint limits file " + joint_limits.string() + ": " +
                               e.what());
    }
  }
  // Depth first from the root: parents before children.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent) {
    const int self = static_cast<int>(nodes_.size());
    names_.push_back(link.name);
    Node node;
    node.parent = parent;
    if (const auto& j = link.parent_joint) {
      node.segment = KDL::Segment(link.name, jointOf(*j), frameOf(j->parent_to_joint_origin_transform));
      if (const auto it = variable.find(j->name); it != variable.end()) node.variable = it->second;
      if (j->mimic) {
        const auto it = variable.find(j->mimic->joint_name);
        if (it == variable.end())
          throw std::runtime_error(urdf_file.string() + ": joint '" + j->name + "' mimics '" + j->mimic->joint_name +
                                   "', which is no variable");
        node.mimic_of = it->second;
        node.multiplier = j->mimic->multiplier;
        node.offset = j->mimic->offset;
      }
    }
    nodes_.push_back(node);
    for (const auto& child : link.child_links) visit(*child, self);
  };
  visit(*model->getRoot(), -1);
}

int UrdfKinematics::link(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  throw std::out_of_range("the URDF has no link '" + name + "'");
}

void UrdfKinematics::linkPoses(const Eigen::VectorXd& q, const geometry::Pose& root, const std::vector<int>& order,
                               std::vector<geometry::Pose>& out) {
  auto& frames = frames_;
  frames.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    if (n.parent < 0) {
      frames[i] = KDL::Frame::Identity();
      continue;
    }
    double value = 0.0;
    if (n.mimic_of >= 0)
      value = n.multiplier * q[n.mimic_of] + n.offset;
    else if (n.variable >= 0)
      value = q[n.variable];
    // KDL's segment pose: the joint's motion, then the frame to the link (kdl_parser's convention).
    frames[i] = frames[static_cast<std::size_t>(n.parent)] * n.segment.pose(value);
  }
  out.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = root * poseOf(frames[static_cast<std::size_t>(order[k])]);
}

}  // namespace tangle::validation
