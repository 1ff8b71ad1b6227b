#include "tangle/viewer/ViewerData.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tangle/manipulation/PutDown.h"
#include "tangle/util/AtomicFile.h"
#include "tangle/util/DataPaths.h"

namespace tangle::viewer {

namespace {

// Sub-0.1 mm digits only make the files longer.
double rounded(double x, double unit = 1e-5) { return std::round(x / unit) * unit; }

void appendPose(nlohmann::json& out, const geometry::Pose& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  for (double v : {pose.translation().x(), pose.translation().y(), pose.translation().z(), q.w(), q.x(), q.y(), q.z()})
    out.push_back(rounded(v));
}

nlohmann::json meshJson(const geometry::TriangleMesh& mesh) {
  nlohmann::json positions = nlohmann::json::array(), indices = nlohmann::json::array();
  for (const auto& v : mesh.vertices)
    for (int i = 0; i < 3; ++i) positions.push_back(rounded(v[i], 1e-6));
  for (const auto& t : mesh.triangles)
    for (auto i : t) indices.push_back(i);
  return {{"type", "mesh"}, {"positions", std::move(positions)}, {"indices", std::move(indices)}};
}

std::string readFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw std::runtime_error("the viewer is not built (no " + file.string() +
                             "): run scripts/setup.sh, which builds web/");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Text placed inside <script>: a "</script" in it would end the element early.
std::string scriptSafe(std::string text) {
  for (std::size_t p = text.find("</"); p != std::string::npos; p = text.find("</", p + 3)) text.replace(p, 2, "<\\/");
  return text;
}

}  // namespace

nlohmann::json poseJson(const geometry::Pose& pose) {
  nlohmann::json out = nlohmann::json::array();
  appendPose(out, pose);
  return out;
}

geometry::Pose poseFromJson(const nlohmann::json& json, const std::string& field) {
  if (!json.is_array() || json.size() != 7)
    throw std::invalid_argument(field + ": expected a pose [x, y, z, qw, qx, qy, qz] (7 numbers)");
  std::array<double, 7> v{};
  for (std::size_t i = 0; i < 7; ++i) {
    if (!json[i].is_number()) throw std::invalid_argument(field + "[" + std::to_string(i) + "]: expected a number");
    v[i] = json[i].get<double>();
    if (!std::isfinite(v[i])) throw std::invalid_argument(field + "[" + std::to_string(i) + "]: not a finite number");
  }
  const double norm = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]);
  if (std::abs(norm - 1.0) > 1e-3)
    throw std::invalid_argument(field + ": the quaternion's length is " + std::to_string(norm) + ", not 1");
  return geometry::poseFromXyzWxyz({v[0], v[1], v[2]}, {v[3] / norm, v[4] / norm, v[5] / norm, v[6] / norm});
}

nlohmann::json shapeJson(const collision::Shape& shape) {
  return std::visit(
      [](const auto& s) -> nlohmann::json {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, collision::Box>)
          return {{"type", "box"}, {"size", {s.size.x(), s.size.y(), s.size.z()}}};
        else if constexpr (std::is_same_v<T, collision::Sphere>)
          return {{"type", "sphere"}, {"radius", s.radius}};
        else if constexpr (std::is_same_v<T, collision::Cylinder>)
          return {{"type", "cylinder"}, {"radius", s.radius}, {"length", s.length}};
        else if constexpr (std::is_same_v<T, collision::Capsule>)
          return {{"type", "capsule"}, {"radius", s.radius}, {"length", s.length}};
        else
          return meshJson(*s.mesh);
      },
      shape);
}

