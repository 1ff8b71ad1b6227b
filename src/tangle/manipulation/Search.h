#pragma once
/// \file
/// \brief The grasp search of level 2, apart from the geometry: greedy "longest follow" with
///        backtracking to earlier choices at dead ends (the paper's section III.B), over an
///        abstract SearchSpace, so that the logic is tested with scripted follow and planning
///        results (as MoveIt Task Constructor tests its containers with mock stages).

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tangle/manipulation/Failure.h"

namespace tangle::manipulation {

/// \brief How candidates are planned. `Paper`: plan the take-over for every grasp that can
///        hold the object at the handover state at all, then choose the longest follow among
///        those that planned (what the paper did). `Lazy`: measure the follow first, plan only the
///        longest, move on to the next when its planning fails; and before it follows any grasp at
///        a handover state, check that the holding arm can let go there at all.
enum class Strategy { Lazy, Paper };

/// \brief "lazy" or "paper".
const char* toString(Strategy strategy);
/// \brief The strategy named `name`, or nothing.
std::optional<Strategy> strategyFromString(const std::string& name);

/// \brief A node of the search: the object held since path state `at` by `arm` with `grasp`
///        (arm < 0: the root, nobody holds it yet), followed up to `reach` (exclusive).
struct SearchNode {
  std::size_t id = 0;  ///< the space's handle of the robot state after the take-over
  int arm = -1;
  std::size_t grasp = 0;
  std::size_t at = 0;
  std::size_t reach = 0;
};

/// \brief A take-over to try: `arm` takes the object with `grasp` at path state `at` and can
///        follow to `reach` (exclusive), measured before any arm motion is planned.
struct Candidate {
  int arm = 0;
  std::size_t grasp = 0;
  std::size_t at = 0;
  std::size_t reach = 0;
};

/// \brief A take-over's outcome: the new node's id, or why there is none.
struct TakeOverResult {
  std::optional<std::size_t> node;
  Failure failure;  ///< when there is no node
  static TakeOverResult to(std::size_t node) { return {node, {}}; }
  static TakeOverResult failed(Failure why) { return {std::nullopt, std::move(why)}; }
};

/// \brief What the search asks of the world. Implemented by the manipulation planner on the
///        robot and the scene, and by scripted mocks in the tests.
class SearchSpace {
 public:
  virtual ~SearchSpace() = default;
  /// \brief Number of states of the object path.
  [[nodiscard]] virtual std::size_t pathStates() const = 0;
  [[nodiscard]] virtual int arms() const = 0;
  [[nodiscard]] virtual std::size_t grasps() const = 0;
  /// \brief How many path states `arm` holding with `grasp` follows from `at` on, the robot
  ///        as node `from` leaves it (the other arm tucked away); 0 if it cannot even hold it there.
  virtual std::size_t followLength(const SearchNode& from, int arm, std::size_t grasp, std::size_t at) = 0;
  /// \brief Told which followLength() calls come next, (arm, grasp) at path state `at`, so the
  ///        space may measure them at once (in parallel); each call then answers as it would have.
  virtual void prepareFollows(const SearchNode& /*from*/, std::size_t /*at*/,
                              const std::vector<std::pair<int, std::size_t>>& /*asked*/) {}
  /// \brief Plans the take-over (approach, grasp, the old arm's release and retreat): the
  ///        new node's id, or why a step of it failed.
  virtual TakeOverResult takeOver(const SearchNode& from, const Candidate& candidate) = 0;
  /// \brief Checks what a take-over left for later (the paper strategy plans every candidate
  ///        before it follows one, so the space may certify a take-over's motions only when its
  ///        node is about to be followed): nothing when it holds, else why the take-over fails
  ///        after all.
  virtual std::optional<Failure> confirm(const SearchNode& /*node*/) { return std::nullopt; }
  /// \brief Plans the release at the goal and the retreat: nothing when it can, else why not.
  virtual std::optional<Failure> finish(const SearchNode& node) = 0;
  /// \brief When the object starts held (replanning from a reached state): the node of `arm`
  ///        holding it with `grasp` at path state 0 where the robot starts (its other arms
  ///        tucked away first), and how many path states that hold follows from there (0: it
  ///        cannot carry it); nothing when the space cannot (the default) or the other arms
  ///        cannot tuck.
  virtual std::optional<std::pair<std::size_t, std::size_t>> startHeld(int /*arm*/, std::size_t /*grasp*/) {
    return std::nullopt;
  }
  /// \brief Whether the arm holding in `node` could let go at path state `at` and back off with
  ///        the other arms tucked away (a necessary condition of every take-over there, and a
  ///        cheap one): nothing when it can, else why not. The lazy strategy asks it before
  ///        following any grasp there.
  virtual std::optional<Failure> checkLetGo(const SearchNode& /*node*/, std::size_t /*at*/) { return std::nullopt; }
  /// \brief Whether the object rests stably at path state `state` (on a table): the holding
  ///        hand may put it down there, and any arm (the same one too) take it again with
  ///        another grasp. A take-over there is a put-down, not a handover.
  [[nodiscard]] virtual bool restsAt(std::size_t /*state*/) const { return false; }
  /// \brief Told when no grasp hands over at `at` and carries the object past `node.reach`
  ///        (for progress reports; `best` is the farthest reach among the grasps that hold at all).
  virtual void noCandidates(const SearchNode& /*node*/, std::size_t /*at*/, std::size_t /*best*/) {}
  /// \brief Why the follow measured by followLength(from, arm, grasp, at) stopped where it
  ///        did; nothing when it followed to the end or the space does not say.
  [[nodiscard]] virtual std::optional<Failure> followFailure(const SearchNode& /*from*/, int /*arm*/,
                                                             std::size_t /*grasp*/, std::size_t /*at*/) const {
    return std::nullopt;
  }
};

/// \brief What a search attempt was: a grasp followed from a take-over state, the holding arm's
///        check that it can let go there (lazy), a take-over planned, one confirmed (paper), the
///        release at the goal.
enum class AttemptKind { Follow, LetGo, TakeOver, Confirm, Finish };

/// \brief "follow", "let_go", "take_over", "confirm", "finish".
const char* toString(AttemptKind kind);

/// \brief One thing the search tried, and what came of it: the failed attempts are why a
///        grasp was not taken (`tangle plan --explain` prints them).
struct Attempt {
  AttemptKind kind = AttemptKind::Follow;
  int arm = 0;            ///< the arm that follows, takes over, lets go or releases (space index)
  std::size_t grasp = 0;  ///< its grasp (the held one for LetGo and Finish)
  std::size_t at = 0;     ///< path state
  std::size_t reach = 0;  ///< Follow, TakeOver: where the grasp carries the object (exclusive; `at`: not even there)
  /// Follow: it carries the object past the holding grasp's reach (a candidate); the others: it worked.
  bool ok = false;
  /// Why it stopped or failed, when the space says: a follow's stop (also of one that is a
  /// candidate: where it stops farther on), the failure of the others.
  std::optional<Failure> failure;
};

/// \brief Settings of the search.
struct SearchSettings {
  Strategy strategy = Strategy::Lazy;
  double time_limit = 60.0;     ///< [s] overall
  std::size_t max_grasps = 40;  ///< deepest chain of grasps tried
  /// When no take-over works at the last followed state, also try handing over this many
  /// evenly spaced earlier states of the same transfer (0: only the last).
  std::size_t earlier_handover_points = 3;
  /// States of a transfer where the object rests (SearchSpace::restsAt) tried for putting it
  /// down and taking it again, the last ones first, spread over the transfer; after the
  /// handover points. A one-armed robot changes grasps only there.
  std::size_t put_down_points = 3;
  /// When this many take-overs have been planned since a chain last carried the object
  /// farther (0: never), the search asks `on_stall` (with the farthest state): true ends the
  /// search (NoSolution, `stalled` set: the planner tries something else, or gives up), false
  /// carries on and the count starts again. Counted in work, not seconds, so that a slower
  /// machine or build stalls where a faster one does.
  std::size_t stall_take_overs = 0;
  std::function<bool(std::size_t farthest)> on_stall;
  /// The object starts held by this arm with this grasp (index into the space's grasps):
  /// the chain begins with that hold (SearchSpace::startHeld) instead of a first take-over.
  std::optional<std::pair<int, std::size_t>> initial_hold;
  /// When set and true, the search stops as at its time limit (a person pressed Cancel, the
  /// server is shutting down); read, never written, by the search. Owned by the caller.
  const std::atomic<bool>* cancel = nullptr;
};

enum class SearchStatus { Success, NoSolution, Timeout };

/// \brief "success", "no_solution", "timeout".
const char* toString(SearchStatus status);

/// \brief The chosen chain of nodes (root first) or why there is none, and counts.
struct SearchResult {
  SearchStatus status = SearchStatus::NoSolution;
  std::string reason;
  std::vector<SearchNode> chain;  ///< root, then one node per grasp
  std::size_t backtracks = 0;     ///< dead ends left for an earlier choice
  std::size_t take_overs = 0;     ///< take-overs planned (successful or not)
  std::size_t follows = 0;        ///< followLength calls
  std::size_t pruned = 0;         ///< nodes not expanded again: the same hold failed before
  std::size_t no_let_go = 0;      ///< handover states skipped (lazy): the holding arm cannot let go there
  std::size_t farthest = 0;       ///< the farthest path state any chain carried the object to (partial progress)
  std::size_t longest_stall = 0;  ///< most take-overs planned in a row without carrying the object farther
  bool stalled = false;           ///< stopped by SearchSettings::stall_take_overs
  std::vector<Attempt> attempts;  ///< every follow, let-go check, take-over, confirmation and finish, in order
  [[nodiscard]] bool success() const { return status == SearchStatus::Success; }
};

/// \brief Greedy longest-follow depth-first search with backtracking.
SearchResult searchGrasps(SearchSpace& space, const SearchSettings& settings = {});

}  // namespace tangle::manipulation
