#include "tangle/manipulation/GraspGeneration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <tuple>

#include "tangle/collision/CollisionWorld.h"
#include "tangle/geometry/MeshSampling.h"
#include "tangle/scene/SceneError.h"

namespace tangle::manipulation {

HandModel::HandModel(const robot::RobotModel& model, const robot::GripperArm& arm) : model_(model), arm_(arm) {
  tool_link_ = model.group(arm.group).tip;
  const auto& v = model.variables().at(static_cast<std::size_t>(arm.finger));
  lower_ = v.lower;
  upper_ = v.upper;
  if (!std::isfinite(lower_) || !std::isfinite(upper_))
    throw std::invalid_argument("hand of '" + arm.group + "': the finger joint '" + v.name + "' has no finite limits");
  if (!(maxOpening() > 0))
    throw std::invalid_argument("hand of '" + arm.group + "': its tool point (the tip of '" + arm.group +
                                "') does not lie between its fingers when they are fully open");
}

std::vector<std::pair<collision::Shape, geometry::Pose>> HandModel::bodies(double finger) const {
  Eigen::VectorXd q = model_.neutral();
  q[arm_.finger] = std::clamp(finger, lower_, upper_);
  robot::RobotData data;
  robot::forwardKinematics(model_, q, data);
  const geometry::Pose tool_inverse = data.link_poses[static_cast<std::size_t>(tool_link_)].inverse(Eigen::Isometry);
  std::vector<std::pair<collision::Shape, geometry::Pose>> out;
  for (const auto& name : arm_.gripper_links) {
    const int l = model_.linkIndex(name);
    for (const auto& element : model_.links()[static_cast<std::size_t>(l)].collision)
      out.emplace_back(element.shape, tool_inverse * data.link_poses[static_cast<std::size_t>(l)] * element.origin);
  }
  return out;
}

double HandModel::opening(double finger) const {
  // The widest thin probe at the tool point, across tool y, that touches no part of the hand.
  auto world = collision::makeFclCollisionWorld();
  std::vector<collision::BodyId> hand;
  std::size_t k = 0;
  for (const auto& [shape, pose] : bodies(finger))
    hand.push_back(world->addBody("hand" + std::to_string(k++), shape, pose));
  auto fits = [&](double width) {
    const auto id = world->addBody("probe" + std::to_string(k++), collision::Box{{0.001, width, 0.001}},
                                   geometry::Pose::Identity());
    bool free = true;
    for (auto b : hand) free = free && !world->collide(id, b);
    world->setEnabled(id, false);
    return free;
  };
  double lo = 0.0, hi = 0.5;
  if (!fits(1e-5)) return 0.0;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

double HandModel::fingerFor(double width) const {
  double lo = lower_, hi = upper_;
  if (opening(lo) >= width) return lo;
  if (opening(hi) <= width) return hi;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    (opening(mid) < width ? lo : hi) = mid;
  }
  return hi;
}

HandDepth::HandDepth(const HandModel& hand, const scene::ManipulatedObject& object, std::uint32_t seed,
                     const HandDepthSettings& settings)
    : hand_(hand), object_(object.shape.shape) {
  const auto mesh = collision::surfaceMesh(object.shape.shape);
  if (!mesh) throw std::invalid_argument("HandDepth: the object '" + object.name + "' has no surface");
  points_ = mesh->vertices;
  const geometry::SurfacePoints surface(*mesh, geometry::Pose::Identity());
  auto count = [](double area, double spacing, std::size_t lo, std::size_t hi) {
    return static_cast<std::size_t>(
        std::clamp(area / (spacing * spacing), static_cast<double>(lo), static_cast<double>(std::max(lo, hi))));
  };
  const auto n = count(surface.area(), settings.object_spacing, settings.min_object_points, settings.max_object_points);
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i < n && !surface.empty(); ++i) points_.push_back(surface.sample(rng).first);
  for (const auto& v : points_) box_.extend(v);
  {
    // Coarser cells for a big object: at most 256 a side and about a million in all.
    const Eigen::Array3d size = box_.sizes().array();
    cell_ = std::max({settings.cell, size.maxCoeff() / 256, std::cbrt(size.prod() / 1e6)});
    cells_ = ((size / cell_).floor() + 1).cast<int>();
    std::vector<std::pair<std::uint32_t, Eigen::Vector3d>> keyed;
    keyed.reserve(points_.size());
    for (const auto& v : points_) keyed.emplace_back(cellOf(v), v);
    std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    cell_start_.assign(static_cast<std::size_t>(cells_.prod()) + 1, 0);
    for (const auto& [c, v] : keyed) ++cell_start_[c + 1];
    for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
    for (std::size_t i = 0; i < keyed.size(); ++i) points_[i] = keyed[i].second;
  }
  {
    const Eigen::Array3d size = box_.sizes().array();
    sd_cell_ = std::max(0.5e-3, std::cbrt(size.prod() / 2e5));
    sd_cells_ = ((size / sd_cell_).floor() + 1).cast<int>();
    centre_distance_.resize(static_cast<std::size_t>(sd_cells_.prod()));
    for (int i = 0; i < sd_cells_.x(); ++i)
      for (int j = 0; j < sd_cells_.y(); ++j)
        for (int k = 0; k < sd_cells_.z(); ++k) {
          const Eigen::Vector3d centre = box_.min() + sd_cell_ * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix();
          centre_distance_[static_cast<std::size_t>((i * sd_cells_.y() + j) * sd_cells_.z() + k)] =
              static_cast<float>(collision::signedDistance(object_, centre));
        }
  }
  for (const auto& [shape, pose] : hand.bodies(hand.highestFinger())) {
    auto& points = body_points_.emplace_back();
    const auto body = collision::surfaceMesh(shape);
    if (!body) continue;
    points = body->vertices;
    const geometry::SurfacePoints body_surface(*body, geometry::Pose::Identity());
    const auto m =
        count(body_surface.area(), settings.hand_spacing, settings.min_hand_points, settings.max_hand_points);
    for (std::size_t i = 0; i < m && !body_surface.empty(); ++i) points.push_back(body_surface.sample(rng).first);
  }
}