nlohmann::json sceneJson(const scene::Scene& scene, const robot::RobotModel& model, const Eigen::VectorXd& q) {
  nlohmann::json j;
  j["name"] = scene.name;
  j["reference_frame"] = poseJson(scene.referencePose());
  auto& obstacles = j["obstacles"] = nlohmann::json::array();
  const auto supports = manipulation::supportFaces(scene);  // where the object may be put down
  for (const auto& o : scene.obstacles) {
    const bool support =
        std::any_of(supports.begin(), supports.end(), [&](const geometry::SupportFace& f) { return f.name == o.name; });
    obstacles.push_back({{"name", o.name},
                         {"shape", shapeJson(o.shape.shape)},
                         {"pose", poseJson(o.pose)},
                         {"fixture", o.fixture},
                         {"support", support}});
  }
  j["object"] = {{"name", scene.object.name}, {"shape", shapeJson(scene.object.shape.shape)}};
  auto& poses = j["poses"] = nlohmann::json::object();
  for (const auto& [name, p] : scene.poses) poses[name] = poseJson(scene.worldPose(name));
  robot::RobotData data;
  robot::forwardKinematics(model, q, data);
  nlohmann::json links = nlohmann::json::array();
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const auto& link = model.links()[l];
    if (link.collision.empty()) continue;
    nlohmann::json shapes = nlohmann::json::array();
    for (const auto& e : link.collision)
      shapes.push_back({{"shape", shapeJson(e.shape)}, {"origin", poseJson(e.origin)}});
    links.push_back({{"name", link.name}, {"shapes", std::move(shapes)}, {"pose", poseJson(data.link_poses[l])}});
  }
  // The gripping arms and the links each moves: the page colours and labels them.
  nlohmann::json arms = nlohmann::json::array();
  for (const auto& arm : robot::grippingArms(model)) {
    nlohmann::json moved = nlohmann::json::array();
    for (int l : robot::linksMovedBy(model, model.group(arm.group)))
      moved.push_back(model.links()[static_cast<std::size_t>(l)].name);
    arms.push_back({{"name", arm.group}, {"links", std::move(moved)}});
  }
  // The variables (joint sliders on the page): limits (null where continuous) and the shown state.
  nlohmann::json variables = nlohmann::json::array();
  for (std::size_t v = 0; v < model.variables().size(); ++v) {
    const auto& var = model.variables()[v];
    variables.push_back({{"name", var.name},
                         {"lower", std::isfinite(var.lower) ? nlohmann::json(var.lower) : nlohmann::json()},
                         {"upper", std::isfinite(var.upper) ? nlohmann::json(var.upper) : nlohmann::json()},
                         {"value", static_cast<Eigen::Index>(v) < q.size() ? q[static_cast<Eigen::Index>(v)] : 0.0}});
  }
  j["robot"] = {{"name", model.name()},
                {"links", std::move(links)},
                {"arms", std::move(arms)},
                {"variables", std::move(variables)}};
  return j;
}

nlohmann::json roadmapJson(const object_planning::Roadmap& roadmap, const geometry::Pose& frame) {
  // Components numbered by size, largest first, so that colours stay put as the roadmap grows.
  std::map<std::size_t, std::size_t> size_of;
  for (std::size_t v = 0; v < roadmap.vertices().size(); ++v) ++size_of[roadmap.component(v)];
  std::vector<std::pair<std::size_t, std::size_t>> order(size_of.begin(), size_of.end());  // (representative, size)
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::map<std::size_t, std::size_t> number;
  nlohmann::json sizes = nlohmann::json::array();
  for (const auto& [rep, size] : order) {
    number[rep] = number.size();
    sizes.push_back(size);
  }
  nlohmann::json vertices = nlohmann::json::array(), component = nlohmann::json::array(),
                 labels = nlohmann::json::array();
  for (std::size_t v = 0; v < roadmap.vertices().size(); ++v) {
    vertices.push_back(poseJson(frame * roadmap.vertices()[v].pose));
    component.push_back(number[roadmap.component(v)]);
    labels.push_back(roadmap.vertices()[v].label);
  }
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& e : roadmap.edges()) edges.push_back({e.a, e.b});
  return {{"vertices", std::move(vertices)},
          {"labels", std::move(labels)},
          {"edges", std::move(edges)},
          {"component", std::move(component)},
          {"component_sizes", std::move(sizes)}};
}

