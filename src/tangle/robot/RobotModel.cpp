#include "tangle/robot/RobotModel.h"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tangle/geometry/MeshIO.h"
#include "tangle/scene/SceneError.h"
#include "tangle/scene/YamlReader.h"
#include "tangle/util/DataPaths.h"

namespace tangle::robot {
namespace {

geometry::Pose toPose(const urdf::Pose& p) {
  return geometry::makePose(Eigen::Vector3d(p.position.x, p.position.y, p.position.z),
                            Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
}

[[noreturn]] void bad(const std::filesystem::path& file, const std::string& field, const std::string& why) {
  throw scene::SceneError(file, 0, field, why);
}

// urdfdom reads "nan" and "inf" as numbers: refuse them here, naming where.
geometry::Pose checkedPose(const urdf::Pose& p, const std::filesystem::path& file, const std::string& field) {
  for (double v : {p.position.x, p.position.y, p.position.z, p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z})
    if (!std::isfinite(v)) bad(file, field + " origin", "not a finite number");
  return toPose(p);
}

void checkFinite(double v, const std::filesystem::path& file, const std::string& field) {
  if (!std::isfinite(v)) bad(file, field, "not a finite number");
}

void positive(double v, const std::filesystem::path& file, const std::string& field) {
  checkFinite(v, file, field);
  if (!(v > 0)) bad(file, field, "must be positive, got " + std::to_string(v));
}

std::optional<collision::Shape> toShape(const urdf::GeometrySharedPtr& g, const std::filesystem::path& urdf_file,
                                        const std::string& where) {
  if (!g) return std::nullopt;
  switch (g->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*g).dim;
      for (double v : {b.x, b.y, b.z}) positive(v, urdf_file, where + " box size");
      return collision::Box{{b.x, b.y, b.z}};
    }
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(*g).radius;
      positive(r, urdf_file, where + " sphere radius");
      return collision::Sphere{r};
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*g);
      positive(c.radius, urdf_file, where + " cylinder radius");
      positive(c.length, urdf_file, where + " cylinder length");
      return collision::Cylinder{c.radius, c.length};
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*g);
      std::string name = m.filename;
      if (name.rfind("file://", 0) == 0) name = name.substr(7);
      std::filesystem::path path(name);
      if (name.rfind("package://", 0) == 0) {
        auto search = util::packageSearchPath();
        search.insert(search.begin(), urdf_file.parent_path());
        try {
          path = util::resolvePackageUri(name, search);
        } catch (const std::invalid_argument& e) {
          bad(urdf_file, where, e.what());
        }
        if (path.empty()) {
          std::string where_looked;
          for (const auto& d : search) where_looked += (where_looked.empty() ? "" : ":") + d.string();
          bad(urdf_file, where, "cannot resolve " + name + " (searched " + where_looked + "; set TANGLE_PACKAGE_PATH)");
        }
      }
      if (path.is_relative()) path = urdf_file.parent_path() / path;
      try {
        auto mesh = geometry::loadMesh(path, Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z));
        return collision::Mesh{std::make_shared<const geometry::TriangleMesh>(std::move(mesh))};
      } catch (const geometry::MeshIOError& e) {
        bad(urdf_file, where, e.what());
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::shared_ptr<const RobotModel> RobotModel::load(const std::filesystem::path& urdf_file,
                                                   const std::filesystem::path& srdf_file,
                                                   const std::filesystem::path& joint_limits_file) {
  auto model = std::make_shared<RobotModel>();
  scene::requireInputFile(urdf_file);
  scene::requireInputFile(srdf_file);
  if (!joint_limits_file.empty()) scene::requireInputFile(joint_limits_file);
  // urdfdom logs what it cannot read through console_bridge and may go on without it (a
  // collision element with a bad number is dropped): every error it logs is ours to refuse.
  struct Errors final : console_bridge::OutputHandler {
    std::vector<std::string> texts;
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
      if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) texts.push_back(text);
    }
  } errors;
  console_bridge::useOutputHandler(&errors);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(urdf_file.string());
  console_bridge::restorePreviousOutputHandler();
  if (!errors.texts.empty()) {
    std::string text = errors.texts.front();
    for (std::size_t i = 1; i < errors.texts.size() && i < 3; ++i) text += "; " + errors.texts[i];
    for (auto& c : text)
      if (c == '\n') c = ' ';
    bad(urdf_file, "", "not a valid URDF: " + text);
  }
  if (!urdf) bad(urdf_file, "", "not a valid URDF (urdfdom could not parse it)");
  model->name_ = urdf->getName();
  model->urdf_file_ = urdf_file;
  model->srdf_file_ = srdf_file;
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) bad(urdf_file, "", "the URDF has no root link");

  // Depth-first from the root: parents before children.
  std::function<void(const urdf::LinkConstSharedPtr&, int)> visit = [&](const urdf::LinkConstSharedPtr& l,
                                                                        int parent_joint) {
    Link link;
    link.name = l->name;
    link.parent_joint = parent_joint;
    for (const auto& c : l->collision_array) {
      if (!c) continue;
      if (auto shape = toShape(c->geometry, urdf_file, "link " + l->name + " collision"))
        link.collision.push_back({*shape, checkedPose(c->origin, urdf_file, "link " + l->name + " collision")});
    }
    const int index = static_cast<int>(model->links_.size());
    model->links_.push_back(std::move(link));
    for (const auto& j : l->child_joints) {
      Joint joint;
      joint.name = j->name;
      joint.parent_link = index;
      joint.origin = checkedPose(j->parent_to_joint_origin_transform, urdf_file, "joint " + j->name);
      joint.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
      if (!joint.axis.allFinite()) bad(urdf_file, "joint " + j->name + " axis", "not a finite number");
      if (j->limits) {
        checkFinite(j->limits->lower, urdf_file, "joint " + j->name + " limit lower");
        checkFinite(j->limits->upper, urdf_file, "joint " + j->name + " limit upper");
        checkFinite(j->limits->velocity, urdf_file, "joint " + j->name + " limit velocity");
      }
      switch (j->type) {
        case urdf::Joint::REVOLUTE:
          joint.type = JointType::Revolute;
          break;
        case urdf::Joint::CONTINUOUS:
          joint.type = JointType::Continuous;
          break;
        case urdf::Joint::PRISMATIC:
          joint.type = JointType::Prismatic;
          break;
        case urdf::Joint::FIXED:
          joint.type = JointType::Fixed;
          break;
        default:
          bad(urdf_file, "joint " + j->name, "floating, planar and unknown joints are not supported");
      }
      if (joint.type != JointType::Fixed) {
        if (joint.axis.norm() < 1e-9) bad(urdf_file, "joint " + j->name, "axis has zero length");
        joint.axis.normalize();
      }
      if (joint.type != JointType::Fixed && !j->mimic) {
        Variable v;
        v.name = j->name;
        v.continuous = joint.type == JointType::Continuous;
        const double inf = std::numeric_limits<double>::infinity();
        v.lower = v.continuous ? -inf : (j->limits ? j->limits->lower : 0.0);
        v.upper = v.continuous ? inf : (j->limits ? j->limits->upper : 0.0);
        v.velocity = j->limits ? j->limits->velocity : 0.0;
        if (!v.continuous && !(v.lower <= v.upper)) bad(urdf_file, "joint " + j->name, "lower limit above upper limit");
        joint.variable = static_cast<int>(model->variables_.size());
        model->variables_.push_back(v);
      }
      const int joint_index = static_cast<int>(model->joints_.size());
      model->joints_.push_back(joint);
      const auto child = urdf->getLink(j->child_link_name);
      if (!child) bad(urdf_file, "joint " + j->name, "child link '" + j->child_link_name + "' does not exist");
      model->joints_[joint_index].child_link = static_cast<int>(model->links_.size());
      visit(child, joint_index);
    }
  };
  visit(root, -1);
  // Mimic joints follow a variable.
  for (auto& joint : model->joints_) {
    const auto j = urdf->getJoint(joint.name);
    if (j && j->mimic) {
      try {
        joint.mimic_of = model->variableIndex(j->mimic->joint_name);
      } catch (const std::out_of_range&) {
        bad(urdf_file, "joint " + joint.name + " mimic",
            "follows '" + j->mimic->joint_name + "', which is no moving joint of the robot");
      }
      joint.mimic_multiplier = j->mimic->multiplier;
      joint.mimic_offset = j->mimic->offset;
    }
  }

  readSrdf(*model, urdf_file, srdf_file);
  if (!joint_limits_file.empty()) readJointLimits(*model, joint_limits_file);
  return model;
}