bool HandDepth::mayBeInside(const Eigen::Vector3d& x) const {
  if (!box_.contains(x)) return false;
  const Eigen::Array3i i = ((x - box_.min()).array() / sd_cell_).floor().cast<int>().max(0).min(sd_cells_ - 1);
  const double half_diagonal = 0.5 * std::sqrt(3.0) * sd_cell_ + 1e-9;
  return centre_distance_[static_cast<std::size_t>((i.x() * sd_cells_.y() + i.y()) * sd_cells_.z() + i.z())] <
         half_diagonal;
}

Eigen::Array3i HandDepth::indexOf(const Eigen::Array3d& x) const {
  return ((x - box_.min().array()) / cell_).floor().max(-1.0).min(1e6).cast<int>();
}

std::uint32_t HandDepth::cellOf(const Eigen::Vector3d& v) const {
  const Eigen::Array3i i = indexOf(v.array()).max(0).min(cells_ - 1);
  return static_cast<std::uint32_t>((i.x() * cells_.y() + i.y()) * cells_.z() + i.z());
}

double HandDepth::operator()(const geometry::Pose& object_T_tool, double finger) const {
  const auto depths = perBody(object_T_tool, finger);
  return depths.empty() ? 0.0 : *std::max_element(depths.begin(), depths.end());
}

std::pair<double, double> HandDepth::sides(const geometry::Pose& object_T_tool, double finger) const {
  const auto bodies = hand_.bodies(finger);
  const auto depths = perBody(object_T_tool, finger);
  std::pair<double, double> out{0.0, 0.0};
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double y = bodies[b].second.translation().y();
    if (y < -1e-3) out.first = std::max(out.first, depths[b]);
    if (y > 1e-3) out.second = std::max(out.second, depths[b]);
  }
  return out;
}

