#include "tangle/robot/RobotCollision.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace tangle::robot {

RobotCollision::RobotCollision(std::shared_ptr<const RobotModel> model, const scene::Scene& scene,
                               const std::optional<geometry::Pose>& object_pose)
    : model_(std::move(model)), world_(collision::makeFclCollisionWorld()) {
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
      world_->setAllowed(link_bodies_[i].body, link_bodies_[j].body, allowedLinks(link_bodies_[i].link, link_bodies_[j].link));
  for (const auto id : obstacles_) world_->setStatic(id, true);  // obstacles never meet each other
  if (object_) {
    for (const auto& lb : link_bodies_) {
      const bool gripper = held_by_ >= 0 && std::find(gripper_links_.begin(), gripper_links_.end(), lb.link) != gripper_links_.end();
      world_->setAllowed(*object_, lb.body, gripper);
    }
  }
}

void RobotCollision::setPositions(const Eigen::VectorXd& q) {
  forwardKinematics(*model_, q, data_);
  for (const auto& lb : link_bodies_) world_->setPose(lb.body, data_.link_poses[static_cast<std::size_t>(lb.link)] * lb.origin);
  if (object_ && held_by_ >= 0) world_->setPose(*object_, data_.link_poses[static_cast<std::size_t>(held_by_)] * link_T_object_);
}

void RobotCollision::setLinkPoses(const std::vector<geometry::Pose>& link_poses) {
  if (link_poses.size() != model_->links().size())
    throw std::invalid_argument("setLinkPoses: " + std::to_string(link_poses.size()) + " poses for " + std::to_string(model_->links().size()) + " links");
  data_.link_poses = link_poses;
  for (const auto& lb : link_bodies_) world_->setPose(lb.body, data_.link_poses[static_cast<std::size_t>(lb.link)] * lb.origin);
  if (object_ && held_by_ >= 0) world_->setPose(*object_, data_.link_poses[static_cast<std::size_t>(held_by_)] * link_T_object_);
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
}

std::optional<geometry::Pose> RobotCollision::objectPose() const {
  if (!object_) return std::nullopt;
  return world_->pose(*object_);
}

void RobotCollision::setMovingLinks(const std::vector<int>& links) {
  moving_.clear();
  for (const auto& lb : link_bodies_)
    if (std::find(links.begin(), links.end(), lb.link) != links.end()) moving_.push_back(lb.body);
  if (!links.empty() && object_) moving_.push_back(*object_);
}

std::optional<RobotContact> RobotCollision::firstContact() const {
  ++checks_;
  if (moving_.empty()) {
    if (const auto c = world_->firstContact()) return RobotContact{world_->name(c->a), world_->name(c->b)};
    return std::nullopt;
  }
  for (const auto body : moving_)
    if (const auto c = world_->firstContact(body)) return RobotContact{world_->name(c->a), world_->name(c->b)};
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

}  // namespace tangle::robot
