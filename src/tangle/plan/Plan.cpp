#include "tangle/plan/Plan.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "tangle/scene/SceneError.h"
#include "tangle/util/AtomicFile.h"

namespace tangle::plan {

namespace {

constexpr const char* kFormat = "tangle-plan";
constexpr int kVersion = 1;

nlohmann::json poseJson(const geometry::Pose& p) {
  const Eigen::Quaterniond q = geometry::orientationOf(p);
  const auto& t = p.translation();
  return {{"position", {t.x(), t.y(), t.z()}}, {"orientation", {q.w(), q.x(), q.y(), q.z()}}};
}

[[noreturn]] void bad(const std::string& source, const std::string& field, const std::string& why) {
  throw scene::SceneError(source, 0, field, why);
}

const nlohmann::json& member(const nlohmann::json& j, const char* key, const std::string& source,
                             const std::string& where) {
  if (!j.is_object() || !j.contains(key)) bad(source, where + key, "missing");
  return j.at(key);
}

std::vector<double> numbers(const nlohmann::json& j, std::size_t n, const std::string& source,
                            const std::string& field) {
  if (!j.is_array() || (n != 0 && j.size() != n)) bad(source, field, "expected " + std::to_string(n) + " numbers");
  std::vector<double> v;
  for (const auto& x : j) {
    if (!x.is_number()) bad(source, field, "expected numbers");
    v.push_back(x.get<double>());
    if (!std::isfinite(v.back())) bad(source, field, "not finite");
  }
  return v;
}

geometry::Pose poseFrom(const nlohmann::json& j, const std::string& source, const std::string& field) {
  const auto p = numbers(member(j, "position", source, field + "."), 3, source, field + ".position");
  const auto q = numbers(member(j, "orientation", source, field + "."), 4, source, field + ".orientation");
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(n - 1.0) > 1e-3) bad(source, field + ".orientation", "not a unit quaternion");
  return geometry::poseFromXyzWxyz({p[0], p[1], p[2]}, {q[0], q[1], q[2], q[3]});
}

}  // namespace

const char* toString(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::Transit:
      return "transit";
    case SegmentKind::Approach:
      return "approach";
    case SegmentKind::Grasp:
      return "grasp";
    case SegmentKind::Transfer:
      return "transfer";
    case SegmentKind::Release:
      return "release";
    case SegmentKind::Retreat:
      return "retreat";
  }
  return "unknown";
}

std::optional<SegmentKind> segmentKindFromString(std::string_view name) {
  for (auto k : {SegmentKind::Transit, SegmentKind::Approach, SegmentKind::Grasp, SegmentKind::Transfer,
                 SegmentKind::Release, SegmentKind::Retreat})
    if (name == toString(k)) return k;
  return std::nullopt;
}

std::size_t Plan::waypointCount() const {
  std::size_t n = 0;
  for (const auto& s : segments) n += s.waypoints.size();
  return n;
}

double Plan::duration() const {
  for (auto s = segments.rbegin(); s != segments.rend(); ++s)
    if (!s->waypoints.empty()) return s->waypoints.back().time;
  return 0.0;
}