std::vector<double> HandDepth::perBody(const geometry::Pose& object_T_tool, double finger) const {
  std::vector<double> out;
  std::size_t b = 0;
  for (const auto& [shape, pose] : hand_.bodies(finger)) {
    double deepest = 0.0;
    const geometry::Pose body = object_T_tool * pose;
    const geometry::Pose to_body = body.inverse(Eigen::Isometry);
    const double reach = collision::boundingRadius(shape);
    const Eigen::Array3i lo = indexOf(body.translation().array() - reach).max(0);
    const Eigen::Array3i hi = indexOf(body.translation().array() + reach).min(cells_ - 1);
    for (int i = lo.x(); i <= hi.x(); ++i)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int k = lo.z(); k <= hi.z(); ++k) {
          const auto c = static_cast<std::size_t>((i * cells_.y() + j) * cells_.z() + k);
          for (std::uint32_t n = cell_start_[c]; n < cell_start_[c + 1]; ++n) {
            const Eigen::Vector3d p = to_body * points_[n];
            if (p.squaredNorm() <= reach * reach) deepest = std::max(deepest, -collision::signedDistance(shape, p));
          }
        }
    if (box_.exteriorDistance(body.translation()) <= reach)
      for (const auto& p : body_points_[b]) {
        const Eigen::Vector3d x = body * p;
        if (mayBeInside(x)) deepest = std::max(deepest, -collision::signedDistance(object_, x));
      }
    out.push_back(deepest);
    ++b;
  }
  return out;
}

std::string GraspGenerationReport::summary() const {
  char text[512];
  std::snprintf(
      text, sizeof text,
      "%zu surface pairs, %zu antipodal (%zu too wide for the open hand, %zu too thin), %zu grasp frames tried: "
      "%zu with the open hand in the object, %zu where the pads could not both press on it, %zu with the closed hand "
      "deeper "
      "in it than the limit, %zu like a kept one, %zu kept",
      pairs, antipodal, too_wide, too_thin, candidates, hand_in_object, one_sided, too_deep, similar, kept);
  return std::string(text) + (stopped_at_time_limit ? " (stopped at the time limit)" : "");
}

void checkGraspGenerationSettings(const GraspGenerationSettings& s) {
  auto bad = [](const std::string& field, const std::string& why) {
    throw std::invalid_argument("grasp generation: " + field + " " + why);
  };
  if (s.surface_samples < 1 || s.surface_samples > kMaxGraspSurfaceSamples)
    bad("surface_samples", "must lie in [1, " + std::to_string(kMaxGraspSurfaceSamples) + "]");
  if (s.max_grasps < 1 || s.max_grasps > 10000) bad("max_grasps", "must lie in [1, 10000]");
  if (s.approaches < 1 || s.approaches > 360) bad("approaches", "must lie in [1, 360]");
  if (s.grasps_per_point < 1 || s.grasps_per_point > 360) bad("grasps_per_point", "must lie in [1, 360]");
  const std::pair<const char*, double> lengths[] = {{"friction_coefficient", s.friction_coefficient},
                                                    {"squeeze", s.squeeze},
                                                    {"clearance", s.clearance},
                                                    {"max_depth", s.max_depth},
                                                    {"min_width", s.min_width},
                                                    {"pre_grasp_distance", s.pre_grasp_distance},
                                                    {"min_position_gap", s.min_position_gap},
                                                    {"min_angle_gap", s.min_angle_gap}};
  for (const auto& [name, value] : lengths)
    if (!std::isfinite(value) || value < 0 || value > 10) bad(name, "must be a finite number in [0, 10]");
  if (s.friction_coefficient <= 0) bad("friction_coefficient", "must be positive");
  if (s.max_depth < s.squeeze)
    bad("max_depth", "(" + std::to_string(s.max_depth) + " m) is below the squeeze (" + std::to_string(s.squeeze) +
                         " m) every grasp presses: no grasp could be kept");
  if (!std::isfinite(s.time_limit) || s.time_limit <= 0 || s.time_limit > 86400)
    bad("time_limit", "must lie in (0, 86400] s");
}

