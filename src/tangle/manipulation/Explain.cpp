// The attempts of level 2's search as text for people (tangle plan --explain, the viewer's
// "Why these grasps", Python's result.explain()).
#include <algorithm>
#include <map>

#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/util/Format.h"

namespace tangle::manipulation {

using util::format;

namespace {

// Where a follow stopped, without its state, so that grasps stopped alike count together.
std::string stopOf(const std::optional<Failure>& failure) {
  if (!failure) return "followed to the end";
  if (failure->action == Action::Follow) return describeCause(*failure);
  Failure without = *failure;
  without.state.reset();
  return describe(without);
}

std::string explainStep(const SearchAttempt& a) {
  std::string what;
  switch (a.kind) {
    case AttemptKind::TakeOver:
      what = format("%s %s takes over (to carry it to state %zu)", a.arm.c_str(), a.grasp.c_str(),
                    a.reach - (a.reach > 0));
      break;
    case AttemptKind::Confirm:
      what = format("%s %s: its take-over's arm paths certified", a.arm.c_str(), a.grasp.c_str());
      break;
    case AttemptKind::LetGo:
      what = format("%s, holding with %s, lets go and backs off", a.arm.c_str(), a.grasp.c_str());
      break;
    default:
      what = format("%s lets go at the goal and backs off", a.arm.c_str());
      break;
  }
  const std::string outcome =
      a.ok ? std::string("ok") : "FAILED: " + (a.failure ? describe(*a.failure) : std::string("no reason given"));
  return format("  at state %zu: %s: %s\n", a.at, what.c_str(), outcome.c_str());
}

// The follows of one arm at one take-over state, from attempts[i] on: one line, and the index
// after them.
std::string explainFollows(const std::vector<SearchAttempt>& attempts, std::size_t& i) {
  const auto& a = attempts[i];
  std::size_t n = 0, hold = 0, on = 0;
  const SearchAttempt* farthest = nullptr;
  std::map<std::string, std::size_t> causes;
  for (; i < attempts.size() && attempts[i].kind == AttemptKind::Follow && attempts[i].object_path == a.object_path &&
         attempts[i].at == a.at && attempts[i].arm == a.arm;
       ++i) {
    const auto& f = attempts[i];
    ++n;
    if (f.reach > f.at)
      ++hold;
    else
      ++causes[f.failure ? stopOf(f.failure) : std::string("no reason given")];
    if (f.ok) ++on;
    if (f.reach > f.at && (farthest == nullptr || f.reach > farthest->reach)) farthest = &f;
  }
  std::string out = format(
      "  at state %zu: %s follows %zu grasps: %zu hold the object, %zu carry it past the "
      "holding grasp",
      a.at, a.arm.c_str(), n, hold, on);
  if (farthest != nullptr)
    out += format(" (the farthest: %s to state %zu; then %s)", farthest->grasp.c_str(), farthest->reach - 1,
                  stopOf(farthest->failure).c_str());
  if (!causes.empty()) {
    std::vector<std::pair<std::size_t, std::string>> ranked;
    for (const auto& [cause, count] : causes) ranked.emplace_back(count, cause);
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    out += format("; %zu cannot hold it:", n - hold);
    const std::size_t shown = std::min<std::size_t>(ranked.size(), 3);
    for (std::size_t k = 0; k < shown; ++k)
      out += format("%s %zu %s", k ? "," : "", ranked[k].first, ranked[k].second.c_str());
    std::size_t rest = 0;
    for (std::size_t k = shown; k < ranked.size(); ++k) rest += ranked[k].first;
    if (rest > 0) out += format(", %zu for other reasons", rest);
  }
  return out + "\n";
}

}  // namespace

std::string explainAttempts(const std::vector<SearchAttempt>& attempts) {
  std::string out;
  std::size_t path = 0;
  for (std::size_t i = 0; i < attempts.size();) {
    if (attempts[i].object_path != path) {
      path = attempts[i].object_path;
      out += format("object path %zu:\n", path);
    }
    if (attempts[i].kind == AttemptKind::Follow) {
      out += explainFollows(attempts, i);
    } else {
      out += explainStep(attempts[i]);
      ++i;
    }
  }
  return out;
}

}  // namespace tangle::manipulation
