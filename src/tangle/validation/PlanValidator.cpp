#include "tangle/validation/PlanValidator.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "tangle/collision/Shape.h"
#include "tangle/geometry/Support.h"
#include "tangle/scene/SceneError.h"
#include "tangle/validation/ReplayCollision.h"
#include "tangle/validation/UrdfKinematics.h"

namespace tangle::validation {

namespace {

// The grasp file, read here on its own so that the validator shares no code with the planner.
struct GraspFile {
  double finger_open = 0.045;
  double finger_closed = 0.0;
  std::map<std::string, geometry::Pose> object_T_tool;
  std::map<std::string, double> closed;  // grasps with a closed value of their own
  [[nodiscard]] double closedFor(const std::string& grasp) const {
    const auto it = closed.find(grasp);
    return it == closed.end() ? finger_closed : it->second;
  }
};

GraspFile readGrasps(const std::filesystem::path& file) {
  GraspFile g;
  const YAML::Node root = YAML::LoadFile(file.string());
  // Both optional, with the defaults docs/grasp-format.md gives.
  g.finger_closed = root["finger_closed"] ? root["finger_closed"].as<double>() : 0.0;
  g.finger_open = root["finger_open"] ? root["finger_open"].as<double>() : 0.045;
  for (const auto& n : root["grasps"]) {
    const auto p = n["position"].as<std::vector<double>>();
    const auto q = n["orientation"].as<std::vector<double>>();
    if (p.size() != 3 || q.size() != 4) throw std::runtime_error("grasp " + n["name"].as<std::string>() + ": bad pose");
    g.object_T_tool[n["name"].as<std::string>()] =
        geometry::poseFromXyzWxyz({p[0], p[1], p[2]}, {q[0], q[1], q[2], q[3]});
    if (n["finger_closed"]) g.closed[n["name"].as<std::string>()] = n["finger_closed"].as<double>();
  }
  return g;
}

// The motion between two timed waypoints as a controller executes it: per joint the quintic in
// time with the waypoints' positions, velocities and accelerations at both ends.
class Quintic {
 public:
  Quintic(const RecordedWaypoint& a, const RecordedWaypoint& b) : h_(b.time - a.time), c_(a.q.size(), 6) {
    const Eigen::VectorXd d = b.q - a.q - a.qd * h_ - 0.5 * a.qdd * h_ * h_;
    const Eigen::VectorXd dv = b.qd - a.qd - a.qdd * h_;
    const Eigen::VectorXd da = b.qdd - a.qdd;
    c_.col(0) = a.q;
    c_.col(1) = a.qd;
    c_.col(2) = 0.5 * a.qdd;
    c_.col(3) = (10.0 * d - 4.0 * dv * h_ + 0.5 * da * h_ * h_) / std::pow(h_, 3);
    c_.col(4) = (-15.0 * d + 7.0 * dv * h_ - da * h_ * h_) / std::pow(h_, 4);
    c_.col(5) = (6.0 * d - 3.0 * dv * h_ + 0.5 * da * h_ * h_) / std::pow(h_, 5);
  }
  [[nodiscard]] double duration() const { return h_; }
  [[nodiscard]] Eigen::VectorXd position(double t) const {
    return c_.col(0) + t * (c_.col(1) + t * (c_.col(2) + t * (c_.col(3) + t * (c_.col(4) + t * c_.col(5)))));
  }
  [[nodiscard]] Eigen::VectorXd velocity(double t) const {
    return c_.col(1) + t * (2.0 * c_.col(2) + t * (3.0 * c_.col(3) + t * (4.0 * c_.col(4) + t * 5.0 * c_.col(5))));
  }
  [[nodiscard]] Eigen::VectorXd acceleration(double t) const {
    return 2.0 * c_.col(2) + t * (6.0 * c_.col(3) + t * (12.0 * c_.col(4) + t * 20.0 * c_.col(5)));
  }