namespace {

struct Pair {
  Eigen::Vector3d centre;
  Eigen::Vector3d closing;  // unit, from one contact to the other
  double width;
};

Eigen::Vector3d perpendicular(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d any = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return axis.cross(any).normalized();
}

// The finger value between `shut` (closed the most) and `open` where the hand first presses
// `squeeze` into the object, and how deep it presses there; `shut` if it presses at most a
// tenth more there (depth grows as the fingers close): across a straight part, where `shut`
// is the width less the squeeze, no search.
std::pair<double, double> closeUntil(const HandDepth& depth, const geometry::Pose& tool, double shut, double open,
                                     double squeeze) {
  if (const double d = depth(tool, shut); d <= 1.1 * squeeze) return {shut, d};
  if (const double d = depth(tool, open); d > squeeze) return {open, d};
  double pressing = shut, free = open, deepest = 0.0;
  for (int i = 0; i < 14; ++i) {
    const double mid = 0.5 * (pressing + free);
    const double d = depth(tool, mid);
    if (d > squeeze) {
      pressing = mid;
      deepest = d;
    } else {
      free = mid;
    }
  }
  return {pressing, deepest > 0 ? deepest : depth(tool, pressing)};
}

bool bothPadsPress(const HandDepth& depth, const geometry::Pose& tool, double finger, double squeeze) {
  const auto [minus, plus] = depth.sides(tool, finger);
  return std::min(minus, plus) >= 0.5 * squeeze;
}

// The tool moved along its y (the closing direction) by at most the pair's width so that,
// closed until the hand presses `squeeze`, both pads press alike; nothing if no such place.
std::optional<std::pair<geometry::Pose, double>> centreOn(const HandDepth& depth, const HandModel& hand,
                                                          const geometry::Pose& tool, double open, double squeeze,
                                                          double width) {
  auto at = [&](double s) {
    geometry::Pose moved = tool;
    moved.translation() += s * tool.linear().col(1);
    const double finger = closeUntil(depth, moved, hand.lowestFinger(), open, squeeze).first;
    const auto [minus, plus] = depth.sides(moved, finger);
    return std::make_tuple(moved, finger, plus - minus);
  };
  // Moving the tool along +y takes its +y pad away from the object: the balance falls.
  double lo = -width, hi = width;
  if (std::get<2>(at(lo)) < 0 || std::get<2>(at(hi)) > 0) return std::nullopt;
  for (int i = 0; i < 16; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::get<2>(at(mid)) > 0 ? lo : hi) = mid;
  }
  const auto [moved, finger, balance] = at(0.5 * (lo + hi));
  if (!bothPadsPress(depth, moved, finger, squeeze)) return std::nullopt;
  return std::make_pair(moved, finger);
}