nlohmann::json toJson(const Plan& plan) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["problem"] = plan.problem;
  j["robot"] = plan.robot;
  j["strategy"] = plan.strategy;
  j["seed"] = plan.seed;
  j["variables"] = plan.variables;
  if (plan.robot_pose) j["robot_pose"] = poseJson(*plan.robot_pose);
  auto& segments = j["segments"] = nlohmann::json::array();
  for (const auto& s : plan.segments) {
    nlohmann::json js = {{"kind", toString(s.kind)}, {"arm", s.arm}};
    auto& held = js["held_by"] = nlohmann::json::array();
    for (const auto& h : s.held_by) held.push_back({{"arm", h.arm}, {"grasp", h.grasp}});
    auto& ws = js["waypoints"] = nlohmann::json::array();
    for (const auto& w : s.waypoints) {
      nlohmann::json jw = {{"time", w.time}, {"q", std::vector<double>(w.q.data(), w.q.data() + w.q.size())}};
      if (w.qd.size() > 0) {
        jw["qd"] = std::vector<double>(w.qd.data(), w.qd.data() + w.qd.size());
        jw["qdd"] = std::vector<double>(w.qdd.data(), w.qdd.data() + w.qdd.size());
      }
      jw["object"] = poseJson(w.object);
      ws.push_back(std::move(jw));
    }
    segments.push_back(std::move(js));
  }
  if (!plan.grasps.empty()) {
    auto& gs = j["grasps"] = nlohmann::json::array();
    for (const auto& g : plan.grasps)
      gs.push_back({{"name", g.name}, {"pose", poseJson(g.object_T_tool)}, {"finger_closed", g.finger_closed}});
  }
  const auto& st = plan.stats;
  j["stats"] = {{"total_time_s", st.total_time_s},
                {"object_planning_time_s", st.object_planning_time_s},
                {"following_time_s", st.following_time_s},
                {"arm_planning_time_s", st.arm_planning_time_s},
                {"validation_time_s", st.validation_time_s},
                {"grasps", st.grasps},
                {"grasp_switches", st.grasp_switches},
                {"put_downs", st.put_downs},
                {"backtracks", st.backtracks},
                {"arm_planner_calls", st.arm_planner_calls},
                {"ik_calls", st.ik_calls},
                {"follow_calls", st.follow_calls},
                {"threads", st.threads},
                {"object_paths", st.object_paths},
                {"stopping_segments", st.stopping_segments},
                {"grasp_sequence", st.grasp_sequence},
                {"duration_s", plan.duration()}};
  if (!st.placement.empty()) j["stats"]["placement"] = st.placement;
  return j;
}

namespace {
Plan readPlan(const nlohmann::json& j, const std::string& source);
}  // namespace

Plan planFromJson(const nlohmann::json& j, const std::string& source) {
  try {
    return readPlan(j, source);
  } catch (const nlohmann::json::exception& e) {  // a value of an unexpected type the checks missed
    bad(source, "", std::string("unexpected JSON: ") + e.what());
  }
}

