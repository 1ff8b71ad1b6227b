#include "tangle/robot/RobotCollision.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace tangle::robot {

RobotCollision::RobotCollision(std::shared_ptr<const RobotModel> model, const scene::Scene& scene,
                               const std::optional<geometry::Pose>& object_pose)
    : model_(std::move(model)), world_(collision::makeFclCollisionWorld(scene.contact_tests)) {
  forwardKinematics(*model_, model_->neutral(), data_);
  for (std::size_t l = 0; l < model_->links().size(); ++l) {
    const auto& link = model_->links()[l];
    for (std::size_t k = 0; k < link.collision.size(); ++k) {
      const auto& e = link.collision[k];
      const std::string name = link.collision.size() == 1 ? link.name : link.name + "#" + std::to_string(k);
      const auto id = world_->addBody(name, e.shape, data_.link_poses[l] * e.origin);
      link_bodies_.push_back({id, static_cast<int>(l), e.origin});
    }
  }
  for (const auto& o : scene.obstacles) obstacles_.push_back(world_->addBody(o.name, o.shape.shape, o.pose));
  if (object_pose) object_ = world_->addBody(scene.object.name, scene.object.shape.shape, *object_pose);
  applyAllowed();
}

void RobotCollision::applyAllowed() {
  candidates_valid_ = false;
  stationary_valid_ = false;
  // The links' own pairs (the SRDF's disabled ones) never change: set once.
  if (!links_allowed_) {
    auto allowedLinks = [&](int a, int b) {
      if (a == b) return true;
      const std::string& na = model_->links()[static_cast<std::size_t>(a)].name;
      const std::string& nb = model_->links()[static_cast<std::size_t>(b)].name;
      for (const auto& [x, y] : model_->disabledCollisions())
        if ((x == na && y == nb) || (x == nb && y == na)) return true;
      return false;
    };
    for (std::size_t i = 0; i < link_bodies_.size(); ++i)
      for (std::size_t j = i + 1; j < link_bodies_.size(); ++j)
        world_->setAllowed(link_bodies_[i].body, link_bodies_[j].body,
                           allowedLinks(link_bodies_[i].link, link_bodies_[j].link));
    for (const auto id : obstacles_) world_->setStatic(id, true);  // obstacles never meet each other
    links_allowed_ = true;
  }
  if (object_) {
    for (const auto& lb : link_bodies_) {
      const bool gripper =
          held_by_ >= 0 && std::find(gripper_links_.begin(), gripper_links_.end(), lb.link) != gripper_links_.end();
      world_->setAllowed(*object_, lb.body, gripper);
    }
  }
}

void RobotCollision::setPositions(const Eigen::VectorXd& q) {
  // Only the links below a joint that moved are placed again: one arm's motion moves a third
  // of the robot's bodies, and a body that does not move keeps its bounding box.
  if (positions_.size() == q.size()) {
    if (!updateForwardKinematics(*model_, q, positions_, data_, changed_)) return;
  } else {
    forwardKinematics(*model_, q, data_);
    changed_.assign(model_->links().size(), 1);
  }
  positions_ = q;
  for (const auto& lb : link_bodies_) {
    if (!changed_[static_cast<std::size_t>(lb.link)]) continue;
    world_->setPose(lb.body, data_.link_poses[static_cast<std::size_t>(lb.link)] * lb.origin);
    // A body outside the moving links moved: the pairs taken as not moving may have changed.
    if (!std::binary_search(moving_.begin(), moving_.end(), lb.body)) stationary_valid_ = false;
  }
  if (object_ && held_by_ >= 0 && changed_[static_cast<std::size_t>(held_by_)]) {
    world_->setPose(*object_, data_.link_poses[static_cast<std::size_t>(held_by_)] * link_T_object_);
    if (!std::binary_search(moving_links_.begin(), moving_links_.end(), held_by_)) stationary_valid_ = false;
  }
}

void RobotCollision::setLinkPoses(const std::vector<geometry::Pose>& link_poses) {
  if (link_poses.size() != model_->links().size())
    throw std::invalid_argument("setLinkPoses: " + std::to_string(link_poses.size()) + " poses for " +
                                std::to_string(model_->links().size()) + " links");
  data_.link_poses = link_poses;
  positions_.resize(0);  // the poses are not forward kinematics of known positions
  stationary_valid_ = false;
  for (const auto& lb : link_bodies_)
    world_->setPose(lb.body, data_.link_poses[static_cast<std::size_t>(lb.link)] * lb.origin);
  if (object_ && held_by_ >= 0)
    world_->setPose(*object_, data_.link_poses[static_cast<std::size_t>(held_by_)] * link_T_object_);
}