// Antipodal pairs: a ray from a surface point into the object, to where it leaves; both
// normals within the friction cone of the line between them, and a width the hand can close on.
std::vector<Pair> antipodalPairs(const geometry::TriangleMesh& mesh, const geometry::SurfacePoints& surface,
                                 const HandModel& hand, const GraspGenerationSettings& settings, std::mt19937& rng,
                                 std::chrono::steady_clock::time_point deadline, GraspGenerationReport& report) {
  const double max_opening = hand.maxOpening();
  const double min_opening = hand.opening(hand.lowestFinger());
  const double cone = std::cos(std::atan(settings.friction_coefficient));
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < settings.surface_samples && !surface.empty(); ++i) {
    // Each sample's ray crosses every triangle: many samples on a big mesh take a while.
    if (i % 256 == 255 && std::chrono::steady_clock::now() >= deadline) {
      report.stopped_at_time_limit = true;
      break;
    }
    const auto [p, n] = surface.sample(rng);
    const auto exit = geometry::castRay(mesh, p - 1e-7 * n, -n, 1e-7);
    if (!exit) continue;
    ++report.pairs;
    const Eigen::Vector3d closing = (exit->point - p).normalized();
    if (-n.dot(closing) < cone || exit->normal.dot(closing) < cone) continue;
    ++report.antipodal;
    const double width = (exit->point - p).norm();
    if (width + 2 * settings.clearance > max_opening) {
      ++report.too_wide;
      continue;
    }
    if (width < settings.min_width || min_opening > width - 2 * settings.squeeze) {
      ++report.too_thin;
      continue;
    }
    pairs.push_back({0.5 * (p + exit->point), closing, width});
  }
  return pairs;
}

// Pairs in farthest-point order (each the farthest from those before it), so the kept grasps
// spread over the object and over its closing directions (across a key's thickness and across
// its width) instead of crowding where most of the surface is. Lazy: each next() costs one pass
// over the pairs, and only as many are taken as the grasps need.
class FarthestFirst {
 public:
  FarthestFirst(const std::vector<Pair>& pairs, double spread)
      : pairs_(pairs),
        spread_(spread),
        nearest_(pairs.size(), std::numeric_limits<double>::infinity()),
        taken_(pairs.size(), false) {}

  // The next pair's index, or nothing when every pair was given.
  std::optional<std::size_t> next() {
    if (given_ == pairs_.size()) return std::nullopt;
    const std::size_t chosen = next_;
    taken_[chosen] = true;
    ++given_;
    double best_d = -1;
    for (std::size_t i = 0; i < pairs_.size(); ++i) {
      if (taken_[i]) continue;
      nearest_[i] = std::min(nearest_[i], apart(pairs_[i], pairs_[chosen]));
      if (nearest_[i] > best_d) {
        best_d = nearest_[i];
        next_ = i;
      }
    }
    return chosen;
  }

 private:
  [[nodiscard]] double apart(const Pair& a, const Pair& b) const {
    return (a.centre - b.centre).norm() + spread_ * (1.0 - std::abs(a.closing.dot(b.closing)));
  }
  const std::vector<Pair>& pairs_;
  double spread_;
  std::vector<double> nearest_;
  std::vector<bool> taken_;
  std::size_t next_ = 0, given_ = 0;
};

// The open hand against the object, at a grasp and along its straight approach.
class OpenHand {
 public:
  OpenHand(const HandModel& hand, const scene::ManipulatedObject& object, double finger_open, double pre_grasp_distance)
      : world_(collision::makeFclCollisionWorld()),
        pre_grasp_distance_(pre_grasp_distance),
        approach_steps_(std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(pre_grasp_distance / 0.004)))) {
    object_ = world_->addBody("object", object.shape.shape, geometry::Pose::Identity());
    for (const auto& [shape, pose] : hand.bodies(finger_open))
      bodies_.emplace_back(world_->addBody("hand" + std::to_string(bodies_.size()), shape, pose), pose);
  }
  bool touches(const geometry::Pose& tool) {
    for (const auto& [body, pose] : bodies_) {
      world_->setPose(body, tool * pose);
      if (world_->collide(body, object_)) return true;
    }
    return false;
  }
  bool approachTouches(const geometry::Pose& tool) {
    for (std::size_t s = 0; s <= approach_steps_; ++s) {
      geometry::Pose back = geometry::Pose::Identity();
      back.translation().x() = -pre_grasp_distance_ * static_cast<double>(s) / static_cast<double>(approach_steps_);
      if (touches(tool * back)) return true;
    }
    return false;
  }

 private:
  std::unique_ptr<collision::CollisionWorld> world_;
  collision::BodyId object_{};
  std::vector<std::pair<collision::BodyId, geometry::Pose>> bodies_;
  double pre_grasp_distance_;
  std::size_t approach_steps_;
};

