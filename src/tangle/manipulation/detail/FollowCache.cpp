#include "tangle/manipulation/detail/FollowCache.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

namespace tangle::manipulation::detail {

const FollowResult* FollowCache::find(const Key& key) const {
  const auto it = asked_.find(key);
  return it == asked_.end() ? nullptr : &it->second;
}

const FollowResult& FollowCache::store(const Key& key, FollowResult follow) {
  return asked_.emplace(key, std::move(follow)).first->second;
}

const FollowResult* FollowCache::known(int arm, std::size_t grasp, std::size_t at, std::size_t attempt,
                                       const Eigen::VectorXd& rest) const {
  const auto it = branches_.find(std::make_tuple(arm, grasp, at, attempt));
  if (it == branches_.end()) return nullptr;
  for (const auto& [r, f] : it->second)
    if (r == rest) return &f;
  return nullptr;
}

const FollowResult& FollowCache::remember(int arm, std::size_t grasp, std::size_t at, std::size_t attempt,
                                          Eigen::VectorXd rest, FollowResult follow) {
  auto& list = branches_[std::make_tuple(arm, grasp, at, attempt)];
  list.emplace_back(std::move(rest), std::move(follow));
  return list.back().second;
}

FollowWorkers::FollowWorkers(std::shared_ptr<const robot::RobotModel> model, const scene::Scene& scene,
                             geometry::Pose object, std::size_t threads)
    : model_(std::move(model)), scene_(scene), object_(object), threads_(std::max<std::size_t>(1, threads)) {}

void FollowWorkers::run(std::size_t n, const std::function<void(std::size_t, robot::RobotCollision&)>& job) {
  const std::size_t threads = std::min(n, threads_);
  while (collisions_.size() < threads)
    collisions_.push_back(std::make_unique<robot::RobotCollision>(model_, scene_, object_));
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  auto work = [&](robot::RobotCollision& collision) {
    for (std::size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        job(i, collision);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, std::ref(*collisions_[t]));
  if (threads > 0) work(*collisions_[0]);
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace tangle::manipulation::detail