namespace {
Plan readPlan(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) bad(source, "top level", "not a JSON object");
  if (member(j, "format", source, "") != kFormat) bad(source, "format", std::string("expected '") + kFormat + "'");
  if (!member(j, "version", source, "").is_number_integer() || j.at("version").get<int>() != kVersion)
    bad(source, "version", "expected " + std::to_string(kVersion));
  Plan plan;
  auto text = [&](const nlohmann::json& o, const char* key, const std::string& where) {
    const auto& v = member(o, key, source, where);
    if (!v.is_string()) bad(source, where + key, "expected a string");
    return v.get<std::string>();
  };
  plan.problem = text(j, "problem", "");
  plan.robot = text(j, "robot", "");
  if (j.contains("strategy") && j.at("strategy").is_string()) plan.strategy = j.at("strategy").get<std::string>();
  if (j.contains("seed") && j.at("seed").is_number_unsigned()) plan.seed = j.at("seed").get<std::uint32_t>();
  const auto& vars = member(j, "variables", source, "");
  if (!vars.is_array() || vars.empty()) bad(source, "variables", "expected a list of variable names");
  for (const auto& v : vars) {
    if (!v.is_string()) bad(source, "variables", "expected names");
    plan.variables.push_back(v.get<std::string>());
  }
  if (j.contains("robot_pose")) plan.robot_pose = poseFrom(j.at("robot_pose"), source, "robot_pose");
  const auto& segs = member(j, "segments", source, "");
  if (!segs.is_array()) bad(source, "segments", "expected a list");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const std::string where = "segments[" + std::to_string(i) + "].";
    const auto& js = segs[i];
    Segment s;
    const std::string kind = text(js, "kind", where);
    const auto k = segmentKindFromString(kind);
    if (!k) bad(source, where + "kind", "unknown kind '" + kind + "'");
    s.kind = *k;
    s.arm = text(js, "arm", where);
    const auto& held = member(js, "held_by", source, where);
    if (!held.is_array()) bad(source, where + "held_by", "expected a list");
    for (std::size_t h = 0; h < held.size(); ++h) {
      const std::string hw = where + "held_by[" + std::to_string(h) + "].";
      s.held_by.push_back({text(held[h], "arm", hw), text(held[h], "grasp", hw)});
    }
    const auto& ws = member(js, "waypoints", source, where);
    if (!ws.is_array() || ws.empty()) bad(source, where + "waypoints", "expected a non-empty list");
    for (std::size_t w = 0; w < ws.size(); ++w) {
      const std::string ww = where + "waypoints[" + std::to_string(w) + "].";
      Waypoint wp;
      const auto& t = member(ws[w], "time", source, ww);
      if (!t.is_number() || !std::isfinite(t.get<double>())) bad(source, ww + "time", "expected a number");
      wp.time = t.get<double>();
      const auto q = numbers(member(ws[w], "q", source, ww), plan.variables.size(), source, ww + "q");
      wp.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
      if (ws[w].contains("qd") != ws[w].contains("qdd"))
        bad(source, ww + (ws[w].contains("qd") ? "qdd" : "qd"), "missing: qd and qdd come together");
      if (ws[w].contains("qd")) {
        const auto qd = numbers(ws[w].at("qd"), plan.variables.size(), source, ww + "qd");
        const auto qdd = numbers(ws[w].at("qdd"), plan.variables.size(), source, ww + "qdd");
        wp.qd = Eigen::Map<const Eigen::VectorXd>(qd.data(), static_cast<Eigen::Index>(qd.size()));
        wp.qdd = Eigen::Map<const Eigen::VectorXd>(qdd.data(), static_cast<Eigen::Index>(qdd.size()));
      }
      wp.object = poseFrom(member(ws[w], "object", source, ww), source, ww + "object");
      s.waypoints.push_back(std::move(wp));
    }
    plan.segments.push_back(std::move(s));
  }
  if (j.contains("grasps")) {
    const auto& gs = j.at("grasps");
    if (!gs.is_array()) bad(source, "grasps", "expected a list");
    for (std::size_t i = 0; i < gs.size(); ++i) {
      const std::string where = "grasps[" + std::to_string(i) + "].";
      PlanGrasp g;
      g.name = text(gs[i], "name", where);
      g.object_T_tool = poseFrom(member(gs[i], "pose", source, where), source, where + "pose");
      const auto& closed = member(gs[i], "finger_closed", source, where);
      if (!closed.is_number() || !std::isfinite(closed.get<double>()))
        bad(source, where + "finger_closed", "expected a number");
      g.finger_closed = closed.get<double>();
      plan.grasps.push_back(std::move(g));
    }
  }
  if (j.contains("stats") && j.at("stats").is_object()) {
    const auto& st = j.at("stats");
    auto num = [&](const char* key, double& out) {
      if (st.contains(key) && st.at(key).is_number()) out = st.at(key).get<double>();
    };
    auto count = [&](const char* key, std::size_t& out) {
      if (st.contains(key) && st.at(key).is_number_unsigned()) out = st.at(key).get<std::size_t>();
    };
    num("total_time_s", plan.stats.total_time_s);
    num("object_planning_time_s", plan.stats.object_planning_time_s);
    num("following_time_s", plan.stats.following_time_s);
    num("arm_planning_time_s", plan.stats.arm_planning_time_s);
    num("validation_time_s", plan.stats.validation_time_s);
    count("grasps", plan.stats.grasps);
    count("grasp_switches", plan.stats.grasp_switches);
    count("put_downs", plan.stats.put_downs);
    count("backtracks", plan.stats.backtracks);
    count("arm_planner_calls", plan.stats.arm_planner_calls);
    count("ik_calls", plan.stats.ik_calls);
    count("follow_calls", plan.stats.follow_calls);
    count("threads", plan.stats.threads);
    count("object_paths", plan.stats.object_paths);
    count("stopping_segments", plan.stats.stopping_segments);
    if (st.contains("grasp_sequence") && st.at("grasp_sequence").is_array())
      for (const auto& g : st.at("grasp_sequence"))
        if (g.is_string()) plan.stats.grasp_sequence.push_back(g.get<std::string>());
    if (st.contains("placement") && st.at("placement").is_string())
      plan.stats.placement = st.at("placement").get<std::string>();
  }
  return plan;
}
}  // namespace

void savePlan(const Plan& plan, const std::filesystem::path& file) {
  util::writeFileAtomically(file, toJson(plan).dump(1) + "\n");
}

