#include "tangle/object_planning/Roadmap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "tangle/scene/SceneError.h"
#include "tangle/util/AtomicFile.h"

namespace tangle::object_planning {

Roadmap::Roadmap(RoadmapProvenance provenance) : provenance_(std::move(provenance)) {}

const char* toString(VertexSource source) {
  switch (source) {
    case VertexSource::Person:
      return "person";
    case VertexSource::Grow:
      return "grow";
    case VertexSource::Builder:
      return "builder";
    case VertexSource::Detour:
      return "detour";
    case VertexSource::Unrecorded:
      break;
  }
  return "unrecorded";
}

std::size_t Roadmap::addVertex(const geometry::Pose& pose, std::string label, VertexSource source) {
  vertices_.push_back({pose, std::move(label), source, {}, geometry::Pose::Identity()});
  adjacency_.emplace_back();
  parent_.push_back(vertices_.size() - 1);
  return vertices_.size() - 1;
}

void Roadmap::attach(std::size_t v, std::string frame, const geometry::Pose& local) {
  vertices_.at(v).frame = std::move(frame);
  vertices_[v].local = vertices_[v].frame.empty() ? geometry::Pose::Identity() : local;
}

void Roadmap::moveVertex(std::size_t v, const geometry::Pose& pose) {
  vertices_.at(v).pose = pose;
  for (const auto& [n, e] : adjacency_[v]) edges_[e].length = distance(pose, vertices_[n].pose);
}

bool Roadmap::addEdge(std::size_t a, std::size_t b, double length) {
  if (a == b || a >= vertices_.size() || b >= vertices_.size()) return false;
  for (const auto& [n, e] : adjacency_[a])
    if (n == b) return false;
  edges_.push_back({a, b, length});
  adjacency_[a].emplace_back(b, edges_.size() - 1);
  adjacency_[b].emplace_back(a, edges_.size() - 1);
  join(a, b);
  return true;
}

std::size_t Roadmap::removeEdgesIf(const std::function<bool(const RoadmapEdge&)>& drop) {
  std::vector<RoadmapEdge> kept;
  for (const auto& e : edges_)
    if (!drop(e)) kept.push_back(e);
  const std::size_t removed = edges_.size() - kept.size();
  edges_ = std::move(kept);
  recomputeComponents();
  return removed;
}

std::size_t Roadmap::removeVerticesIf(const std::function<bool(std::size_t)>& drop) {
  std::vector<std::size_t> remap(vertices_.size(), SIZE_MAX);
  std::vector<RoadmapVertex> kept;
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    if (drop(v)) continue;
    remap[v] = kept.size();
    kept.push_back(vertices_[v]);
  }
  const std::size_t removed = vertices_.size() - kept.size();
  std::vector<RoadmapEdge> edges;
  for (const auto& e : edges_)
    if (remap[e.a] != SIZE_MAX && remap[e.b] != SIZE_MAX) edges.push_back({remap[e.a], remap[e.b], e.length});
  vertices_ = std::move(kept);
  edges_ = std::move(edges);
  recomputeComponents();
  return removed;
}

double Roadmap::distance(const geometry::Pose& a, const geometry::Pose& b) const {
  return geometry::maxPointDisplacement(a, b, provenance_.object_radius);
}

std::vector<std::size_t> Roadmap::within(const geometry::Pose& pose, double radius, std::size_t limit) const {
  // A linear scan: the roadmap is small (the paper's had 167 vertices) and this is exact.
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    const double d = distance(pose, vertices_[v].pose);
    if (d <= radius) near.emplace_back(d, v);
  }
  std::sort(near.begin(), near.end());
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < near.size() && i < limit; ++i) out.push_back(near[i].second);
  return out;
}

std::size_t Roadmap::find(std::size_t v) const {
  while (parent_[v] != v) v = parent_[v];  // reads only: a const roadmap is safe to share between threads
  return v;
}

void Roadmap::join(std::size_t a, std::size_t b) {
  auto root = [&](std::size_t v) {  // with path halving: the trees stay shallow for find()
    while (parent_[v] != v) {
      parent_[v] = parent_[parent_[v]];
      v = parent_[v];
    }
    return v;
  };
  const std::size_t ra = root(a), rb = root(b);
  if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
}

std::size_t Roadmap::component(std::size_t v) const { return find(v); }