nlohmann::json playbackJson(const plan::Plan& plan, const robot::RobotModel& given, double dt) {
  if (!(dt > 0)) throw std::invalid_argument("playback: the frame step must be positive");
  // The robot where the plan says it stands.
  const auto placed = plan.robot_pose ? given.placedAt(*plan.robot_pose) : nullptr;
  const robot::RobotModel& model = placed ? *placed : given;
  // The plan's variables in the model's order.
  std::vector<int> index;
  for (const auto& name : plan.variables) {
    try {
      index.push_back(model.variableIndex(name));
    } catch (const std::out_of_range&) {
      throw std::invalid_argument("the plan (for robot " + plan.robot + ") names variable " + name + ", which robot " +
                                  model.name() + " lacks");
    }
  }
  struct Flat {
    const plan::Waypoint* w;
    const plan::Segment* s;
  };
  std::vector<Flat> flat;
  for (const auto& s : plan.segments)
    for (const auto& w : s.waypoints) flat.push_back({&w, &s});
  std::vector<std::size_t> shaped;  // links with shapes
  nlohmann::json link_names = nlohmann::json::array();
  for (std::size_t l = 0; l < model.links().size(); ++l)
    if (!model.links()[l].collision.empty()) {
      shaped.push_back(l);
      link_names.push_back(model.links()[l].name);
    }
  nlohmann::json arms = nlohmann::json::array();
  auto holderOf = [&](const plan::Segment& s) -> int {
    if (s.held_by.empty()) return -1;
    for (std::size_t a = 0; a < arms.size(); ++a)
      if (arms[a] == s.held_by.front().arm) return static_cast<int>(a);
    arms.push_back(s.held_by.front().arm);
    return static_cast<int>(arms.size()) - 1;
  };
  nlohmann::json times = nlohmann::json::array(), links = nlohmann::json::array(), object = nlohmann::json::array(),
                 holder = nlohmann::json::array();
  const double duration = plan.duration();
  robot::RobotData data;
  Eigen::VectorXd q = model.neutral();
  std::size_t k = 0;
  // The frame count comes from the plan's times, which come from a file: bounded before use.
  if (!std::isfinite(duration) || duration < 0)
    throw std::invalid_argument("the plan's last time is " + std::to_string(duration) +
                                " s: not a finite, non-negative time");
  if (!(dt > 0) || !std::isfinite(dt))
    throw std::invalid_argument("playback step must be positive, got " + std::to_string(dt));
  // A long plan plays in coarser steps rather than in an answer of unbounded size.
  dt = std::max(dt, duration / static_cast<double>(kMaxPlaybackFrames - 1));
  const auto frames = flat.empty() ? 0 : static_cast<std::size_t>(std::ceil(duration / dt)) + 1;
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = std::min(duration, static_cast<double>(f) * dt);
    while (k + 1 < flat.size() && flat[k + 1].w->time <= t) ++k;
    const auto& a = *flat[k].w;
    const auto& b = *flat[std::min(k + 1, flat.size() - 1)].w;
    const double u = b.time > a.time ? std::clamp((t - a.time) / (b.time - a.time), 0.0, 1.0) : 0.0;
    if (a.q.size() != static_cast<Eigen::Index>(index.size()) || b.q.size() != a.q.size())
      throw std::invalid_argument("plan waypoint at t = " + std::to_string(a.time) + " has " +
                                  std::to_string(a.q.size()) + " values for " + std::to_string(index.size()) +
                                  " variables");
    for (std::size_t i = 0; i < index.size(); ++i)
      q[index[i]] = a.q[static_cast<Eigen::Index>(i)] * (1 - u) + b.q[static_cast<Eigen::Index>(i)] * u;
    robot::forwardKinematics(model, q, data);
    nlohmann::json poses = nlohmann::json::array();
    for (auto l : shaped) appendPose(poses, data.link_poses[l]);
    times.push_back(rounded(t, 1e-4));
    links.push_back(std::move(poses));
    object.push_back(poseJson(geometry::interpolate(a.object, b.object, u)));
    // The segment that b starts is the one this stretch belongs to (a ends the previous one).
    holder.push_back(holderOf(u > 0 ? *flat[std::min(k + 1, flat.size() - 1)].s : *flat[k].s));
  }
  nlohmann::json events = nlohmann::json::array(), path = nlohmann::json::array(), segments = nlohmann::json::array();
  const plan::Segment* held = nullptr;  // the last segment in which somebody held the object
  for (const auto& s : plan.segments) {
    if (s.waypoints.empty()) continue;
    nlohmann::json holders = nlohmann::json::array();
    for (const auto& h : s.held_by) holders.push_back(h.arm);
    segments.push_back({{"start", rounded(s.waypoints.front().time, 1e-4)},
                        {"end", rounded(s.waypoints.back().time, 1e-4)},
                        {"kind", plan::toString(s.kind)},
                        {"arm", s.arm},
                        {"held_by", std::move(holders)}});
    // A release is an event where its arm held the object just before (a handover's old hand,
    // a put-down); the grippers opening at the start, with nothing in them, are not.
    const bool released =
        s.kind == plan::SegmentKind::Release && held != nullptr &&
        std::any_of(held->held_by.begin(), held->held_by.end(), [&](const plan::Hold& h) { return h.arm == s.arm; });
    if (s.kind == plan::SegmentKind::Grasp || released)
      events.push_back({{"time", s.waypoints.front().time}, {"kind", plan::toString(s.kind)}, {"arm", s.arm}});
    if (!s.held_by.empty()) held = &s;
    if (s.kind == plan::SegmentKind::Transfer)
      for (const auto& w : s.waypoints)
        path.push_back({rounded(w.object.translation().x()), rounded(w.object.translation().y()),
                        rounded(w.object.translation().z())});
  }
  const auto& st = plan.stats;
  return {{"problem", plan.problem},
          {"strategy", plan.strategy},
          {"seed", plan.seed},
          {"duration", duration},
          {"dt", dt},
          {"links", std::move(link_names)},
          {"arms", std::move(arms)},
          {"frames",
           {{"time", std::move(times)},
            {"links", std::move(links)},
            {"object", std::move(object)},
            {"holder", std::move(holder)}}},
          {"events", std::move(events)},
          {"segments", std::move(segments)},
          {"path", std::move(path)},
          {"stats",
           {{"total_time_s", st.total_time_s},
            {"grasps", st.grasps},
            {"grasp_switches", st.grasp_switches},
            {"backtracks", st.backtracks}}}};
}