 private:
  double h_;
  Eigen::MatrixXd c_;
};

// Two waypoints that give velocities and accelerations, some time apart: the quintic joins them.
bool timedMove(const RecordedWaypoint& a, const RecordedWaypoint& b) {
  return a.qd.size() > 0 && b.qd.size() > 0 && b.time > a.time;
}

std::string fmt(const char* f, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

class Validator {
 public:
  Validator(const PlanRecord& plan, const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
            const ValidationSettings& s)
      : plan_(plan),
        problem_(problem),
        model_(model->placedAt(plan.robot_pose ? *plan.robot_pose : problem.robotPose())),
        s_(s),
        kinematics_(model_->urdfFile(), variableNames(*model_), model_->jointLimitsFile()),
        collision_(*model_, kinematics_, *problem.scene, s.mesh_tolerance) {
    for (const auto& a : robot::grippingArms(*model_)) arms_[a.group] = a;
    for (const auto& l : model_->links()) link_order_.push_back(kinematics_.link(l.name));
    all_links_.resize(kinematics_.linkCount());
    for (std::size_t i = 0; i < all_links_.size(); ++i) all_links_[i] = static_cast<int>(i);
  }

  ValidationReport run() {
    if (!checkFormat()) return report_;
    checkStartAndGoal();
    checkHolding();
    checkContact();
    checkClosing();
    checkContinuity();
    replay();
    return report_;
  }

 private:
  void add(double t, const std::string& kind, const std::string& message, std::vector<std::string> bodies = {}) {
    ++report_.violation_count;
    if (++per_kind_[kind] <= s_.max_reports_per_kind)
      report_.violations.push_back({t, kind, message, std::move(bodies)});
  }

  bool closeTo(const geometry::Pose& a, const geometry::Pose& b) const {
    return (a.translation() - b.translation()).norm() <= s_.position_tolerance &&
           geometry::rotationAngle(a, b) <= s_.angle_tolerance;
  }

  std::string offBy(const geometry::Pose& a, const geometry::Pose& b) const {
    return fmt("%.2f mm, %.2f deg off", 1e3 * (a.translation() - b.translation()).norm(),
               geometry::rotationAngle(a, b) * 180.0 / M_PI);
  }

  bool checkFormat() {
    const auto& vars = model_->variables();
    bool ok = plan_.variables.size() == vars.size();
    for (std::size_t i = 0; ok && i < vars.size(); ++i) ok = plan_.variables[i] == vars[i].name;
    if (!ok) add(0, "format", "the plan's variables are not robot " + model_->name() + "'s");
    if (plan_.problem != problem_.name)
      add(0, "format", "the plan is for problem '" + plan_.problem + "', not '" + problem_.name + "'");
    if (plan_.waypointCount() == 0) add(0, "format", "the plan has no waypoints");
    try {
      grasps_ = readGrasps(problem_.scene->object.grasps_file);
    } catch (const std::exception& e) {
      add(0, "format", "cannot read the grasp file " + problem_.scene->object.grasps_file.string() + ": " + e.what());
    }
    for (const auto& g : plan_.grasps) {
      if (grasps_.object_T_tool.contains(g.name))
        add(0, "format", "the plan redefines grasp '" + g.name + "' of the grasp file");
      grasps_.object_T_tool[g.name] = g.object_T_tool;
      grasps_.closed[g.name] = g.finger_closed;
    }
    for (const auto& seg : plan_.segments) {
      const double t = seg.waypoints.front().time;
      if (!seg.arm.empty() && !arms_.contains(seg.arm))
        add(t, "format", "segment moves an unknown arm '" + seg.arm + "'");
      for (const auto& h : seg.held_by) {
        if (!arms_.contains(h.arm)) add(t, "format", "held by an unknown arm '" + h.arm + "'");
        if (!grasps_.object_T_tool.contains(h.grasp))
          add(t, "format", "held with a grasp the grasp file does not have: '" + h.grasp + "'");
      }
    }
    return report_.valid();
  }

  // Where the robot stands may be the plan's choice, on the floor the problem puts it on (moved
  // and turned in its plane, not lifted or tilted); joints no arm or gripper moves (a torso) may
  // start elsewhere than the problem says, within their limits, and then stay where they are.
  void checkPlacement(Eigen::VectorXd& start) {
    if (plan_.robot_pose) {
      const geometry::Pose move = problem_.robotPose().inverse(Eigen::Isometry) * *plan_.robot_pose;
      const double tilt = std::acos(std::clamp(move.linear()(2, 2), -1.0, 1.0));
      if (std::abs(move.translation().z()) > 1e-6 || tilt > 1e-6)
        add(0, "robot_pose",
            fmt("the robot stands %.1f mm above and %.3f deg tilted from the floor the problem puts it on: it may move "
                "and turn only in that plane",
                1e3 * move.translation().z(), tilt * 180.0 / M_PI));
    }
    std::vector<bool> planned(model_->variables().size(), false);
    for (const auto& [name, arm] : arms_) {
      for (int v : model_->group(arm.group).variables) planned[static_cast<std::size_t>(v)] = true;
      if (arm.finger >= 0) planned[static_cast<std::size_t>(arm.finger)] = true;
    }
    const auto& first = plan_.segments.front().waypoints.front().q;
    for (std::size_t i = 0; i < planned.size(); ++i) {
      if (planned[i]) continue;
      const auto v = static_cast<Eigen::Index>(i);
      start[v] = first[v];  // the limits check covers its value
      for (const auto& seg : plan_.segments)
        for (const auto& w : seg.waypoints)
          if (std::abs(w.q[v] - first[v]) > 1e-9) {
            add(w.time, "start",
                "joint '" + model_->variables()[i].name + "', which no arm or gripper moves, changes during the plan");
            return;
          }
    }
  }

  void checkStartAndGoal() {
    const auto& first = plan_.segments.front().waypoints.front();
    Eigen::VectorXd start = model_->neutral();
    if (!problem_.robot_start.state.empty()) start = model_->withState(problem_.robot_start.state, start);
    start = model_->withValues(problem_.robot_start.joints, start);
    checkPlacement(start);
    const double off = (first.q - start).cwiseAbs().maxCoeff();
    if (off > 1e-6)
      add(first.time, "start", fmt("the robot does not start where the problem says (%.4f rad off)", off));
    if (!closeTo(first.object, problem_.start))
      add(first.time, "start",
          "the object does not start at the problem's start (" + offBy(first.object, problem_.start) + ")");
    const auto& last = plan_.segments.back().waypoints.back();
    if (!closeTo(last.object, problem_.goal))
      add(last.time, "goal",
          "the object does not end at the problem's goal (" + offBy(last.object, problem_.goal) + ")");
    if (!plan_.segments.back().held_by.empty()) add(last.time, "goal", "the object is still held at the end");
    // The via poses, in order: each one at some waypoint after the one before.
    std::vector<const RecordedWaypoint*> all;
    for (const auto& seg : plan_.segments)
      for (const auto& w : seg.waypoints) all.push_back(&w);
    std::size_t at = 0;
    for (std::size_t v = 0; v < problem_.via.size(); ++v) {
      double nearest_mm = std::numeric_limits<double>::infinity();
      while (at < all.size() && !closeTo(all[at]->object, problem_.via[v])) {
        nearest_mm = std::min(nearest_mm, 1e3 * (all[at]->object.translation() - problem_.via[v].translation()).norm());
        ++at;
      }
      if (at == all.size()) {
        add(last.time, "via",
            fmt("the object never passes via pose %zu ('%s') after the ones before it (nearest %.1f mm away)", v + 1,
                v < problem_.via_labels.size() ? problem_.via_labels[v].c_str() : "inline", nearest_mm));
        break;
      }
    }
  }

  static std::vector<std::string> variableNames(const robot::RobotModel& m) {
    std::vector<std::string> names;
    for (const auto& v : m.variables()) names.push_back(v.name);
    return names;
  }

  // Every link's world pose for positions q, from the validator's own kinematics (KDL), the
  // robot standing where the plan says.
  // The validator's collision model is placed there too.
  const std::vector<geometry::Pose>& linksAt(const Eigen::VectorXd& q) {
    kinematics_.linkPoses(q, model_->rootPose(), all_links_, every_link_pose_);
    link_poses_.resize(link_order_.size());
    for (std::size_t l = 0; l < link_order_.size(); ++l)
      link_poses_[l] = every_link_pose_[static_cast<std::size_t>(link_order_[l])];
    collision_.setLinkPoses(every_link_pose_);
    return link_poses_;
  }

  geometry::Pose heldPose(const std::vector<geometry::Pose>& links, const RecordedHold& h) const {
    return links[static_cast<std::size_t>(model_->group(h.arm).tip)] *
           grasps_.object_T_tool.at(h.grasp).inverse(Eigen::Isometry);
  }
  geometry::Pose heldPose(const Eigen::VectorXd& q, const RecordedHold& h) { return heldPose(linksAt(q), h); }

  void checkHolding() {
    std::size_t first = plan_.segments.size(), last = 0;
    for (std::size_t i = 0; i < plan_.segments.size(); ++i)
      if (!plan_.segments[i].held_by.empty()) {
        first = std::min(first, i);
        last = i;
      }
    for (std::size_t i = 0; i < plan_.segments.size(); ++i) {
      const auto& seg = plan_.segments[i];
      for (const auto& w : seg.waypoints) {
        if (seg.held_by.empty()) {
          // Resting: before the first grasp (at the start), after the last release (at the
          // goal), and between them only where it was put down on a support, stably.
          if (first == plan_.segments.size()) {
            add(w.time, "drop", fmt("the object is never held (segment %zu, %s)", i, seg.kind.c_str()));
          } else if (i > first && i < last) {
            if (!checked_rest_ || !closeTo(*checked_rest_, w.object)) {
              checked_rest_ = w.object;
              rest_reason_ = restsStably(w.object);
            }
            if (!rest_reason_.empty())
              add(w.time, "drop",
                  fmt("the object is left alone between start and goal where nothing holds it up (segment %zu, %s): %s",
                      i, seg.kind.c_str(), rest_reason_.c_str()));
          } else {
            const geometry::Pose& rest = i < first ? problem_.start : problem_.goal;
            if (!closeTo(w.object, rest))
              add(w.time, "drop",
                  fmt("the unheld object is away from the %s (%s)", i < first ? "start" : "goal",
                      offBy(w.object, rest).c_str()));
          }
          continue;
        }
        for (const auto& h : seg.held_by) {
          const double finger = w.q[arms_.at(h.arm).finger];
          const double closed = grasps_.closedFor(h.grasp);
          // A gripper holds at its grasp's closed value: opened further it grips loosely (or not
          // at all), closed further it presses through the object.
          if (finger > closed + s_.finger_tolerance)
            add(w.time, "open_gripper",
                fmt("%s holds the object with its gripper open (%.4f m, closed is %.4f, at most %.4f more)",
                    h.arm.c_str(), finger, closed, s_.finger_tolerance));
          else if (finger < closed - s_.finger_tolerance)
            add(w.time, "squeeze",
                fmt("%s holds the object with its gripper closed past the grasp (%.4f m, closed is %.4f, at most "
                    "%.4f less)",
                    h.arm.c_str(), finger, closed, s_.finger_tolerance));
          const geometry::Pose held = heldPose(w.q, h);
          if (!closeTo(held, w.object))
            add(w.time, "grasp",
                h.arm + " with grasp " + h.grasp + " does not hold the object where the plan puts it (" +
                    offBy(held, w.object) + ")");
          checkSqueeze(h, w);
        }
      }
    }
  }

  // Empty when the object at `pose` rests stably on the upward face of a box obstacle; else
  // why not (for the nearest face).
  std::string restsStably(const geometry::Pose& pose) {
    if (!object_mesh_) {
      object_mesh_ = collision::surfaceMesh(problem_.scene->object.shape.shape);
      if (object_mesh_) object_com_ = geometry::centreOfMass(*object_mesh_);
    }
    if (!object_mesh_) return "the object has no surface to rest on";
    std::string why = "no obstacle has an upward face to rest on";
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& o : problem_.scene->obstacles) {
      const auto* box = std::get_if<collision::Box>(&o.shape.shape);
      if (box == nullptr) continue;
      const auto face = geometry::topFace(o.name, box->size, o.pose);
      if (!face) continue;
      const auto r = geometry::restingOn(*object_mesh_, object_com_, pose, *face, s_.rest_gap, s_.contact_tolerance,
                                         s_.rest_margin);
      if (r.stable) return {};
      if (std::abs(r.gap) < nearest) {
        nearest = std::abs(r.gap);
        why = r.reason;
      }
    }
    return why;
  }

  // Where a hold begins (the first waypoint of a segment it holds in that the one before did
  // not), the hand holds something: two links of the hand touch the object, one of them a
  // finger (a parallel jaw may move one finger against a fixed one), and the object lies
  // between them: the other link is ahead of the finger in the direction it closes (and the
  // finger ahead of the other, when that one is a finger too). Finger links and their closing
  // directions are found by moving the finger variable, not from a list.
  // All along the hold, the same holds again wherever the holder's grasp or finger value
  // changes (a gripper opening while it carries lets go).
  void checkContact() {
    std::map<std::string, std::pair<std::string, double>> holding;  // arm -> grasp, finger last checked
    for (const auto& seg : plan_.segments) {
      std::map<std::string, std::pair<std::string, double>> now;
      for (const auto& h : seg.held_by) {
        const int finger = arms_.at(h.arm).finger;
        const auto was = holding.find(h.arm);
        std::optional<std::pair<std::string, double>> last;
        if (was != holding.end()) last = was->second;
        for (const auto& w : seg.waypoints) {
          const double value = w.q[finger];
          if (last && last->first == h.grasp && std::abs(last->second - value) < 1e-9) continue;
          last = std::pair{h.grasp, value};
          checkGrip(h, w);
        }
        if (last) now[h.arm] = *last;  // a segment without waypoints leaves what was checked
      }
      holding = std::move(now);
    }
  }

  // The arm closing on the object (a grasp segment) or opening from it (a release) presses
  // into it no deeper than a holder may, at every waypoint: fingers that close past the object
  // go through it.
  void checkClosing() {
    for (const auto& seg : plan_.segments) {
      if ((seg.kind != "grasp" && seg.kind != "release") || !arms_.contains(seg.arm)) continue;
      const RecordedHold hand{seg.arm, ""};
      const int finger = arms_.at(seg.arm).finger;
      std::optional<double> last;
      for (const auto& w : seg.waypoints) {
        if (last && std::abs(*last - w.q[finger]) < 1e-9) continue;
        last = w.q[finger];
        const auto [depth, link] = deepest(hand, w.q, w.object);
        if (depth > s_.max_squeeze)
          add(w.time, "squeeze",
              fmt("%s closing on the object (%s segment): it reaches %.2f mm into %s (at most %.2f mm)",
                  seg.arm.c_str(), seg.kind.c_str(), depth * 1e3, link.c_str(), s_.max_squeeze * 1e3));
      }
    }
  }

  void checkGrip(const RecordedHold& h, const RecordedWaypoint& w) {
    if (const auto why = gripFault(h, w.q, w.object); !why.empty()) add(w.time, "no_contact", why);
  }

  // Empty when the hand holds the object at `object` with the links at q as checkContact()
  // asks; else why not.
  std::string gripFault(const RecordedHold& h, const Eigen::VectorXd& q, const geometry::Pose& object) {
    const auto& fingers = fingersOf(h, q);
    const geometry::Pose tool = linksAt(q)[static_cast<std::size_t>(model_->group(h.arm).tip)];
    collision_.setObjectPose(object);
    struct Touch {
      std::string link;
      Eigen::Vector3d centre;
      const Finger* finger;
    };
    std::vector<Touch> touching;
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& name : arms_.at(h.arm).gripper_links) {
      const auto f = std::find_if(fingers.begin(), fingers.end(), [&](const Finger& x) { return x.link == name; });
      const double d = collision_.distanceToObject(name);
      if (f != fingers.end()) nearest = std::min(nearest, d);
      if (d <= s_.contact_tolerance)
        touching.push_back({name, *collision_.bodyCentre(name), f != fingers.end() ? &*f : nullptr});
    }
    const auto fingers_touching = static_cast<std::size_t>(
        std::count_if(touching.begin(), touching.end(), [](const Touch& t) { return t.finger != nullptr; }));
    if (touching.size() < 2 || fingers_touching < 1)
      return fmt(
          "%s with grasp %s holds nothing: %zu links of its hand touch the object, %zu of them moved by its finger "
          "(two are needed, one a finger; the nearest finger is %.1f mm off)",
          h.arm.c_str(), h.grasp.c_str(), touching.size(), fingers_touching, nearest * 1e3);
    auto ahead = [&](const Touch& from, const Touch& to) {
      return (to.centre - from.centre).dot(tool.linear() * from.finger->closing) > 0.0;
    };
    for (const auto& f : touching)
      for (const auto& g : touching)
        if (&f != &g && f.finger != nullptr && ahead(f, g) && (g.finger == nullptr || ahead(g, f))) return {};
    return fmt(
        "%s with grasp %s does not hold the object between its fingers: the links touching it (%s ...) do not face "
        "each other across it",
        h.arm.c_str(), h.grasp.c_str(), touching.front().link.c_str());
  }

