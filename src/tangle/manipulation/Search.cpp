#include "tangle/manipulation/Search.h"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <tuple>

namespace tangle::manipulation {

const char* toString(Strategy strategy) { return strategy == Strategy::Lazy ? "lazy" : "paper"; }

std::optional<Strategy> strategyFromString(const std::string& name) {
  if (name == "lazy") return Strategy::Lazy;
  if (name == "paper") return Strategy::Paper;
  return std::nullopt;
}

const char* toString(SearchStatus status) {
  switch (status) {
    case SearchStatus::Success:
      return "success";
    case SearchStatus::NoSolution:
      return "no_solution";
    case SearchStatus::Timeout:
      return "timeout";
  }
  return "unknown";
}

const char* toString(AttemptKind kind) {
  switch (kind) {
    case AttemptKind::Follow:
      return "follow";
    case AttemptKind::LetGo:
      return "let_go";
    case AttemptKind::TakeOver:
      return "take_over";
    case AttemptKind::Confirm:
      return "confirm";
    case AttemptKind::Finish:
      return "finish";
  }
  return "unknown";
}

namespace {

class Dfs {
 public:
  Dfs(SearchSpace& space, const SearchSettings& settings, SearchResult& result)
      : space_(space), settings_(settings), result_(result), t0_(std::chrono::steady_clock::now()) {}