nlohmann::json jointsJson(const plan::Plan& plan) {
  nlohmann::json times = nlohmann::json::array(), values = nlohmann::json::array();
  for (const auto& s : plan.segments)
    for (const auto& w : s.waypoints) {
      times.push_back(rounded(w.time, 1e-4));
      nlohmann::json q = nlohmann::json::array();
      for (Eigen::Index i = 0; i < w.q.size(); ++i) q.push_back(rounded(w.q[i]));
      values.push_back(std::move(q));
    }
  return {{"variables", plan.variables}, {"time", std::move(times)}, {"q", std::move(values)}};
}

std::filesystem::path defaultWebDir() { return util::dataDirectory() / "web/dist"; }

std::string offlineHtml(const nlohmann::json& data, const std::filesystem::path& web_dir) {
  std::string page = readFile(web_dir / "index.html");
  const std::string script = readFile(web_dir / "viewer.js");
  const std::string marker = "<script src=\"viewer.js\"></script>";
  const auto at = page.find(marker);
  if (at == std::string::npos)
    throw std::runtime_error(web_dir.string() + "/index.html does not load viewer.js: rebuild the viewer");
  page.replace(at, marker.size(),
               "<script>window.TANGLE_DATA = " + scriptSafe(data.dump()) + ";</script>\n<script>" + scriptSafe(script) +
                   "</script>");
  return page;
}

void writePlanReport(const std::filesystem::path& file, const plan::Plan& plan, const scene::Problem& problem,
                     const robot::RobotModel& model, const object_planning::Roadmap* roadmap,
                     const std::filesystem::path& web_dir) {
  auto playback = playbackJson(plan, model);  // first: it names a variable the robot lacks
  Eigen::VectorXd q = model.neutral();
  if (!plan.segments.empty() && !plan.segments.front().waypoints.empty())
    for (std::size_t i = 0;
         i < plan.variables.size() && i < static_cast<std::size_t>(plan.segments.front().waypoints.front().q.size());
         ++i)
      q[model.variableIndex(plan.variables[i])] =
          plan.segments.front().waypoints.front().q[static_cast<Eigen::Index>(i)];
  const auto placed = model.placedAt(plan.robot_pose ? *plan.robot_pose : problem.robotPose());
  nlohmann::json data = {{"scene", sceneJson(*problem.scene, *placed, q)},
                         {"playback", std::move(playback)},
                         {"joints", jointsJson(plan)}};
  if (roadmap) data["roadmap"] = roadmapJson(*roadmap, problem.scene->referencePose());
  util::writeFileAtomically(file, offlineHtml(data, web_dir));
}

}  // namespace tangle::viewer