std::vector<std::size_t> Roadmap::componentSizes() const {
  std::map<std::size_t, std::size_t> sizes;
  for (std::size_t v = 0; v < vertices_.size(); ++v) ++sizes[find(v)];
  std::vector<std::size_t> out;
  for (const auto& [root, n] : sizes) out.push_back(n);
  std::sort(out.rbegin(), out.rend());
  return out;
}

void Roadmap::recomputeComponents() {
  adjacency_.assign(vertices_.size(), {});
  parent_.resize(vertices_.size());
  for (std::size_t v = 0; v < vertices_.size(); ++v) parent_[v] = v;
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const auto& e = edges_[i];
    adjacency_[e.a].emplace_back(e.b, i);
    adjacency_[e.b].emplace_back(e.a, i);
    join(e.a, e.b);
  }
  for (std::size_t v = 0; v < vertices_.size(); ++v) parent_[v] = find(v);  // flat: one step for find()
}

void saveRoadmap(const Roadmap& roadmap, const std::filesystem::path& file) {
  nlohmann::json j;
  j["format"] = "tangle-roadmap";
  j["version"] = kRoadmapFormatVersion;
  const auto& p = roadmap.provenance();
  j["fingerprint"] = p.fingerprint;
  if (!p.object.empty()) j["object_fingerprint"] = p.object;
  j["frame"] = p.frame;
  j["resolution"] = p.resolution;
  j["object_radius"] = p.object_radius;
  j["pose_format"] = "x y z qw qx qy qz, in the frame";
  auto poseJson = [](const geometry::Pose& pose) {
    const Eigen::Quaterniond q = geometry::orientationOf(pose);
    const auto& t = pose.translation();
    return nlohmann::json{t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()};
  };
  auto& fx = j["fixtures"] = nlohmann::json::array();
  for (const auto& f : p.fixtures) fx.push_back({{"name", f.name}, {"pose", poseJson(f.pose)}});
  auto& vs = j["vertices"] = nlohmann::json::array();
  for (const auto& v : roadmap.vertices()) {
    const Eigen::Quaterniond q = geometry::orientationOf(v.pose);
    const auto& t = v.pose.translation();
    nlohmann::json jv = {{"pose", {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}}};
    if (!v.label.empty()) jv["label"] = v.label;
    if (v.source != VertexSource::Unrecorded) jv["source"] = toString(v.source);
    if (!v.frame.empty()) {
      jv["frame"] = v.frame;
      jv["local"] = poseJson(v.local);
    }
    vs.push_back(std::move(jv));
  }
  auto& es = j["edges"] = nlohmann::json::array();
  for (const auto& e : roadmap.edges()) es.push_back({e.a, e.b, e.length});
  const auto sizes = roadmap.componentSizes();
  j["components"] = sizes;  // for people; recomputed on load

  const std::string text = j.dump(1);
  util::writeFileAtomically(file, text);
}

namespace {

[[noreturn]] void bad(const std::filesystem::path& file, const std::string& field, const std::string& why) {
  throw scene::SceneError(file, 0, field, why);
}

double finite(const nlohmann::json& v, const std::filesystem::path& file, const std::string& field) {
  if (!v.is_number()) bad(file, field, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) bad(file, field, "expected a finite number");
  return d;
}

geometry::Pose readPose(const nlohmann::json& pose, const std::filesystem::path& file, const std::string& field) {
  double x[7];
  for (int k = 0; k < 7; ++k) x[k] = finite(pose[static_cast<std::size_t>(k)], file, field);
  const double n = std::sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]);
  if (std::abs(n - 1.0) > 1e-6) bad(file, field, "quaternion must have norm 1");
  return geometry::poseFromXyzWxyz({x[0], x[1], x[2]}, {x[3], x[4], x[5], x[6]});
}

}  // namespace

namespace {
Roadmap readRoadmap(const std::filesystem::path& file);
}  // namespace

Roadmap loadRoadmap(const std::filesystem::path& file) {
  try {
    return readRoadmap(file);
  } catch (const nlohmann::json::exception& e) {  // a value of an unexpected type the checks missed
    bad(file, "", std::string("unexpected JSON: ") + e.what());
  }
}