void RobotModel::readJointLimits(RobotModel& model, const std::filesystem::path& file) {
  // MoveIt's format: joint_limits: {JOINT: {has_velocity_limits, max_velocity,
  // has_acceleration_limits, max_acceleration, ...}}. Position, jerk and effort entries are
  // allowed (a MoveIt file carries them) and not used: positions are the URDF's.
  const auto root = scene::YamlField::loadFile(file);
  root.requireMap();
  root.allowOnly({"joint_limits"});
  const auto limits = root.at("joint_limits");
  limits.requireMap();
  model.joint_limits_file_ = file;
  for (const auto& member : limits.members()) {
    const std::string& name = member.first;
    const scene::YamlField& entry = member.second;
    int v = -1;
    try {
      v = model.variableIndex(name);
    } catch (const std::out_of_range&) {
      entry.fail("no moving joint named '" + name + "' in " + model.urdf_file_.filename().string());
    }
    entry.requireMap();
    entry.allowOnly({"has_velocity_limits", "max_velocity", "has_acceleration_limits", "max_acceleration",
                     "has_position_limits", "min_position", "max_position", "has_jerk_limits", "max_jerk",
                     "has_effort_limits", "max_effort"});
    auto& var = model.variables_[static_cast<std::size_t>(v)];
    auto limit = [&](const char* has, const char* max, double& value) {
      const auto flag = entry.find(has);
      if (!flag || !flag->boolean()) return;
      value = entry.at(max).positive();
    };
    limit("has_velocity_limits", "max_velocity", var.velocity);
    limit("has_acceleration_limits", "max_acceleration", var.acceleration);
  }
}