void RobotCollision::attachObject(const std::string& link, const geometry::Pose& link_T_object,
                                  const std::vector<std::string>& gripper_links) {
  if (!object_) throw std::logic_error("attachObject: this RobotCollision was built without the object");
  held_by_ = model_->linkIndex(link);
  link_T_object_ = link_T_object;
  gripper_links_.clear();
  for (const auto& g : gripper_links) gripper_links_.push_back(model_->linkIndex(g));
  world_->setPose(*object_, data_.link_poses[static_cast<std::size_t>(held_by_)] * link_T_object_);
  applyAllowed();
}

void RobotCollision::detachObject() {
  held_by_ = -1;
  gripper_links_.clear();
  applyAllowed();
}

void RobotCollision::setObjectPose(const geometry::Pose& pose) {
  if (!object_) throw std::logic_error("setObjectPose: this RobotCollision was built without the object");
  if (held_by_ >= 0) throw std::logic_error("setObjectPose: the object is held; detach it first");
  world_->setPose(*object_, pose);
  stationary_valid_ = false;
}

std::optional<geometry::Pose> RobotCollision::objectPose() const {
  if (!object_) return std::nullopt;
  return world_->pose(*object_);
}

void RobotCollision::setMovingLinks(const std::vector<int>& links) {
  moving_links_ = links;
  std::sort(moving_links_.begin(), moving_links_.end());
  moving_.clear();
  for (const auto& lb : link_bodies_)
    if (std::find(links.begin(), links.end(), lb.link) != links.end()) moving_.push_back(lb.body);
  if (!links.empty() && object_) moving_.push_back(*object_);
  candidates_valid_ = false;
  stationary_valid_ = false;
}

std::optional<RobotContact> RobotCollision::firstContact() {
  ++checks_;
  if (moving_.empty()) {
    if (const auto c = world_->firstContact()) return RobotContact{world_->name(c->a), world_->name(c->b)};
    return std::nullopt;
  }
  const auto& list = candidates();
  const std::size_t stationary = stationaryHit();  // the pairs that do not move, checked once
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto& c = list[i];
    if (c.movers == 0 ? i == stationary : world_->collide(c.a, c.b))
      return RobotContact{world_->name(c.a), world_->name(c.b)};
  }
  return std::nullopt;
}

std::optional<RobotContact> RobotCollision::firstContactOf(const std::vector<int>& links) {
  if (moving_.empty()) throw std::logic_error("firstContactOf: no moving links set (setMovingLinks)");
  std::vector<collision::BodyId> bodies;
  for (const auto& lb : link_bodies_)
    if (std::find(links.begin(), links.end(), lb.link) != links.end()) bodies.push_back(lb.body);
  if (object_ && held_by_ >= 0 && std::find(links.begin(), links.end(), held_by_) != links.end())
    bodies.push_back(*object_);
  std::sort(bodies.begin(), bodies.end());
  const auto in = [](const std::vector<collision::BodyId>& set, collision::BodyId b) {
    return std::binary_search(set.begin(), set.end(), b);
  };
  // As in candidates(): the object moves only while a moving link holds it.
  const bool object_stays =
      object_ && !(held_by_ >= 0 && std::binary_search(moving_links_.begin(), moving_links_.end(), held_by_));
  for (const auto& c : candidates()) {
    const bool a_in = in(bodies, c.a), b_in = in(bodies, c.b);
    if (!a_in && !b_in) continue;
    const collision::BodyId other = a_in ? c.b : c.a;
    const bool other_moves = in(moving_, other) && !(object_stays && other == *object_);
    if (!in(bodies, other) && other_moves) continue;
    if (world_->collide(c.a, c.b)) return RobotContact{world_->name(c.a), world_->name(c.b)};
  }
  return std::nullopt;
}

std::vector<RobotContact> RobotCollision::allContacts() const {
  std::vector<RobotContact> out;
  for (collision::BodyId a = 0; a < world_->size(); ++a)
    for (collision::BodyId b = a + 1; b < world_->size(); ++b)
      if (!world_->allowed(a, b) && world_->enabled(a) && world_->enabled(b) && world_->collide(a, b))
        out.push_back({world_->name(a), world_->name(b)});
  return out;
}

