// The grasps level 2 chooses from: the set's own that the robot's hand can close with (the
// validator's squeeze limit), the hold the object starts in, and batches generated from the
// object's shape when those do not do.
#include <set>

#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/detail/PlanningRun.h"
#include "tangle/scene/SceneError.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation::detail {

using util::format;

namespace {

bool sameShape(const collision::Shape& x, const collision::Shape& y) {
  if (x.index() != y.index()) return false;
  if (const auto* bx = std::get_if<collision::Box>(&x)) return bx->size == std::get<collision::Box>(y).size;
  if (const auto* sx = std::get_if<collision::Sphere>(&x)) return sx->radius == std::get<collision::Sphere>(y).radius;
  if (const auto* cx = std::get_if<collision::Cylinder>(&x))
    return cx->radius == std::get<collision::Cylinder>(y).radius &&
           cx->length == std::get<collision::Cylinder>(y).length;
  if (const auto* px = std::get_if<collision::Capsule>(&x))
    return px->radius == std::get<collision::Capsule>(y).radius && px->length == std::get<collision::Capsule>(y).length;
  return collision::meshOf(x) != nullptr && collision::meshOf(x) == collision::meshOf(y);  // a mesh: the same one
}

// Whether two hands are the same to a depth table: the same shapes, posed alike in the tool frame
// (to rounding) fully open and at each finger value in `fingers`, and the same finger range.
bool sameHand(const HandModel& a, const HandModel& b, const std::vector<double>& fingers) {
  if (a.lowestFinger() != b.lowestFinger() || a.highestFinger() != b.highestFinger()) return false;
  std::vector<double> values = fingers;
  values.push_back(a.highestFinger());
  for (double f : values) {
    const auto ba = a.bodies(f), bb = b.bodies(f);
    if (ba.size() != bb.size()) return false;
    for (std::size_t i = 0; i < ba.size(); ++i)
      if (!sameShape(ba[i].first, bb[i].first) || !ba[i].second.isApprox(bb[i].second, 1e-12)) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> PlanningRun::fitGrasps() {
  all_ = given_grasps_;
  const auto arms = robot::grippingArms(*model_);
  // A given grasp whose closed hand presses deeper into the object than the validator allows
  // (less a margin), for any arm's hand (a file written for another hand), is left out: the
  // validator would reject a plan that used it. One depth table per different hand: the arms
  // of a two-armed robot mostly carry the same one, and a table samples the object's surface.
  std::vector<HandModel> hands;
  std::vector<HandDepth> depths;
  hands.reserve(arms.size());
  depths.reserve(arms.size());
  std::vector<double> fingers;
  for (const auto& g : all_.grasps) fingers.push_back(g.finger_closed.value_or(all_.finger_closed));
  try {
    for (const auto& arm : arms) {
      const HandModel& hand = hands.emplace_back(*model_, arm);
      const bool known =
          std::any_of(hands.begin(), hands.end() - 1, [&](const HandModel& h) { return sameHand(h, hand, fingers); });
      if (!known) depths.emplace_back(hand, problem_.scene->object, 1, settings_.hand_depth);
    }
  } catch (const std::invalid_argument& e) {
    return std::string("the robot's hand: ") + e.what();
  }
  const double limit = settings_.validation.max_squeeze - settings_.squeeze_margin;
  const std::size_t before = all_.grasps.size();
  const std::set<std::string> stopped = stopFingersAtTheObject(depths, limit);
  std::erase_if(all_.grasps, [&](const Grasp& g) {
    const double closed = g.finger_closed.value_or(all_.finger_closed);
    return std::any_of(depths.begin(), depths.end(),
                       [&](const HandDepth& d) { return d(g.object_T_tool, closed) > limit; });
  });
  stopped_.assign(all_.grasps.size(), false);
  for (std::size_t i = 0; i < all_.grasps.size(); ++i) stopped_[i] = stopped.contains(all_.grasps[i].name);
  if (!stopped.empty()) {
    alsoTried(
        format("%zu of the %zu given grasps close further than the object lets them: their fingers stop where "
               "both pads press it (named *%s, written into the plan)",
               stopped.size(), before, kStoppedSuffix));
    report(then_);
  }
  if (all_.grasps.size() < before) {
    alsoTried(
        format("%zu of the %zu given grasps left out: the closed hand of %s presses more than %.1f mm into the "
               "object there (tangle grasps check shows each)",
               before - all_.grasps.size(), before, model_->name().c_str(), 1e3 * limit));
    report(then_);
  }
  if (all_.grasps.empty())
    return format(
        "no given grasp fits the hand of robot %s: the closed hand presses more than %.1f mm into the object "
        "at each (tangle grasps check shows each; tangle grasps generate writes a set for this hand)",
        model_->name().c_str(), 1e3 * limit);
  // The hold the object starts in, as arm and grasp indices (the grasps generated later are
  // appended: the index stays). badStart checked the arm and that the grasp holds the object.
  if (const auto& hold = settings_.start_hold) {
    const auto arm =
        std::find_if(arms.begin(), arms.end(), [&](const robot::GripperArm& a) { return a.group == hold->arm; });
    const auto g =
        std::find_if(all_.grasps.begin(), all_.grasps.end(), [&](const Grasp& x) { return x.name == hold->grasp; });
    if (g == all_.grasps.end())
      return "the grasp holding the object at the start, '" + hold->grasp +
             "', presses deeper into the object than the validator allows for this hand";
    initial_hold_ =
        std::make_pair(static_cast<int>(arm - arms.begin()), static_cast<std::size_t>(g - all_.grasps.begin()));
  }
  own_grasps_ = all_.grasps.size();
  return std::nullopt;
}

std::set<std::string> PlanningRun::stopFingersAtTheObject(const std::vector<HandDepth>& depths, double limit) {
  std::set<std::string> stopped;
  if (depths.empty()) return stopped;
  const double target = std::min(settings_.grasp_generation.squeeze, limit);
  auto deepest = [&](const Grasp& g, double finger) {
    double d = 0.0;
    for (const auto& depth : depths) d = std::max(d, depth(g.object_T_tool, finger));
    return d;
  };
  const std::string start_grasp = settings_.start_hold ? settings_.start_hold->grasp : "";
  for (auto& g : all_.grasps) {
    const double closed = all_.closedFor(g);
    if (g.name == start_grasp || deepest(g, closed) <= limit) continue;
    // Open from the closed value until the hand presses the target depth at most: where a
    // real gripper's fingers stop on the object.
    double lo = closed, hi = all_.finger_open;
    if (!(hi > lo) || deepest(g, hi) > target) continue;  // the palm or a knuckle is in it: left out below
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      (deepest(g, mid) > target ? lo : hi) = mid;
    }
    // Both pads on the object for every hand, or nothing holds it (the validator's contact check).
    const bool held = std::all_of(depths.begin(), depths.end(), [&](const HandDepth& d) {
      const auto pads = d.sides(g.object_T_tool, hi);
      return pads.first > 0.0 && pads.second > 0.0;
    });
    if (!held) continue;
    g.finger_closed = hi;
    g.name += kStoppedSuffix;
    stopped.insert(g.name);
  }
  return stopped;
}

bool PlanningRun::addGeneratedGrasps() {
  if (settings_.more_grasps == 0) return false;  // turned off
  const std::size_t round = rounds_done_++;
  GraspGenerationSettings gs = settings_.grasp_generation;
  gs.max_grasps = settings_.more_grasps;
  gs.seed = settings_.seed + 7919u * static_cast<std::uint32_t>(round);
  // Generating more grasps is part of the plan: it gets what is left of the plan's time.
  const double left = std::chrono::duration<double>(deadline_ - Clock::now()).count();
  if (left <= 0.05) {
    alsoTried("no more grasps generated: the plan's time limit is reached");
    return false;
  }
  gs.time_limit = std::min(gs.time_limit, left);
  try {
    const auto more = generateGrasps(problem_.scene->object, *model_, robot::grippingArms(*model_).front(), gs);
    for (auto g : more.grasps) {
      g.name = (round == 0 ? std::string("generated_") : "generated_r" + std::to_string(round + 1) + "_") + g.name;
      while (std::any_of(all_.grasps.begin(), all_.grasps.end(), [&](const Grasp& x) { return x.name == g.name; }))
        g.name += "_";
      if (!g.finger_closed) g.finger_closed = more.finger_closed;
      all_.grasps.push_back(std::move(g));
    }
    alsoTried(format("%zu more grasps generated from the object's shape%s", more.grasps.size(),
                     round == 0 ? "" : format(" (round %zu)", round + 1).c_str()));
    return true;
  } catch (const scene::SceneError& e) {
    alsoTried(std::string("no more grasps generated: ") + e.message());
    return false;
  }
}

}  // namespace tangle::manipulation::detail