void RobotModel::readSrdf(RobotModel& m, const std::filesystem::path& urdf_file,
                          const std::filesystem::path& srdf_file) {
  // A lookup the checks below missed (an unknown group, joint or link) still names the file.
  try {
    readSrdfElements(m, urdf_file, srdf_file);
  } catch (const std::out_of_range& e) {
    bad(srdf_file, "", e.what());
  }
}

void RobotModel::readSrdfElements(RobotModel& m, const std::filesystem::path& urdf_file,
                                  const std::filesystem::path& srdf_file) {
  RobotModel* model = &m;
  // The SRDF, MoveIt's semantic file.
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(srdf_file.c_str()) != tinyxml2::XML_SUCCESS)
    bad(srdf_file, "", std::string("not valid XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "?"));
  const auto* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) bad(srdf_file, "", "no <robot> element");
  auto attr = [&](const tinyxml2::XMLElement* e, const char* name) {
    const char* v = e->Attribute(name);
    if (v == nullptr)
      bad(srdf_file, std::string("line ") + std::to_string(e->GetLineNum()),
          std::string("<") + e->Name() + "> needs '" + name + "'");
    return std::string(v);
  };
  auto link_index = [&](const std::string& name, const tinyxml2::XMLElement* e) {
    try {
      return model->linkIndex(name);
    } catch (const std::out_of_range&) {
      bad(srdf_file, "line " + std::to_string(e->GetLineNum()),
          "no link named '" + name + "' in " + urdf_file.filename().string());
    }
  };
  for (const auto* g = robot->FirstChildElement("group"); g; g = g->NextSiblingElement("group")) {
    Group group;
    group.name = attr(g, "name");
    for (const auto* c = g->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string tag = c->Name();
      if (tag == "chain") {
        group.base_link = attr(c, "base_link");
        group.tip_link = attr(c, "tip_link");
        const int base = link_index(group.base_link, c);
        group.tip = link_index(group.tip_link, c);
        std::vector<int> chain;
        for (int l = group.tip; l != base; l = model->joints_[model->links_[l].parent_joint].parent_link) {
          if (model->links_[l].parent_joint < 0)
            bad(srdf_file, "line " + std::to_string(c->GetLineNum()),
                "tip '" + group.tip_link + "' is not below base '" + group.base_link + "'");
          chain.push_back(model->links_[l].parent_joint);
        }
        std::reverse(chain.begin(), chain.end());
        group.chain = chain;
        for (int l = base; model->links_[static_cast<std::size_t>(l)].parent_joint >= 0;
             l = model->joints_[static_cast<std::size_t>(model->links_[static_cast<std::size_t>(l)].parent_joint)]
                     .parent_link)
          group.above.push_back(model->links_[static_cast<std::size_t>(l)].parent_joint);
        std::reverse(group.above.begin(), group.above.end());
        for (int j : chain)
          if (model->joints_[j].variable >= 0) group.variables.push_back(model->joints_[j].variable);
      } else if (tag == "joint") {
        const std::string name = attr(c, "name");
        try {
          group.variables.push_back(model->variableIndex(name));
        } catch (const std::out_of_range&) {
          // fixed or mimic joints carry no variable; an unknown name is an error
          bool known = false;
          for (const auto& j : model->joints_) known = known || j.name == name;
          if (!known) bad(srdf_file, "line " + std::to_string(c->GetLineNum()), "no joint named '" + name + "'");
        }
      } else if (tag == "group") {
        const Group& sub = model->group(attr(c, "name"));
        group.variables.insert(group.variables.end(), sub.variables.begin(), sub.variables.end());
      }
    }
    model->groups_.push_back(std::move(group));
  }
  for (const auto* s = robot->FirstChildElement("group_state"); s; s = s->NextSiblingElement("group_state")) {
    GroupState state{attr(s, "name"), attr(s, "group"), {}};
    (void)model->group(state.group);
    for (const auto* j = s->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      const std::string name = attr(j, "name");
      double value = 0;
      if (j->QueryDoubleAttribute("value", &value) != tinyxml2::XML_SUCCESS || !std::isfinite(value))
        bad(srdf_file, "line " + std::to_string(j->GetLineNum()), "joint '" + name + "' needs a finite value");
      const int v = model->variableIndex(name);
      const auto& var = model->variables_[static_cast<std::size_t>(v)];
      if (value < var.lower - 1e-9 || value > var.upper + 1e-9)
        bad(srdf_file, "line " + std::to_string(j->GetLineNum()),
            "state '" + state.name + "' puts '" + name + "' outside its limits");
      state.values[name] = value;
    }
    model->states_.push_back(std::move(state));
  }
  for (const auto* e = robot->FirstChildElement("end_effector"); e; e = e->NextSiblingElement("end_effector")) {
    EndEffector ee{attr(e, "name"), attr(e, "parent_link"), attr(e, "group"),
                   e->Attribute("parent_group") ? e->Attribute("parent_group") : ""};
    const std::string where = "line " + std::to_string(e->GetLineNum());
    (void)link_index(ee.parent_link, e);
    auto known = [&](const std::string& g) {
      return std::any_of(model->groups_.begin(), model->groups_.end(), [&](const Group& x) { return x.name == g; });
    };
    if (!known(ee.group))
      bad(srdf_file, where, "end effector '" + ee.name + "' names an unknown group '" + ee.group + "'");
    if (!ee.parent_group.empty() && !known(ee.parent_group))
      bad(srdf_file, where, "end effector '" + ee.name + "' names an unknown parent_group '" + ee.parent_group + "'");
    model->end_effectors_.push_back(std::move(ee));
  }
  for (const auto* d = robot->FirstChildElement("disable_collisions"); d;
       d = d->NextSiblingElement("disable_collisions")) {
    const std::string a = attr(d, "link1"), b = attr(d, "link2");
    (void)link_index(a, d);
    (void)link_index(b, d);
    model->disabled_.emplace_back(a, b);
  }
}