double RobotCollision::distanceToObject(int link) const {
  double d = std::numeric_limits<double>::infinity();
  if (!object_) return d;
  for (const auto& lb : link_bodies_)
    if (lb.link == link) d = std::min(d, world_->distance(lb.body, *object_).distance);
  return d;
}

bool RobotCollision::isValid(const Eigen::VectorXd& q) {
  setPositions(q);
  return !firstContact().has_value();
}

const std::vector<RobotCollision::Candidate>& RobotCollision::candidates() {
  if (candidates_valid_) return candidates_;
  candidates_.clear();
  // The object in moving_ moves only while a moving link holds it; resting, or held by an
  // arm that stays, its pairs with the bodies that do not move stay as they are.
  const bool object_stays =
      object_ && !(held_by_ >= 0 && std::binary_search(moving_links_.begin(), moving_links_.end(), held_by_));
  auto moves = [&](collision::BodyId body) {
    return std::binary_search(moving_.begin(), moving_.end(), body) && !(object_stays && body == *object_);
  };
  for (std::size_t i = 0; i < moving_.size(); ++i) {
    const collision::BodyId a = moving_[i];
    if (!world_->enabled(a)) continue;
    for (collision::BodyId b = 0; b < world_->size(); ++b) {
      if (b == a || !world_->enabled(b) || world_->allowed(a, b)) continue;
      // A pair of two listed bodies is met at the first of them (world_->firstContact(a)
      // for every listed a would meet it twice; the second time it is known free).
      const auto it = std::lower_bound(moving_.begin(), moving_.end(), b);
      if (it != moving_.end() && *it == b && static_cast<std::size_t>(it - moving_.begin()) < i) continue;
      candidates_.push_back({a, b, (moves(a) ? 1 : 0) + (moves(b) ? 1 : 0)});
    }
  }
  candidates_valid_ = true;
  return candidates_;
}

// A little more than a margin: exact tests call a pair touching within a tolerance.
constexpr double kBoxSlack = 1e-5;

std::size_t RobotCollision::stationaryHit() {
  if (stationary_valid_) return stationary_hit_;
  const auto& list = candidates();
  stationary_hit_ = list.size();
  for (std::size_t i = 0; i < list.size() && stationary_hit_ == list.size(); ++i)
    if (list[i].movers == 0 && world_->collide(list[i].a, list[i].b)) stationary_hit_ = i;
  stationary_valid_ = true;
  return stationary_hit_;
}

bool RobotCollision::statesFree(std::size_t steps, double step_travel,
                                const std::function<const Eigen::VectorXd&(std::size_t)>& state) {
  if (moving_.empty()) throw std::logic_error("statesFree: no moving links set (setMovingLinks)");
  const auto& all = candidates();
  // The pairs of two bodies that do not move are the same at every state (placed at one:
  // the bodies that do not move may stand elsewhere before).
  setPositions(state(steps));
  if (stationaryHit() < all.size()) return false;
  // Depth first over stretches, coarse to fine. A stretch's pairs are those of its parent's
  // that come near enough at its middle state: a pair farther apart than the parent's margin
  // cannot touch anywhere in the parent's stretch.
  struct Stretch {
    std::size_t lo, hi, depth;
  };
  std::vector<Stretch> todo{{1, steps, 0}};
  while (!todo.empty()) {
    const auto [lo, hi, depth] = todo.back();
    todo.pop_back();
    if (lo > hi) continue;
    const std::size_t mid = lo + (hi - lo) / 2;
    setPositions(state(mid));
    const double margin = step_travel * static_cast<double>(std::max(mid - lo, hi - mid));
    if (near_.size() <= depth) near_.resize(depth + 1);
    auto& near = near_[depth];
    near.clear();
    if (depth == 0) {
      for (const auto& c : all)
        if (c.movers > 0 && world_->mayBeWithin(c.a, c.b, margin * c.movers + kBoxSlack))
          near.push_back({c.a, c.b, c.movers});
    } else {
      for (const auto& c : near_[depth - 1])
        if (world_->mayBeWithin(c.a, c.b, margin * c.movers + kBoxSlack)) near.push_back(c);
    }
    if (near.empty()) continue;
    ++checks_;
    for (const auto& c : near)
      if (world_->collide(c.a, c.b)) return false;
    todo.push_back({mid + 1, hi, depth + 1});
    todo.push_back({lo, mid - 1, depth + 1});  // lo >= 1: no wrap
  }
  return true;
}

}  // namespace tangle::robot