// The grasp of `pair` with the tool's x axis at `theta` about the closing direction: the tool
// pose and where the fingers stop closing, or nothing (the report says why).
std::optional<std::pair<geometry::Pose, double>> graspOf(const Pair& pair, double theta, const HandModel& hand,
                                                         const HandDepth& depth, OpenHand& open, double finger_open,
                                                         const GraspGenerationSettings& settings,
                                                         GraspGenerationReport& report) {
  const Eigen::Vector3d e1 = perpendicular(pair.closing), e2 = pair.closing.cross(e1);
  const Eigen::Vector3d x = std::cos(theta) * e1 + std::sin(theta) * e2;
  geometry::Pose tool = geometry::Pose::Identity();
  tool.linear().col(0) = x;
  tool.linear().col(1) = pair.closing;
  tool.linear().col(2) = x.cross(pair.closing);
  tool.translation() = pair.centre;
  if (open.approachTouches(tool)) {
    ++report.hand_in_object;
    return std::nullopt;
  }
  // The fingers close until they press `squeeze` into the object somewhere: across a straight
  // wire that is its width less twice the squeeze; where the object curves or widens between
  // the pads (a bend, a key's far side) they stop earlier, as a real hand does. A hand that
  // presses deeper than max_depth already where the fingers first touch (its palm, a
  // fingertip on another part) is no grasp.
  const double shut = hand.fingerFor(pair.width - 2 * settings.squeeze);
  auto [closed, deepest] = closeUntil(depth, tool, shut, finger_open, settings.squeeze);
  if (!bothPadsPress(depth, tool, closed, settings.squeeze)) {
    // One pad meets the object first (it curves between them): a closing parallel gripper
    // centres itself on it, so the grasp moves across the closing direction until both pads press.
    const auto centred = centreOn(depth, hand, tool, finger_open, settings.squeeze, pair.width);
    if (!centred) {
      ++report.one_sided;
      return std::nullopt;
    }
    std::tie(tool, closed) = *centred;
    if (open.approachTouches(tool)) {
      ++report.hand_in_object;
      return std::nullopt;
    }
    deepest = depth(tool, closed);
  }
  if (deepest > settings.max_depth) {
    ++report.too_deep;
    return std::nullopt;
  }
  return std::make_pair(tool, closed);
}

[[noreturn]] void noGrasp(const scene::ManipulatedObject& object, const GraspGenerationReport& report, bool any_pair,
                          double max_opening) {
  std::string why =
      report.stopped_at_time_limit ? "none found before the time limit (time_limit)"
      : report.antipodal == 0      ? "no antipodal pairs on its surface (is the mesh closed and outward-wound?)"
      : !any_pair ? "every antipodal pair is too wide for the hand (" + std::to_string(1e3 * max_opening) +
                        " mm open, less 2 x clearance) or too thin"
      : report.too_deep > 0 ? "the open hand touches the object at every grasp or on its approach, or the closed one "
                              "presses deeper into it than max_depth"
                            : "the open hand touches the object at every grasp or on its approach";
  throw scene::SceneError(object.grasps_file.empty() ? std::filesystem::path(object.name) : object.grasps_file, 0,
                          "grasps", "no grasp for '" + object.name + "': " + why + "; " + report.summary());
}

}  // namespace