  bool timedOut() {
    if (settings_.cancel != nullptr && settings_.cancel->load(std::memory_order_relaxed)) return true;
    if (result_.stalled) return true;
    if (watch_stall_ && since_progress_ >= settings_.stall_take_overs) {
      if (settings_.on_stall(result_.farthest)) {
        result_.stalled = true;
        return true;
      }
      since_progress_ = 0;  // carry on: the count starts again
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count() > settings_.time_limit;
  }
  bool stalled() const { return result_.stalled && !cancelled(); }
  bool cancelled() const { return settings_.cancel != nullptr && settings_.cancel->load(std::memory_order_relaxed); }

  // True when a complete chain below `node` was found (result_.chain then holds it).
  bool expand(const SearchNode& node) {
    // Whatever came before, a hold (arm, grasp, from state) leaves the robot the same way (the
    // other arm tucked), so one that ended in dead ends once will again.
    const auto key = std::make_tuple(node.arm, node.grasp, node.at);
    if (node.arm >= 0 && failed_.contains(key)) {
      ++result_.pruned;
      return false;
    }
    if (expandOnce(node)) return true;
    if (node.arm >= 0 && !timedOut()) failed_.insert(key);
    return false;
  }

  bool expandOnce(const SearchNode& node) {
    if (node.arm >= 0 && node.reach - 1 > result_.farthest) {
      result_.farthest = node.reach - 1;
      since_progress_ = 0;
    }
    result_.chain.push_back(node);
    if (node.arm >= 0 && node.reach >= space_.pathStates()) {
      const auto failed = space_.finish(node);
      tried(AttemptKind::Finish, node.arm, node.grasp, node.reach - 1, node.reach, failed);
      if (!failed) return true;
      result_.chain.pop_back();
      return false;
    }
    if (result_.chain.size() > settings_.max_grasps) {
      result_.chain.pop_back();
      return false;
    }
    // Hand over at the last followed state first; earlier states of the same transfer only
    // when nothing works there (the holding arm may be cornered at its last state). Then put
    // it down where it rests, if it does anywhere in the transfer.
    std::vector<std::pair<std::size_t, bool>> points;  // (state, put down there)
    if (node.arm < 0) {
      points.emplace_back(0, false);
    } else {
      const std::size_t last = node.reach - 1;
      const std::size_t span = last - node.at;
      if (space_.arms() > 1) {
        std::vector<std::size_t> handovers{last};
        for (std::size_t k = 1; k <= settings_.earlier_handover_points && span > 0; ++k) {
          const std::size_t p = last - span * k / (settings_.earlier_handover_points + 1);
          if (p > node.at && p != handovers.back()) handovers.push_back(p);
        }
        // The hold the object starts in (a replan from a reached state) was not chosen: the
        // other arm may take the object over right where it starts, last of all.
        if (node.at == 0 && settings_.initial_hold && node.arm == settings_.initial_hold->first &&
            node.grasp == settings_.initial_hold->second && handovers.back() != 0)
          handovers.push_back(0);
        for (std::size_t p : handovers)
          if (!space_.restsAt(p)) points.emplace_back(p, false);
      }
      // The state just past the hold's reach, where the object rests (a placement level 1
      // routed it through): the holding arm carries it there with a planned motion.
      if (node.reach < space_.pathStates() && space_.restsAt(node.reach)) points.emplace_back(node.reach, true);
      std::vector<std::size_t> resting;
      for (std::size_t k = last; k > node.at; --k)
        if (space_.restsAt(k)) resting.push_back(k);
      const std::size_t n = std::min(resting.size(), settings_.put_down_points);
      for (std::size_t i = 0; i < n; ++i) points.emplace_back(resting[i * resting.size() / n], true);
    }
    for (const auto& [at, put_down] : points) {
      if (timedOut()) break;
      // Lazy: a state where the holding arm cannot let go hands over to no grasp; the paper
      // strategy finds that out per grasp, after planning its approach.
      if (settings_.strategy == Strategy::Lazy && node.arm >= 0) {
        if (auto why = space_.checkLetGo(node, at)) {
          ++result_.no_let_go;
          tried(AttemptKind::LetGo, node.arm, node.grasp, at, at, std::move(why));
          continue;
        }
      }
      std::vector<Candidate> candidates, holding;  // progressing ones; every one that holds at all
      std::size_t best = 0;
      std::vector<std::pair<int, std::size_t>> asked;
      for (int arm = 0; arm < space_.arms(); ++arm) {
        if (arm == node.arm && !put_down) continue;  // a handover goes to the other arm
        for (std::size_t g = 0; g < space_.grasps(); ++g) asked.emplace_back(arm, g);
      }
      space_.prepareFollows(node, at, asked);
      for (const auto& [arm, g] : asked) {
        if (timedOut()) break;
        ++result_.follows;
        const std::size_t length = space_.followLength(node, arm, g, at);
        result_.attempts.push_back({AttemptKind::Follow, arm, g, at, at + length,
                                    length > 0 && at + length > node.reach, space_.followFailure(node, arm, g, at)});
        if (length > 0) best = std::max(best, at + length);
        if (length > 0) holding.push_back({arm, g, at, at + length});
        // Only progress counts: the new grasp must carry the object past the old one's reach.
        if (length > 0 && at + length > node.reach) candidates.push_back({arm, g, at, at + length});
      }
      if (candidates.empty()) space_.noCandidates(node, at, best);
      std::stable_sort(candidates.begin(), candidates.end(),
                       [](const Candidate& a, const Candidate& b) { return a.reach > b.reach; });
      if (settings_.strategy == Strategy::Paper) {
        // As the paper: plan the take-over for every grasp that can hold the object here, then
        // follow the planned ones and go down them, longest first (and only those that progress).
        std::stable_sort(holding.begin(), holding.end(),
                         [](const Candidate& a, const Candidate& b) { return a.reach > b.reach; });
        std::vector<SearchNode> planned;
        for (const auto& c : holding) {
          if (timedOut()) break;
          tookOver();
          const auto taken = space_.takeOver(node, c);
          tried(AttemptKind::TakeOver, c.arm, c.grasp, c.at, c.reach, taken);
          if (taken.node && c.reach > node.reach) planned.push_back({*taken.node, c.arm, c.grasp, c.at, c.reach});
        }
        for (const auto& child : planned) {
          if (timedOut()) break;
          auto why = space_.confirm(child);
          const bool confirmed = !why;
          tried(AttemptKind::Confirm, child.arm, child.grasp, child.at, child.reach, std::move(why));
          if (!confirmed) continue;
          if (expand(child)) return true;
          ++result_.backtracks;
        }
      } else {
        for (const auto& c : candidates) {
          if (timedOut()) break;
          tookOver();
          const auto taken = space_.takeOver(node, c);
          tried(AttemptKind::TakeOver, c.arm, c.grasp, c.at, c.reach, taken);
          if (!taken.node) continue;
          if (expand({*taken.node, c.arm, c.grasp, c.at, c.reach})) return true;
          ++result_.backtracks;
        }
      }
    }
    result_.chain.pop_back();
    return false;
  }

 private:
  // An attempt other than a follow, and why it failed (nothing: it worked).
  void tried(AttemptKind kind, int arm, std::size_t grasp, std::size_t at, std::size_t reach,
             std::optional<Failure> failure) {
    const bool ok = !failure;
    result_.attempts.push_back({kind, arm, grasp, at, reach, ok, std::move(failure)});
  }
  void tried(AttemptKind kind, int arm, std::size_t grasp, std::size_t at, std::size_t reach,
             const TakeOverResult& taken) {
    tried(kind, arm, grasp, at, reach, taken.node ? std::nullopt : std::optional<Failure>(taken.failure));
  }
  void tookOver() {
    ++result_.take_overs;
    result_.longest_stall = std::max(result_.longest_stall, ++since_progress_);
  }

  SearchSpace& space_;
  const SearchSettings& settings_;
  SearchResult& result_;
  std::chrono::steady_clock::time_point t0_;
  std::size_t since_progress_ = 0;  // take-overs planned since a chain last carried the object farther
  bool watch_stall_ = settings_.stall_take_overs > 0 && static_cast<bool>(settings_.on_stall);
  std::set<std::tuple<int, std::size_t, std::size_t>> failed_;
};

}  // namespace

SearchResult searchGrasps(SearchSpace& space, const SearchSettings& settings) {
  SearchResult result;
  Dfs dfs(space, settings, result);
  if (space.pathStates() == 0) {
    result.reason = "the object path is empty";
    return result;
  }
  if (settings.initial_hold) {
    // The hold the object starts in is the chain's first node; it is not chosen, only followed.
    const auto [arm, grasp] = *settings.initial_hold;
    if (arm < 0 || arm >= space.arms() || grasp >= space.grasps())
      throw std::invalid_argument("searchGrasps: the initial hold names no arm or grasp of the space");
    ++result.follows;
    const auto held = space.startHeld(arm, grasp);
    if (!held || held->second == 0) {
      result.reason = held ? "the hand that holds the object where it starts cannot carry it along the path from there"
                           : "the other arms cannot tuck away while the object is held where it starts";
      return result;
    }
    result.chain.push_back(SearchNode{});
    if (dfs.expand(SearchNode{held->first, arm, grasp, 0, held->second})) {
      result.status = SearchStatus::Success;
      return result;
    }
  } else if (dfs.expand(SearchNode{})) {
    result.status = SearchStatus::Success;
    return result;
  }
  result.chain.clear();
  if (dfs.cancelled()) {
    result.status = SearchStatus::Timeout;
    result.reason =
        "cancelled (the farthest a chain of grasps carried the object: state " + std::to_string(result.farthest) + ")";
  } else if (dfs.stalled()) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "stalled: no chain of grasps carried the object past state %zu of %zu in %zu take-overs",
                  result.farthest, space.pathStates() - 1, settings.stall_take_overs);
    result.reason = buf;
  } else if (dfs.timedOut()) {
    result.status = SearchStatus::Timeout;
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "no sequence of grasps found within %.3f s (the farthest a chain of grasps carried the object: state "
                  "%zu of %zu)",
                  settings.time_limit, result.farthest, space.pathStates() - 1);
    result.reason = buf;
  } else {
    result.status = SearchStatus::NoSolution;
    result.reason =
        "every sequence of grasps ends in a dead end (no grasp of the free arm can take the object and carry it "
        "further)";
  }
  return result;
}

}  // namespace tangle::manipulation
