#include "tangle/validation/PlanRecord.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tangle/scene/SceneError.h"

namespace tangle::validation {

namespace {

constexpr const char* kKinds[] = {"transit", "approach", "grasp", "transfer", "release", "retreat"};

// One reading of one plan: every fault names the field it is in.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  PlanRecord read(const nlohmann::json& j) {
    if (!j.is_object()) fail("", "the plan is not a JSON object");
    if (!j.contains("format") || j.at("format") != "tangle-plan") fail("format", "expected \"tangle-plan\"");
    if (!j.contains("version") || !j.at("version").is_number_integer() || j.at("version").get<long long>() != 1)
      fail("version", "expected 1");
    PlanRecord r;
    r.problem = text(j, "problem", "problem");
    r.robot = text(j, "robot", "robot");
    const auto& vars = field(j, "variables", "variables");
    if (!vars.is_array() || vars.empty()) fail("variables", "expected a non-empty list of names");
    for (std::size_t i = 0; i < vars.size(); ++i) {
      if (!vars[i].is_string()) fail(index("variables", i), "expected a name");
      r.variables.push_back(vars[i].get<std::string>());
    }
    if (j.contains("robot_pose")) r.robot_pose = pose(j.at("robot_pose"), "robot_pose");
    const auto& segs = field(j, "segments", "segments");
    if (!segs.is_array()) fail("segments", "expected a list");
    for (std::size_t i = 0; i < segs.size(); ++i)
      r.segments.push_back(segment(segs[i], index("segments", i), r.variables.size()));
    if (j.contains("grasps")) {
      const auto& gs = j.at("grasps");
      if (!gs.is_array()) fail("grasps", "expected a list");
      for (std::size_t i = 0; i < gs.size(); ++i) {
        const std::string at = index("grasps", i);
        RecordedGrasp g;
        g.name = text(gs[i], "name", at + ".name");
        g.object_T_tool = pose(field(gs[i], "pose", at + ".pose"), at + ".pose");
        g.finger_closed = number(field(gs[i], "finger_closed", at + ".finger_closed"), at + ".finger_closed");
        r.grasps.push_back(std::move(g));
      }
    }
    return r;
  }

 private:
  [[noreturn]] void fail(const std::string& at, const std::string& why) const {
    throw scene::SceneError(source_, 0, at, why);
  }

  static std::string index(const std::string& at, std::size_t i) { return at + "[" + std::to_string(i) + "]"; }

  const nlohmann::json& field(const nlohmann::json& j, const char* key, const std::string& at) const {
    if (!j.is_object()) fail(at, "its parent is not a JSON object");
    if (!j.contains(key)) fail(at, "missing");
    return j.at(key);
  }

  std::string text(const nlohmann::json& j, const char* key, const std::string& at) const {
    const auto& v = field(j, key, at);
    if (!v.is_string()) fail(at, "expected a string");
    return v.get<std::string>();
  }

  double number(const nlohmann::json& v, const std::string& at) const {
    if (!v.is_number()) fail(at, "expected a number");
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(at, "not a finite number");
    return x;
  }

  Eigen::VectorXd numbers(const nlohmann::json& v, std::size_t n, const std::string& at) const {
    if (!v.is_array() || v.size() != n) fail(at, "expected a list of " + std::to_string(n) + " numbers");
    Eigen::VectorXd x(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) x[static_cast<Eigen::Index>(i)] = number(v[i], index(at, i));
    return x;
  }

  geometry::Pose pose(const nlohmann::json& j, const std::string& at) const {
    const Eigen::VectorXd p = numbers(field(j, "position", at + ".position"), 3, at + ".position");
    const Eigen::VectorXd q = numbers(field(j, "orientation", at + ".orientation"), 4, at + ".orientation");
    // The planner writes unit quaternions to 17 digits; one farther off is not its rotation.
    if (std::abs(q.norm() - 1.0) > 1e-6)
      fail(at + ".orientation", "not a unit quaternion [w, x, y, z] (norm " + std::to_string(q.norm()) + ")");
    geometry::Pose out = geometry::Pose::Identity();
    out.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
    out.translation() = p;
    return out;
  }

  RecordedSegment segment(const nlohmann::json& j, const std::string& at, std::size_t variables) const {
    RecordedSegment s;
    s.kind = text(j, "kind", at + ".kind");
    if (std::find(std::begin(kKinds), std::end(kKinds), s.kind) == std::end(kKinds))
      fail(at + ".kind", "unknown kind '" + s.kind + "'");
    s.arm = text(j, "arm", at + ".arm");
    const auto& held = field(j, "held_by", at + ".held_by");
    if (!held.is_array()) fail(at + ".held_by", "expected a list");
    for (std::size_t h = 0; h < held.size(); ++h) {
      const std::string ah = index(at + ".held_by", h);
      s.held_by.push_back({text(held[h], "arm", ah + ".arm"), text(held[h], "grasp", ah + ".grasp")});
    }
    const auto& ws = field(j, "waypoints", at + ".waypoints");
    if (!ws.is_array() || ws.empty()) fail(at + ".waypoints", "expected a non-empty list");
    for (std::size_t w = 0; w < ws.size(); ++w) {
      const std::string aw = index(at + ".waypoints", w);
      RecordedWaypoint p;
      p.time = number(field(ws[w], "time", aw + ".time"), aw + ".time");
      p.q = numbers(field(ws[w], "q", aw + ".q"), variables, aw + ".q");
      if (ws[w].contains("qd") || ws[w].contains("qdd")) {
        p.qd = numbers(field(ws[w], "qd", aw + ".qd"), variables, aw + ".qd");
        p.qdd = numbers(field(ws[w], "qdd", aw + ".qdd"), variables, aw + ".qdd");
      }
      p.object = pose(field(ws[w], "object", aw + ".object"), aw + ".object");
      s.waypoints.push_back(std::move(p));
    }
    return s;
  }

  std::string source_;
};

}  // namespace

std::size_t PlanRecord::waypointCount() const {
  std::size_t n = 0;
  for (const auto& s : segments) n += s.waypoints.size();
  return n;
}

double PlanRecord::duration() const { return segments.empty() ? 0.0 : segments.back().waypoints.back().time; }

PlanRecord readPlanRecord(const nlohmann::json& plan, const std::string& source) {
  try {
    return Reader(source).read(plan);
  } catch (const nlohmann::json::exception& e) {  // a type the checks above did not expect
    throw scene::SceneError(source, 0, "", std::string("unexpected JSON: ") + e.what());
  }
}

PlanRecord loadPlanRecord(const std::filesystem::path& file) {
  scene::requireInputFile(file);
  std::ifstream in(file);
  if (!in) throw scene::SceneError(file, 0, "", "cannot read the plan file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw scene::SceneError(file, 0, "", std::string("not JSON (") + e.what() + ")");
  }
  return readPlanRecord(j, file.string());
}

}  // namespace tangle::validation