GraspSet generateGrasps(const scene::ManipulatedObject& object, const robot::RobotModel& model,
                        const robot::GripperArm& arm, const GraspGenerationSettings& settings,
                        GraspGenerationReport* report_out,
                        const std::function<void(const GraspGenerationReport&)>& progress) {
  checkGraspGenerationSettings(settings);
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto deadline =
      started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(settings.time_limit));
  auto next_progress = started + std::chrono::seconds(1);
  GraspGenerationReport report;
  const HandModel hand(model, arm);
  const auto mesh = collision::surfaceMesh(object.shape.shape);
  const geometry::SurfacePoints surface(*mesh, geometry::Pose::Identity());
  std::mt19937 rng(settings.seed);
  const std::vector<Pair> pairs = antipodalPairs(*mesh, surface, hand, settings, rng, deadline, report);

  GraspSet set;
  set.object = object.name;
  set.pre_grasp_distance = settings.pre_grasp_distance;
  double widest = 0.0;
  for (const auto& pair : pairs) widest = std::max(widest, pair.width);
  set.finger_open = hand.fingerFor(std::min(hand.maxOpening(), widest + 2 * settings.clearance));
  OpenHand open(hand, object, set.finger_open, settings.pre_grasp_distance);
  // The closed hand presses into the object at most max_depth anywhere: the squeeze at the
  // pair, more where the object widens or curves between the pads (a bend of a wire, the far
  // side of an opening in it).
  const HandDepth depth(hand, object, settings.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FarthestFirst order(pairs, collision::boundingRadius(object.shape.shape));
  while (set.grasps.size() < settings.max_grasps) {
    const auto index = order.next();
    if (!index) break;
    if (const auto now = Clock::now(); now >= deadline) {
      report.stopped_at_time_limit = true;
      break;
    } else if (progress && now >= next_progress) {
      report.kept = set.grasps.size();
      progress(report);
      next_progress = now + std::chrono::seconds(1);
    }
    const Pair& pair = pairs[*index];
    const double offset = 2 * std::numbers::pi * u(rng);
    std::size_t kept_here = 0;
    for (std::size_t k = 0;
         k < settings.approaches && kept_here < settings.grasps_per_point && set.grasps.size() < settings.max_grasps;
         ++k) {
      ++report.candidates;
      const double theta =
          offset + 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(settings.approaches);
      // A grasp near one kept already (where the tool would be before centring) is not tried.
      const Eigen::Vector3d e1 = perpendicular(pair.closing), e2 = pair.closing.cross(e1);
      geometry::Pose near = geometry::Pose::Identity();
      near.linear().col(0) = std::cos(theta) * e1 + std::sin(theta) * e2;
      near.linear().col(1) = pair.closing;
      near.linear().col(2) = near.linear().col(0).cross(pair.closing);
      near.translation() = pair.centre;
      const bool similar = std::any_of(set.grasps.begin(), set.grasps.end(), [&](const Grasp& g) {
        return (g.object_T_tool.translation() - near.translation()).norm() < settings.min_position_gap &&
               geometry::rotationAngle(g.object_T_tool, near) < settings.min_angle_gap;
      });
      if (similar) {
        ++report.similar;
        continue;
      }
      const auto found = graspOf(pair, theta, hand, depth, open, set.finger_open, settings, report);
      if (!found) continue;
      Grasp g;
      char name[64];
      std::snprintf(name, sizeof name, "g%02zu_%.1fmm", set.grasps.size(), 1e3 * pair.width);
      g.name = name;
      g.object_T_tool = found->first;
      g.finger_closed = found->second;
      set.grasps.push_back(g);
      ++kept_here;
    }
  }
  report.kept = set.grasps.size();
  if (report_out != nullptr) *report_out = report;
  if (set.grasps.empty()) noGrasp(object, report, !pairs.empty(), hand.maxOpening());
  // Closed values are each grasp's own; the set's is the narrowest, for readers that need one.
  set.finger_closed = set.finger_open;
  for (const auto& g : set.grasps) set.finger_closed = std::min(set.finger_closed, *g.finger_closed);
  const double third = set.finger_closed + (set.finger_open - set.finger_closed) / 3;
  set.finger_openings = {set.finger_open};
  double widest_closed = 0.0;
  for (const auto& g : set.grasps) widest_closed = std::max(widest_closed, *g.finger_closed);
  if (third > widest_closed) set.finger_openings.push_back(third);
  return set;
}

}  // namespace tangle::manipulation