  // How deep the object reaches into the holder's hand where it holds it: checked wherever the
  // arm, grasp or finger value differs from the state checked before.
  void checkSqueeze(const RecordedHold& h, const RecordedWaypoint& w) {
    const auto finger = w.q[arms_.at(h.arm).finger];
    auto& last = squeeze_checked_[h.arm];
    if (last && last->first == h.grasp && std::abs(last->second - finger) < 1e-9) return;
    last = std::pair{h.grasp, finger};
    const auto [depth, link] = deepest(h, w.q, w.object);
    if (depth > s_.max_squeeze)
      add(w.time, "squeeze",
          fmt("%s with grasp %s: the object reaches %.2f mm into %s (at most %.2f mm)", h.arm.c_str(), h.grasp.c_str(),
              depth * 1e3, link.c_str(), s_.max_squeeze * 1e3));
  }

  // The deepest the object at `object` reaches into a link of the holder's hand, and the link.
  std::pair<double, std::string> deepest(const RecordedHold& h, const Eigen::VectorXd& q,
                                         const geometry::Pose& object) {
    linksAt(q);
    collision_.setObjectPose(object);
    std::pair<double, std::string> worst{0.0, ""};
    for (const auto& name : arms_.at(h.arm).gripper_links)
      if (const double depth = collision_.depthInObject(name); depth > worst.first) worst = {depth, name};
    return worst;
  }