namespace {
Roadmap readRoadmap(const std::filesystem::path& file) {
  scene::requireInputFile(file);
  std::ifstream in(file);
  if (!in) throw scene::SceneError(file, 0, "", "file not found");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers too large for a double
    bad(file, "", std::string("not valid JSON (truncated or corrupted?): ") + e.what());
  }
  if (!j.is_object() || j.value("format", "") != "tangle-roadmap") bad(file, "format", "expected 'tangle-roadmap'");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != kRoadmapFormatVersion)
    bad(file, "version", "this build reads version " + std::to_string(kRoadmapFormatVersion));
  RoadmapProvenance p;
  if (!j.contains("fingerprint") || !j["fingerprint"].is_string()) bad(file, "fingerprint", "missing");
  p.fingerprint = j["fingerprint"].get<std::string>();
  if (j.contains("object_fingerprint")) {
    if (!j["object_fingerprint"].is_string()) bad(file, "object_fingerprint", "expected a string");
    p.object = j["object_fingerprint"].get<std::string>();
  }
  p.frame = j.value("frame", "");
  if (!j.contains("fixtures") || !j["fixtures"].is_array()) bad(file, "fixtures", "expected a list");
  for (std::size_t i = 0; i < j["fixtures"].size(); ++i) {
    const auto& f = j["fixtures"][i];
    const std::string field = "fixtures[" + std::to_string(i) + "]";
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("pose") ||
        !f["pose"].is_array() || f["pose"].size() != 7)
      bad(file, field, "expected {name, pose: [x y z qw qx qy qz]}");
    double x[7];
    for (int k = 0; k < 7; ++k) x[k] = finite(f["pose"][static_cast<std::size_t>(k)], file, field + ".pose");
    p.fixtures.push_back(
        {f["name"].get<std::string>(), geometry::poseFromXyzWxyz({x[0], x[1], x[2]}, {x[3], x[4], x[5], x[6]})});
  }
  p.resolution = finite(j.value("resolution", nlohmann::json()), file, "resolution");
  p.object_radius = finite(j.value("object_radius", nlohmann::json()), file, "object_radius");
  if (!(p.resolution > 0) || !(p.object_radius > 0))
    bad(file, "resolution", "resolution and object_radius must be positive");
  Roadmap roadmap(p);
  if (!j.contains("vertices") || !j["vertices"].is_array()) bad(file, "vertices", "expected a list");
  const auto& vs = j["vertices"];
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const std::string field = "vertices[" + std::to_string(i) + "]";
    const auto& v = vs[i];
    if (!v.is_object() || !v.contains("pose") || !v["pose"].is_array() || v["pose"].size() != 7)
      bad(file, field + ".pose", "expected 7 numbers (x y z qw qx qy qz)");
    VertexSource source = VertexSource::Unrecorded;
    if (v.contains("source")) {
      const std::string word = v["source"].is_string() ? v["source"].get<std::string>() : "";
      for (auto s : {VertexSource::Person, VertexSource::Grow, VertexSource::Builder, VertexSource::Detour})
        if (word == toString(s)) source = s;
      if (source == VertexSource::Unrecorded) bad(file, field + ".source", "expected person, grow, builder or detour");
    }
    const std::size_t added =
        roadmap.addVertex(readPose(v["pose"], file, field + ".pose"),
                          v.contains("label") && v["label"].is_string() ? v["label"].get<std::string>() : "", source);
    if (v.contains("frame")) {
      if (!v["frame"].is_string() || v["frame"].get<std::string>().empty())
        bad(file, field + ".frame", "expected an obstacle's name");
      if (!v.contains("local") || !v["local"].is_array() || v["local"].size() != 7)
        bad(file, field + ".local", "a vertex with a frame needs its pose there: 7 numbers (x y z qw qx qy qz)");
      roadmap.attach(added, v["frame"].get<std::string>(), readPose(v["local"], file, field + ".local"));
    }
  }
  if (!j.contains("edges") || !j["edges"].is_array()) bad(file, "edges", "expected a list");
  const auto& es = j["edges"];
  for (std::size_t i = 0; i < es.size(); ++i) {
    const std::string field = "edges[" + std::to_string(i) + "]";
    const auto& e = es[i];
    if (!e.is_array() || e.size() != 3 || !e[0].is_number_unsigned() || !e[1].is_number_unsigned())
      bad(file, field, "expected [a, b, length]");
    const auto a = e[0].get<std::size_t>(), b = e[1].get<std::size_t>();
    if (a >= vs.size() || b >= vs.size() || a == b) bad(file, field, "refers to a vertex that does not exist");
    const double length = finite(e[2], file, field);
    if (length < 0) bad(file, field, "negative length");
    roadmap.addEdge(a, b, length);
  }
  roadmap.recomputeComponents();  // never trust stored components (OMPL issue 1112)
  return roadmap;
}
}  // namespace

}  // namespace tangle::object_planning