int RobotModel::linkIndex(const std::string& link) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == link) return static_cast<int>(i);
  throw std::out_of_range("robot " + name_ + " has no link named '" + link + "'");
}

int RobotModel::variableIndex(const std::string& variable) const {
  for (std::size_t i = 0; i < variables_.size(); ++i)
    if (variables_[i].name == variable) return static_cast<int>(i);
  throw std::out_of_range("robot " + name_ + " has no joint variable named '" + variable + "'");
}

const Group& RobotModel::group(const std::string& g) const {
  for (const auto& x : groups_)
    if (x.name == g) return x;
  throw std::out_of_range("robot " + name_ + " has no group named '" + g + "'");
}

std::shared_ptr<const RobotModel> RobotModel::placedAt(const geometry::Pose& world_T_root) const {
  auto placed = std::make_shared<RobotModel>(*this);
  placed->root_pose_ = world_T_root;
  return placed;
}

Eigen::VectorXd RobotModel::neutral() const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(variables_.size()));
  for (std::size_t i = 0; i < variables_.size(); ++i)
    q[static_cast<Eigen::Index>(i)] = std::clamp(0.0, variables_[i].lower, variables_[i].upper);
  return q;
}

Eigen::VectorXd RobotModel::withState(const std::string& state, Eigen::VectorXd q) const {
  // Every group's state of that name (MoveIt allows one per group): "home" of the arms and of the torso.
  bool found = false;
  for (const auto& s : states_)
    if (s.name == state) {
      for (const auto& [joint, value] : s.values) q[variableIndex(joint)] = value;
      found = true;
    }
  if (!found) throw std::out_of_range("robot " + name_ + " has no group state named '" + state + "'");
  return q;
}