 public:
  // Every grasp, with every gripping arm: the hand closed on the object as the grasp says,
  // measured as a hold is (the arm at the robot's neutral positions; only the hand matters).
  std::vector<GraspFit> measureGrasps() {
    std::vector<GraspFit> out;
    try {
      grasps_ = readGrasps(problem_.scene->object.grasps_file);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot read the grasp file " + problem_.scene->object.grasps_file.string() + ": " +
                               e.what());
    }
    for (const auto& g : plan_.grasps) {
      grasps_.object_T_tool[g.name] = g.object_T_tool;
      grasps_.closed[g.name] = g.finger_closed;
    }
    for (const auto& [arm_name, arm] : arms_)
      for (const auto& [grasp, object_T_tool] : grasps_.object_T_tool) {
        Eigen::VectorXd q = model_->neutral();
        q[arm.finger] = grasps_.closedFor(grasp);
        const RecordedHold h{arm_name, grasp};
        const geometry::Pose object =
            linksAt(q)[static_cast<std::size_t>(model_->group(arm_name).tip)] * object_T_tool.inverse(Eigen::Isometry);
        GraspFit fit{grasp, arm_name, {}, 0.0};
        fit.fault = gripFault(h, q, object);
        const auto [depth, link] = deepest(h, q, object);
        fit.squeeze = depth;
        if (fit.fault.empty() && fit.squeeze > s_.max_squeeze)
          fit.fault = fmt("the object reaches %.2f mm into %s (at most %.2f mm)", fit.squeeze * 1e3, link.c_str(),
                          s_.max_squeeze * 1e3);
        out.push_back(fit);
      }
    return out;
  }