Plan loadPlan(const std::filesystem::path& file) {
  scene::requireInputFile(file);
  std::ifstream in(file);
  if (!in) throw scene::SceneError(file, 0, "", "cannot read the plan file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers too large for a double
    throw scene::SceneError(file, 0, "", std::string("not JSON (") + e.what() + ")");
  }
  return planFromJson(j, file.string());
}

void retime(Plan& plan, const std::vector<double>& max_velocity, double velocity_scale, double min_step) {
  double t = 0.0;
  const Eigen::VectorXd* previous = nullptr;
  for (auto& s : plan.segments) {
    for (auto& w : s.waypoints) {
      if (previous != nullptr) {
        double step = 0.0;
        for (Eigen::Index i = 0; i < w.q.size(); ++i)
          step = std::max(
              step, std::abs(w.q[i] - (*previous)[i]) / (velocity_scale * max_velocity[static_cast<std::size_t>(i)]));
        // A repeated waypoint (the end of one segment, the start of the next) takes no time.
        t += step > 0.0 ? std::max(step, min_step) : 0.0;
      }
      w.time = t;
      previous = &w.q;
    }
  }
}

nlohmann::json jointTrajectory(const Plan& plan, const std::vector<std::string>& joints) {
  std::vector<std::size_t> index;
  for (const auto& name : joints) {
    const auto it = std::find(plan.variables.begin(), plan.variables.end(), name);
    if (it == plan.variables.end())
      throw std::invalid_argument("jointTrajectory: the plan has no variable '" + name + "'");
    index.push_back(static_cast<std::size_t>(it - plan.variables.begin()));
  }
  nlohmann::json j;
  j["header"] = {{"frame_id", "base_link"}, {"stamp", {{"sec", 0}, {"nanosec", 0}}}};
  j["joint_names"] = joints;
  auto& points = j["points"] = nlohmann::json::array();
  std::vector<const Waypoint*> all;
  for (const auto& s : plan.segments)
    for (const auto& w : s.waypoints) all.push_back(&w);
  const bool timed =
      !all.empty() && std::all_of(all.begin(), all.end(), [](const Waypoint* w) { return w->qd.size() > 0; });
  // Strictly increasing times: a waypoint repeated at one time (where two segments meet) is
  // written once, unless its acceleration differs (a segment leaving rest accelerates at
  // once): then the one it leaves from follows 1 us later, so that each piece between points
  // is the quintic the plan executes.
  constexpr double kSplit = 1e-6;
  std::vector<const Waypoint*> ws;
  std::vector<double> times;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const Waypoint* w = all[k];
    if (ws.empty() || w->time > times.back()) {
      ws.push_back(w);
      times.push_back(w->time);
      continue;
    }
    const bool leaves_differently = timed && !w->qdd.isApprox(ws.back()->qdd, 1e-12);
    const bool room = k + 1 == all.size() || all[k + 1]->time > times.back() + 2 * kSplit;
    if (leaves_differently && room) {
      ws.push_back(w);
      times.push_back(times.back() + kSplit);
    }
  }
  for (std::size_t k = 0; k < ws.size(); ++k) {
    std::vector<double> pos, vel, acc;
    for (std::size_t i : index) {
      const auto e = static_cast<Eigen::Index>(i);
      pos.push_back(ws[k]->q[e]);
      if (timed) {
        vel.push_back(ws[k]->qd[e]);
        acc.push_back(ws[k]->qdd[e]);
        continue;
      }
      // Untimed plans stop at each waypoint (their times are rest-to-rest moves).
      vel.push_back(0.0);
      acc.push_back(0.0);
    }
    const double t = times[k];
    auto sec = static_cast<std::int64_t>(std::floor(t));
    auto nsec = static_cast<std::int64_t>(std::llround((t - static_cast<double>(sec)) * 1e9));
    if (nsec >= 1000000000) sec += 1, nsec -= 1000000000;
    nlohmann::json point = {{"positions", pos}, {"velocities", vel}, {"accelerations", acc}};
    point["time_from_start"] = {{"sec", sec}, {"nanosec", nsec}};
    points.push_back(std::move(point));
  }
  return j;
}

}  // namespace tangle::plan