Eigen::VectorXd RobotModel::withValues(const std::map<std::string, double>& values, Eigen::VectorXd q) const {
  for (const auto& [name, value] : values) q[variableIndex(name)] = value;
  return q;
}

bool RobotModel::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  for (std::size_t i = 0; i < variables_.size(); ++i) {
    const double v = q[static_cast<Eigen::Index>(i)];
    if (!std::isfinite(v) || v < variables_[i].lower - tolerance || v > variables_[i].upper + tolerance) return false;
  }
  return true;
}

namespace {

inline double jointValue(const Joint& j, const Eigen::VectorXd& q) {
  if (j.variable >= 0) return q[j.variable];
  if (j.mimic_of >= 0) return j.mimic_multiplier * q[j.mimic_of] + j.mimic_offset;
  return 0.0;
}

// t * (the joint's motion by `value`), in place. About an axis along x, y or z it turns two
// columns (the numbers of Eigen's AngleAxis and the product, to the last bit, without the
// products by 0); any other axis takes the whole product.
inline void moveBy(const Joint& j, double value, geometry::Pose& t) {
  switch (j.type) {
    case JointType::Revolute:
    case JointType::Continuous: {
      const Eigen::Vector3d& a = j.axis;
      const int k = a[1] == 0.0 && a[2] == 0.0   ? 0
                    : a[0] == 0.0 && a[2] == 0.0 ? 1
                    : a[0] == 0.0 && a[1] == 0.0 ? 2
                                                 : -1;
      if (k < 0 || std::abs(a[k]) != 1.0) {
        t.linear() = t.linear() * Eigen::AngleAxisd(value, a).toRotationMatrix();
        return;
      }
      const double c = std::cos(value), s = std::sin(value) * a[k], one = (1.0 - c) + c;
      auto l = t.linear();
      const int u = (k + 1) % 3, v = (k + 2) % 3;
      const Eigen::Vector3d cu = l.col(u), cv = l.col(v);
      l.col(u) = cu * c + cv * s;
      l.col(v) = cu * (-s) + cv * c;
      l.col(k) *= one;
      return;
    }
    case JointType::Prismatic:
      t.translation() = t.linear() * (value * j.axis) + t.translation();
      return;
    case JointType::Fixed:
      return;
  }
}

}  // namespace

void forwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, RobotData& data) {
  data.link_poses.resize(model.links().size());
  data.link_poses[0] = model.rootPose();
  for (const auto& j : model.joints()) {
    auto& child = data.link_poses[static_cast<std::size_t>(j.child_link)];
    child = data.link_poses[static_cast<std::size_t>(j.parent_link)] * j.origin;
    moveBy(j, jointValue(j, q), child);
  }
}

bool updateForwardKinematics(const RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& previous,
                             RobotData& data, std::vector<char>& changed) {
  changed.assign(model.links().size(), 0);
  bool any = false;
  for (const auto& j : model.joints()) {
    const double value = jointValue(j, q);
    if (!changed[static_cast<std::size_t>(j.parent_link)] && value == jointValue(j, previous)) continue;
    auto& child = data.link_poses[static_cast<std::size_t>(j.child_link)];
    child = data.link_poses[static_cast<std::size_t>(j.parent_link)] * j.origin;
    moveBy(j, value, child);
    changed[static_cast<std::size_t>(j.child_link)] = 1;
    any = true;
  }
  return any;
}