 private:
  struct Finger {
    std::string link;
    Eigen::Vector3d closing;  // where the finger variable closes the link's bodies, in the tool frame (unit)
  };
  const std::vector<Finger>& fingersOf(const RecordedHold& h, const Eigen::VectorXd& q) {
    auto& known = fingers_[h.arm];
    if (!known.empty()) return known;
    const int finger = arms_.at(h.arm).finger;
    const auto& v = model_->variables()[static_cast<std::size_t>(finger)];
    // Closing moves the variable from the grasp file's open value toward the closed one.
    const double step = grasps_.closedFor(h.grasp) < grasps_.finger_open ? -1e-3 : 1e-3;
    Eigen::VectorXd moved = q;
    moved[finger] = std::clamp(q[finger] + step, v.lower, v.upper);
    const double sign = moved[finger] == q[finger] + step ? 1.0 : -1.0;  // at the range's end: the other way, reversed
    if (sign < 0) moved[finger] = std::clamp(q[finger] - step, v.lower, v.upper);
    const auto& names = arms_.at(h.arm).gripper_links;
    const geometry::Pose tool = linksAt(q)[static_cast<std::size_t>(model_->group(h.arm).tip)];
    std::vector<std::optional<Eigen::Vector3d>> before;
    for (const auto& name : names) before.push_back(collision_.bodyCentre(name));
    linksAt(moved);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!before[i]) continue;  // a frame without bodies
      const Eigen::Vector3d d = sign * (*collision_.bodyCentre(names[i]) - *before[i]);
      if (d.norm() > 1e-9) known.push_back({names[i], tool.linear().transpose() * d.normalized()});
    }
    return known;
  }

  // Limits as the URDF states them, read by the validator's kinematics.
  void checkContinuity() {
    const auto& vars = model_->variables();
    const RecordedWaypoint* previous = nullptr;
    for (std::size_t i = 0; i < plan_.segments.size(); ++i) {
      const auto& seg = plan_.segments[i];
      for (std::size_t k = 0; k < seg.waypoints.size(); ++k) {
        const auto& w = seg.waypoints[k];
        for (std::size_t v = 0; v < vars.size(); ++v) {
          const double x = w.q[static_cast<Eigen::Index>(v)];
          const auto& l = kinematics_.limits(v);
          if (!std::isfinite(x) || x < l.lower - 1e-6 || x > l.upper + 1e-6)
            add(w.time, "joint_limits",
                fmt("%s at %.4f is outside [%.4f, %.4f]", vars[v].name.c_str(), x, l.lower, l.upper));
        }
        if (previous != nullptr) {
          const double dt = w.time - previous->time;
          if (dt < 0) add(w.time, "teleport", fmt("time runs backwards (%.4f s)", dt));
          if (timedMove(*previous, w))
            checkDynamics(*previous, w);
          else
            checkUntimed(*previous, w);
          for (std::size_t v = 0; v < vars.size(); ++v) {
            const double dq = std::abs(w.q[static_cast<Eigen::Index>(v)] - previous->q[static_cast<Eigen::Index>(v)]);
            const double limit = kinematics_.limits(v).velocity > 0 ? kinematics_.limits(v).velocity : 1.0;
            if (dq > 1e-9 && dt > 0) report_.max_velocity_ratio = std::max(report_.max_velocity_ratio, dq / dt / limit);
            if (dq > 1e-9 && (dt <= 0 || dq / dt > limit * s_.speed_tolerance)) {
              add(w.time, "teleport",
                  fmt("%s moves %.4f in %.4f s (limit %.3f/s)", vars[v].name.c_str(), dq, dt, limit));
              break;
            }
          }
          if (seg.kind == "transfer" && k > 0) {
            const double jump = (w.q - previous->q).cwiseAbs().maxCoeff();
            if (jump > s_.max_joint_jump)
              add(w.time, "jump", fmt("a joint jumps %.3f rad while following (limit %.3f)", jump, s_.max_joint_jump));
          }
          if (!closeTo(w.object, previous->object) && (k == 0 || seg.held_by.empty()))
            add(w.time, "teleport", "the object jumps " + offBy(w.object, previous->object));
          // A segment starts where the one before it ended: the plan format joins segments
          // without a motion between them, so any difference is a move no one planned.
          if (k == 0) {
            const double seam = (w.q - previous->q).cwiseAbs().maxCoeff();
            if (!(seam <= s_.seam_tolerance))
              add(w.time, "seam",
                  fmt("segment %zu (%s) does not start where segment %zu ended: a joint differs by %.4f rad", i,
                      seg.kind.c_str(), i - 1, seam));
          }
        }
        previous = &w;
      }
    }
  }

  // What is not a timed move: two waypoints at one time, whose velocities (when given) differ
  // by no more than one control period's acceleration; or a move without velocities at one of
  // its ends, which a controller can only execute stopping at each waypoint: both ends at rest,
  // and its time at least the fastest rest-to-rest move of each joint within its limits.
  void checkUntimed(const RecordedWaypoint& a, const RecordedWaypoint& b) {
    const auto& vars = model_->variables();
    const double dt = b.time - a.time;
    const bool velocities = a.qd.size() > 0 && b.qd.size() > 0;
    for (std::size_t v = 0; v < vars.size(); ++v) {
      const auto e = static_cast<Eigen::Index>(v);
      const auto& l = kinematics_.limits(v);
      const double vlim = l.velocity > 0 ? l.velocity : 1.0,
                   alim = l.acceleration > 0 ? l.acceleration : s_.default_acceleration;
      if (dt <= 0) {
        const double step = velocities ? std::abs(b.qd[e] - a.qd[e]) : 0.0;
        if (step > alim * s_.control_period + 1e-9) {
          add(b.time, "continuity",
              fmt("%s's velocity steps from %.4f to %.4f at one time (at most %.4f/s^2 x %.3f s = %.4f in one "
                  "control period)",
                  vars[v].name.c_str(), a.qd[e], b.qd[e], alim, s_.control_period, alim * s_.control_period));
          return;
        }
        continue;
      }
      for (const auto* end : {&a, &b})
        if (end->qd.size() > 0 && std::abs(end->qd[e]) > 1e-9) {
          add(b.time, "continuity",
              fmt("%s moves at %.4f/s where a move without velocities begins or ends (it stops at each waypoint)",
                  vars[v].name.c_str(), end->qd[e]));
          return;
        }
      const double d = std::abs(b.q[e] - a.q[e]);
      const double fastest = d <= vlim * vlim / alim ? 2.0 * std::sqrt(d / alim) : d / vlim + vlim / alim;
      if (dt < fastest * (1.0 - 1e-6)) {
        add(b.time, "continuity",
            fmt("%s moves %.4f in %.4f s without velocities: stopping at each waypoint it needs at least %.4f s "
                "(limits %.3f/s, %.3f/s^2)",
                vars[v].name.c_str(), d, dt, fastest, vlim, alim));
        return;
      }
    }
  }

  // A timed move: the executed quintic within the joints' position, velocity and acceleration
  // limits at every sample (the limits themselves, no tolerance: a controller enforces them).
  void checkDynamics(const RecordedWaypoint& a, const RecordedWaypoint& b) {
    const auto& vars = model_->variables();
    const Quintic move(a, b);
    const std::size_t n = std::max<std::size_t>(2, s_.dynamics_samples);
    bool position_reported = false, velocity_reported = false, acceleration_reported = false;
    for (std::size_t k = 0; k <= n; ++k) {
      const double t = move.duration() * static_cast<double>(k) / static_cast<double>(n);
      const Eigen::VectorXd q = move.position(t), qd = move.velocity(t), qdd = move.acceleration(t);
      for (std::size_t v = 0; v < vars.size(); ++v) {
        const auto e = static_cast<Eigen::Index>(v);
        const auto& l = kinematics_.limits(v);
        const double vlim = l.velocity > 0 ? l.velocity : 1.0,
                     alim = l.acceleration > 0 ? l.acceleration : s_.default_acceleration;
        const double rv = std::abs(qd[e]) / vlim, ra = std::abs(qdd[e]) / alim;
        report_.max_velocity_ratio = std::max(report_.max_velocity_ratio, rv);
        report_.max_acceleration_ratio = std::max(report_.max_acceleration_ratio, ra);
        if (!position_reported && (q[e] < l.lower - 1e-6 || q[e] > l.upper + 1e-6)) {
          add(a.time + t, "joint_limits",
              fmt("%s at %.4f is outside [%.4f, %.4f] between waypoints", vars[v].name.c_str(), q[e], l.lower,
                  l.upper));
          position_reported = true;
        }
        if (!velocity_reported && !(rv <= 1.0 + 1e-9)) {
          add(a.time + t, "velocity", fmt("%s moves at %.4f/s (limit %.4f/s)", vars[v].name.c_str(), qd[e], vlim));
          velocity_reported = true;
        }
        if (!acceleration_reported && !(ra <= 1.0 + 1e-9)) {
          add(a.time + t, "acceleration",
              fmt("%s accelerates at %.4f/s^2 (limit %.4f/s^2)", vars[v].name.c_str(), qdd[e], alim));
          acceleration_reported = true;
        }
      }
    }
  }

  // Every state between waypoints at the resolution: collision-free. Long plans are replayed
  // in pieces of whole segments, several per thread, each thread with kinematics and a
  // collision model of its own taking the next piece when done (a piece where the object
  // passes the fixture costs many times one where the arms move in the open); what they find
  // is reported in the plan's order, as one replay would.
  void replay() {
    const std::size_t segments = plan_.segments.size();
    std::size_t waypoints = 0;
    for (const auto& seg : plan_.segments) waypoints += seg.waypoints.size();
    // A short plan is one piece; a long one about eight a thread, of equal numbers of waypoints.
    const std::size_t threads =
        waypoints < 400
            ? 1
            : std::min(segments,
                       s_.threads > 0 ? s_.threads : std::max<std::size_t>(1, std::thread::hardware_concurrency()));
    const std::size_t wanted = threads == 1 ? 1 : std::min(segments, 8 * threads);
    std::vector<std::size_t> cuts{0};
    for (std::size_t i = 0, count = 0; i < segments; ++i) {
      count += plan_.segments[i].waypoints.size();
      if (count * wanted >= waypoints * cuts.size() && cuts.size() < wanted && i + 1 < segments) cuts.push_back(i + 1);
    }
    cuts.push_back(segments);
    const std::size_t pieces = cuts.size() - 1;
    struct Piece {
      std::vector<Violation> found;
      std::size_t states = 0;
    };
    std::vector<Piece> results(pieces);
    std::vector<std::exception_ptr> errors(threads);
    std::atomic<std::size_t> next{0};
    auto work = [&](UrdfKinematics& kinematics, ReplayCollision& collision, std::vector<geometry::Pose>& scratch) {
      for (std::size_t p; (p = next.fetch_add(1)) < pieces;)
        results[p].states = replaySegments(cuts[p], cuts[p + 1], kinematics, collision, scratch, results[p].found);
    };
    auto run = [&](std::size_t t) {
      try {
        if (t == 0) {
          work(kinematics_, collision_, every_link_pose_);
          return;
        }
        UrdfKinematics kinematics(model_->urdfFile(), variableNames(*model_), model_->jointLimitsFile());
        ReplayCollision collision(*model_, kinematics, *problem_.scene, s_.mesh_tolerance);
        std::vector<geometry::Pose> scratch;
        work(kinematics, collision, scratch);
      } catch (...) {
        errors[t] = std::current_exception();
        next = pieces;  // the others stop at their next piece
      }
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < std::min(threads, pieces); ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& t : pool) t.join();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);
    for (const auto& r : results) {
      report_.states_checked += r.states;
      for (const auto& v : r.found) add(v.time, v.kind, v.message, v.bodies);
    }
  }

  // Replays segments [from, to) with `kinematics` and `collision` (links posed in `scratch`):
  // what it finds goes to `found`, in order; the states it checked are returned.
  std::size_t replaySegments(std::size_t from, std::size_t to, UrdfKinematics& kinematics, ReplayCollision& collision,
                             std::vector<geometry::Pose>& scratch, std::vector<Violation>& found) const {
    const auto& vars = model_->variables();
    std::size_t states = 0;
    std::vector<geometry::Pose> links(link_order_.size());
    // The previous segment's last waypoint.
    const RecordedWaypoint* before = from > 0 ? &plan_.segments[from - 1].waypoints.back() : nullptr;
    for (std::size_t i = from; i < to; ++i) {
      const auto& seg = plan_.segments[i];
      // Who may touch the object: the holders, and the gripper closing on it or opening from it.
      std::vector<std::string> allowed;
      for (const auto& h : seg.held_by)
        allowed.insert(allowed.end(), arms_.at(h.arm).gripper_links.begin(), arms_.at(h.arm).gripper_links.end());
      const bool fingers = seg.kind == "grasp" || seg.kind == "release";
      if (fingers && arms_.contains(seg.arm))
        allowed.insert(allowed.end(), arms_.at(seg.arm).gripper_links.begin(), arms_.at(seg.arm).gripper_links.end());
      for (std::size_t k = 0; k < seg.waypoints.size(); ++k) {
        const auto& b = seg.waypoints[k];
        // The first waypoint is reached from the segment before: replayed like any move, so
        // that a seam the continuity check reports is also checked for what it hits.
        const auto& a = k > 0 ? seg.waypoints[k - 1] : (before != nullptr ? *before : b);
        // A timed move follows its quintic, an untimed one the straight line.
        std::optional<Quintic> curve;
        if (timedMove(a, b)) curve.emplace(a, b);
        auto at = [&](double u) -> Eigen::VectorXd {
          return curve ? curve->position(u * curve->duration()) : Eigen::VectorXd(a.q + u * (b.q - a.q));
        };
        double travel = 0.0;                // a bound on any robot point's travel: 1.2 m of lever per radian
        const int pieces = curve ? 16 : 1;  // a curve's length from its chords
        for (int p = 0; p < pieces; ++p) {
          const Eigen::VectorXd q0 = at(static_cast<double>(p) / pieces), q1 = at(static_cast<double>(p + 1) / pieces);
          for (std::size_t v = 0; v < vars.size(); ++v) {
            const auto& l = kinematics.limits(v);
            travel += std::abs(q1[static_cast<Eigen::Index>(v)] - q0[static_cast<Eigen::Index>(v)]) *
                      (l.continuous || l.lower < -1e-9 || l.upper > 0.1 ? 1.2 : 1.0);
          }
        }
        const double stepped = std::ceil(travel / s_.resolution);
        if (!(stepped <= static_cast<double>(s_.max_states_per_move))) {
          found.push_back({b.time,
                           "format",
                           fmt("a move of %.3g rad-equivalent cannot be replayed at %.3g m (more than %zu states)",
                               travel, s_.resolution, s_.max_states_per_move),
                           {}});
          continue;
        }
        const bool first = k == 0 && before == nullptr;
        const std::size_t steps = first ? 0 : std::max<std::size_t>(1, static_cast<std::size_t>(stepped));
        for (std::size_t j = first ? 0 : 1; j <= steps; ++j) {
          const double u = first ? 0.0 : static_cast<double>(j) / static_cast<double>(steps);
          const Eigen::VectorXd q = at(u);
          const double t = a.time + u * (b.time - a.time);
          kinematics.linkPoses(q, model_->rootPose(), all_links_, scratch);
          for (std::size_t l = 0; l < link_order_.size(); ++l)
            links[l] = scratch[static_cast<std::size_t>(link_order_[l])];
          collision.setLinkPoses(scratch);
          // The object rides with the carrier's tool frame; where it rests, at its recorded pose.
          collision.setObjectPose(seg.held_by.empty() ? a.object : heldPose(links, seg.held_by.front()));
          collision.setObjectTouchable(allowed);
          ++states;
          if (const auto c = collision.firstContact())
            found.push_back({t, "collision", c->a + " touches " + c->b + " (" + seg.kind + ")", {c->a, c->b}});
        }
      }
      before = &seg.waypoints.back();
    }
    return states;
  }

  const PlanRecord& plan_;
  const scene::Problem& problem_;
  std::shared_ptr<const robot::RobotModel> model_;
  const ValidationSettings& s_;
  UrdfKinematics kinematics_;
  ReplayCollision collision_;
  std::vector<int> link_order_;                               // per model link: its index in kinematics_
  std::vector<int> all_links_;                                // every link of kinematics_, in its order
  std::vector<geometry::Pose> every_link_pose_, link_poses_;  // scratch of linksAt(): by kinematics_ and by model order
  std::map<std::string, robot::GripperArm> arms_;
  GraspFile grasps_;
  std::map<std::string, std::vector<Finger>> fingers_;  // per arm
  std::map<std::string, std::optional<std::pair<std::string, double>>>
      squeeze_checked_;  // per arm: grasp and finger value
  std::map<std::string, std::size_t> per_kind_;
  ValidationReport report_;
  std::shared_ptr<const geometry::TriangleMesh> object_mesh_;  // the object's surface, when a put-down is checked
  Eigen::Vector3d object_com_ = Eigen::Vector3d::Zero();
  std::optional<geometry::Pose> checked_rest_;  // the last put-down pose checked, and what was found
  std::string rest_reason_;
};

}  // namespace

ValidationReport validatePlan(const PlanRecord& plan, const scene::Problem& problem,
                              std::shared_ptr<const robot::RobotModel> model, const ValidationSettings& settings) {
  return Validator(plan, problem, std::move(model), settings).run();
}

ValidationReport validatePlan(const plan::Plan& plan, const scene::Problem& problem,
                              std::shared_ptr<const robot::RobotModel> model, const ValidationSettings& settings) {
  // What the plan file would hold, read the validator's way.
  PlanRecord record;
  try {
    record = readPlanRecord(plan::toJson(plan), "the plan");
  } catch (const scene::SceneError& e) {
    ValidationReport report;
    report.violations.push_back({0.0, "format", e.what(), {}});
    report.violation_count = 1;
    return report;
  }
  return validatePlan(record, problem, std::move(model), settings);
}

std::vector<GraspFit> measureGrasps(const scene::Problem& problem, std::shared_ptr<const robot::RobotModel> model,
                                    const std::vector<plan::PlanGrasp>& extra, const ValidationSettings& settings) {
  PlanRecord none;
  for (const auto& g : extra) none.grasps.push_back({g.name, g.object_T_tool, g.finger_closed});
  return Validator(none, problem, std::move(model), settings).measureGrasps();
}

}  // namespace tangle::validation