namespace {
// The chain's base pose in the world: the root's, then the joints above the chain (listed at load time).
geometry::Pose baseOf(const RobotModel& model, const Group& group, const Eigen::VectorXd& q) {
  geometry::Pose base = model.rootPose();
  for (int ji : group.above) {
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    base = base * j.origin;
    moveBy(j, jointValue(j, q), base);
  }
  return base;
}
}  // namespace

geometry::Pose tipPose(const RobotModel& model, const Group& group, const Eigen::VectorXd& q) {
  geometry::Pose t = baseOf(model, group, q);
  for (int ji : group.chain) {
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    t = t * j.origin;
    moveBy(j, jointValue(j, q), t);
  }
  return t;
}

void tipJacobian(const RobotModel& model, const Group& group, const Eigen::VectorXd& q, geometry::Pose& tip,
                 Eigen::Matrix<double, 6, Eigen::Dynamic>& jacobian) {
  const auto n = static_cast<Eigen::Index>(group.variables.size());
  if (jacobian.cols() != n) jacobian.resize(6, n);
  // Joint axes and origins in the world, then the tip.
  // Stack buffers (chains up to 16 variables): no allocation in the IK loop.
  constexpr int kMax = 16;
  if (n > kMax) throw std::invalid_argument("tipJacobian: chains of more than 16 variables are not supported");
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax> axes(3, n), points(3, n);
  std::array<bool, kMax> prismatic{};
  geometry::Pose t = baseOf(model, group, q);
  Eigen::Index k = 0;
  for (int ji : group.chain) {
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    t = t * j.origin;
    if (j.variable >= 0) {
      axes.col(k) = t.linear() * j.axis;
      points.col(k) = t.translation();
      prismatic[static_cast<std::size_t>(k)] = j.type == JointType::Prismatic;
      ++k;
    }
    moveBy(j, jointValue(j, q), t);
  }
  tip = t;
  for (Eigen::Index c = 0; c < n; ++c) {
    if (prismatic[static_cast<std::size_t>(c)]) {
      jacobian.col(c) << axes.col(c), Eigen::Vector3d::Zero();
    } else {
      jacobian.col(c) << axes.col(c).cross(tip.translation() - points.col(c)), axes.col(c);
    }
  }
}

void requireGrippingArms(const RobotModel& model, const std::string& rest_state) {
  const auto arms = grippingArms(model);
  if (arms.empty()) {
    bad(model.srdfFile(), "end_effector",
        "robot '" + model.name() +
            "' has no arm with an end effector and a gripper joint; manipulation needs one (an <end_effector> whose "
            "parent_group is a chain and whose group has a joint)");
  }
  if (arms.size() < 2) return;  // one arm never waits for another: no rest state needed
  // The values of every group's state of that name.
  std::map<std::string, double> values;
  bool found = false;
  for (const auto& s : model.groupStates())
    if (s.name == rest_state) {
      values.insert(s.values.begin(), s.values.end());
      found = true;
    }
  if (!found) {
    std::string known;
    for (const auto& s : model.groupStates()) known += (known.empty() ? "" : ", ") + s.name;
    bad(model.srdfFile(), "group_state",
        "no group state '" + rest_state + "' for the free arm to rest in (the problem's rest_state; known: " +
            (known.empty() ? std::string("none") : known) + ")");
  }
  for (const auto& arm : arms)
    for (int v : model.group(arm.group).variables) {
      const auto& name = model.variables()[static_cast<std::size_t>(v)].name;
      if (values.count(name) == 0)
        bad(model.srdfFile(), "group_state " + rest_state,
            "does not set '" + name + "' of arm '" + arm.group + "': a rest state must set every arm joint");
    }
}

std::vector<GripperArm> grippingArms(const RobotModel& model) {
  std::vector<GripperArm> arms;
  for (const auto& ee : model.endEffectors()) {
    // An end effector with no parent group (MoveIt allows it) has no arm to move it.
    if (ee.parent_group.empty()) continue;
    const auto& parent = model.group(ee.parent_group);
    const auto& gripper = model.group(ee.group);
    if (parent.tip_link.empty() || gripper.variables.empty()) continue;
    GripperArm a;
    a.group = ee.parent_group;
    a.gripper_group = ee.group;
    a.finger = gripper.variables.front();
    std::vector<int> stack{model.linkIndex(ee.parent_link)};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      a.gripper_links.push_back(model.links()[static_cast<std::size_t>(l)].name);
      for (const auto& j : model.joints())
        if (j.parent_link == l) stack.push_back(j.child_link);
    }
    arms.push_back(std::move(a));
  }
  return arms;
}

std::vector<double> chainReach(const RobotModel& model, const Group& group, double held_radius) {
  std::vector<double> reach;
  for (const int ji : group.chain) {
    const auto& j = model.joints()[static_cast<std::size_t>(ji)];
    if (j.variable >= 0) reach.push_back(j.type == JointType::Prismatic ? 1.0 : reachBelow(model, ji) + held_radius);
  }
  return reach;
}

namespace {
// `links` and every link below them, each once, in the order met.
std::vector<int> linksBelow(const RobotModel& model, std::vector<int> stack) {
  std::vector<int> below;
  std::reverse(stack.begin(), stack.end());
  while (!stack.empty()) {
    const int l = stack.back();
    stack.pop_back();
    if (std::find(below.begin(), below.end(), l) != below.end()) continue;
    below.push_back(l);
    for (const auto& j : model.joints())
      if (j.parent_link == l) stack.push_back(j.child_link);
  }
  return below;
}
}  // namespace

std::vector<int> linksMovedBy(const RobotModel& model, const Group& group) {
  std::vector<int> roots;
  for (int ji : group.chain) roots.push_back(model.joints()[static_cast<std::size_t>(ji)].child_link);
  return linksBelow(model, roots);
}

std::vector<int> linksFixedToTip(const RobotModel& model, const Group& group) {
  if (group.tip < 0) throw std::invalid_argument("linksFixedToTip: group '" + group.name + "' is not a chain");
  // Up from the tip through fixed joints to the child of the chain's last moving joint.
  int top = group.tip;
  for (auto it = group.chain.rbegin(); it != group.chain.rend(); ++it) {
    const auto& j = model.joints()[static_cast<std::size_t>(*it)];
    top = j.child_link;
    if (j.variable >= 0 || j.mimic_of >= 0) break;
  }
  return linksBelow(model, {top});
}

double reachBelow(const RobotModel& model, int joint) {
  const auto& joints = model.joints();
  const auto travel = [&](const Joint& j) {
    if (j.type != JointType::Prismatic) return 0.0;
    const int v = j.mimic_of >= 0 ? j.mimic_of : j.variable;
    if (v < 0) return 0.0;
    const auto& var = model.variables()[static_cast<std::size_t>(v)];
    const double scale = j.mimic_of >= 0 ? std::abs(j.mimic_multiplier) : 1.0;
    return scale * std::max(std::abs(var.lower), std::abs(var.upper)) +
           (j.mimic_of >= 0 ? std::abs(j.mimic_offset) : 0.0);
  };
  const auto extent = [&](int link) {
    double r = 0.0;  // the link's frame itself (a tool point)
    for (const auto& e : model.links()[static_cast<std::size_t>(link)].collision)
      r = std::max(r, e.origin.translation().norm() + collision::boundingRadius(e.shape));
    return r;
  };
  // (link, bound on its frame's distance from the joint's origin); joints list parents first
  const int top = joints[static_cast<std::size_t>(joint)].child_link;
  std::vector<std::pair<int, double>> stack{{top, travel(joints[static_cast<std::size_t>(joint)])}};
  double reach = 0.0;
  while (!stack.empty()) {
    const auto [link, offset] = stack.back();
    stack.pop_back();
    reach = std::max(reach, offset + extent(link));
    for (const auto& j : joints)
      if (j.parent_link == link) stack.emplace_back(j.child_link, offset + j.origin.translation().norm() + travel(j));
  }
  return reach;
}

}  // namespace tangle::robot
