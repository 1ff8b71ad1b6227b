// The grasp search on scripted follow and planning results (as MoveIt Task Constructor tests
// its containers with mock stages): longest follow first, backtracking at dead ends, the two
// strategies' planning calls, failures reported as values.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "tangle/manipulation/Search.h"

using namespace tangle::manipulation;

namespace {

// A path of `states` states; follow lengths and take-over failures are scripted by (arm,
// grasp, at); anything not scripted follows 0 states. Nodes are numbered as created.
class ScriptedSpace final : public SearchSpace {
 public:
  explicit ScriptedSpace(std::size_t states, std::size_t grasps = 3, int arms = 2)
      : states_(states), grasps_(grasps), arms_(arms) {}
  void follows(int arm, std::size_t grasp, std::size_t at, std::size_t length) { lengths_[{arm, grasp, at}] = length; }
  void failsToPlan(int arm, std::size_t grasp, std::size_t at) { failing_.insert({arm, grasp, at}); }
  void cannotLetGoAt(std::size_t at) { stuck_.insert(at); }
  void restsAtState(std::size_t at) { resting_.insert(at); }
  void failsToConfirm(int arm, std::size_t grasp, std::size_t at) { unconfirmed_.insert({arm, grasp, at}); }
  std::optional<Failure> confirm(const SearchNode& n) override {
    confirmed.push_back({n.arm, n.grasp, n.at});
    if (!unconfirmed_.contains({n.arm, n.grasp, n.at})) return std::nullopt;
    return Failure::of(Action::Certify, Cause::Grazes, "scripted");
  }
  [[nodiscard]] bool restsAt(std::size_t state) const override { return resting_.contains(state); }

  [[nodiscard]] std::size_t pathStates() const override { return states_; }
  [[nodiscard]] int arms() const override { return arms_; }
  [[nodiscard]] std::size_t grasps() const override { return grasps_; }
  std::size_t followLength(const SearchNode&, int arm, std::size_t grasp, std::size_t at) override {
    followed.insert(at);
    const auto it = lengths_.find({arm, grasp, at});
    return it == lengths_.end() ? 0 : it->second;
  }
  std::optional<Failure> checkLetGo(const SearchNode&, std::size_t at) override {
    if (!stuck_.contains(at)) return std::nullopt;
    Failure why = Failure::of(Action::LetGo, Cause::FingersBlocked, "scripted: cannot let go at " + std::to_string(at));
    why.state = at;
    return why;
  }
  TakeOverResult takeOver(const SearchNode& from, const Candidate& c) override {
    planned.push_back({c.arm, c.grasp, c.at});
    Failure why = Failure::of(Action::Approach, Cause::NoMotion,
                              "scripted: arm " + std::to_string(c.arm) + " grasp " + std::to_string(c.grasp) +
                                  " fails at " + std::to_string(c.at));
    if (failing_.contains({c.arm, c.grasp, c.at})) return TakeOverResult::failed(why);
    if (from.arm >= 0 && stuck_.contains(c.at)) {  // the old arm cannot let go
      why.action = Action::Release;
      why.role = Role::Holder;
      return TakeOverResult::failed(why);
    }
    return TakeOverResult::to(++nodes_);
  }
  std::optional<Failure> followFailure(const SearchNode&, int arm, std::size_t grasp, std::size_t at) const override {
    const auto it = lengths_.find({arm, grasp, at});
    Failure why = Failure::of(Action::Follow, Cause::Unreachable, it != lengths_.end() ? "scripted" : "not scripted");
    why.state = at + (it != lengths_.end() ? it->second : 0);
    return why;
  }
  std::optional<Failure> finish(const SearchNode&) override {
    ++finished;
    return std::nullopt;
  }
  std::optional<std::pair<std::size_t, std::size_t>> startHeld(int arm, std::size_t grasp) override {
    started_held.emplace_back(arm, grasp);
    if (!can_start_held) return std::nullopt;
    return std::make_pair(++nodes_, followLength(SearchNode{}, arm, grasp, 0));
  }
  std::vector<std::pair<int, std::size_t>> started_held;
  bool can_start_held = true;

  std::vector<std::tuple<int, std::size_t, std::size_t>> planned, confirmed;
  std::set<std::size_t> followed;  // states where a follow was measured
  int finished = 0;

 private:
  std::size_t states_, grasps_;
  int arms_;
  std::set<std::size_t> resting_;
  std::set<std::tuple<int, std::size_t, std::size_t>> unconfirmed_;
  std::map<std::tuple<int, std::size_t, std::size_t>, std::size_t> lengths_;
  std::set<std::tuple<int, std::size_t, std::size_t>> failing_;
  std::set<std::size_t> stuck_;
  std::size_t nodes_ = 0;
};

std::vector<std::tuple<int, std::size_t, std::size_t>> holds(const SearchResult& r) {
  std::vector<std::tuple<int, std::size_t, std::size_t>> out;
  for (std::size_t i = 1; i < r.chain.size(); ++i) out.emplace_back(r.chain[i].arm, r.chain[i].grasp, r.chain[i].at);
  return out;
}

SearchSettings noEarlierPoints(Strategy s = Strategy::Lazy) {
  SearchSettings settings;
  settings.strategy = s;
  settings.earlier_handover_points = 0;
  return settings;
}

}  // namespace

TEST(Search, OneGraspThatFollowsToTheEndIsAPlan) {
  ScriptedSpace space(10);
  space.follows(1, 2, 0, 10);
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{1, 2, 0}}));
  EXPECT_EQ(space.finished, 1);
  EXPECT_EQ(r.backtracks, 0u);
}

TEST(Search, TriesTheLongestFollowFirstAndHandsOverAtItsLastState) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 5);
  space.follows(0, 1, 0, 8);   // the longest: chosen first
  space.follows(1, 0, 7, 13);  // hands over at state 7, the last one grasp 1 reached
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 1, 0}, {1, 0, 7}}));
  EXPECT_EQ(space.planned.front(), std::make_tuple(0, std::size_t{1}, std::size_t{0}));
}

TEST(Search, BacktracksFromADeadEndToTheNextEarlierChoice) {
  ScriptedSpace space(20);
  space.follows(0, 1, 0, 10);  // longest, but nothing takes over at state 9: a dead end
  space.follows(0, 0, 0, 6);   // second choice
  space.follows(1, 2, 5, 15);  // which the other arm continues to the goal
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 0, 0}, {1, 2, 5}}));
  EXPECT_EQ(r.backtracks, 1u);
}

TEST(Search, AFailedTakeOverMovesOnToTheNextCandidate) {
  ScriptedSpace space(12);
  space.follows(0, 0, 0, 12);
  space.follows(1, 0, 0, 12);
  space.failsToPlan(0, 0, 0);
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{1, 0, 0}}));
  EXPECT_EQ(r.backtracks, 0u) << "a failed plan is not a dead end below a choice";
}

// Every attempt is kept, in order, with the space's reason when it failed: each follow asked
// (what it carries, whether it progresses), the failed take-over and the one that worked, the
// let-go check where the holding arm is stuck, the release at the goal.
TEST(Search, EveryAttemptIsKeptWithTheSpacesReason) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 10);
  space.follows(0, 1, 0, 10);
  space.failsToPlan(0, 0, 0);  // the first take-over fails, the second works
  space.follows(1, 0, 9, 11);
  space.cannotLetGoAt(9);      // arm 0 is stuck at its last state
  space.follows(1, 2, 6, 14);  // an earlier point: arm 1 takes it to the goal
  SearchSettings settings;
  settings.earlier_handover_points = 2;  // 9, then 6 and 3
  const auto r = searchGrasps(space, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  std::size_t follows = 0;
  std::vector<std::tuple<AttemptKind, int, std::size_t, std::size_t, bool>> others;
  std::vector<std::string> reasons;
  for (const auto& a : r.attempts) {
    if (a.kind == AttemptKind::Follow) {
      ++follows;
      ASSERT_TRUE(a.failure.has_value());
      EXPECT_EQ(a.failure->detail, a.reach > a.at ? "scripted" : "not scripted")
          << a.arm << " " << a.grasp << " " << a.at;
      EXPECT_EQ(a.failure->state, a.reach) << "a follow stops at the state it does not reach";
      EXPECT_EQ(a.ok, a.reach > a.at) << "every scripted follow here carries past the holder's reach";
      continue;
    }
    others.emplace_back(a.kind, a.arm, a.grasp, a.at, a.ok);
    EXPECT_EQ(a.failure.has_value(), !a.ok);
    reasons.push_back(a.failure ? a.failure->detail : std::string());
    if (a.kind == AttemptKind::LetGo) {
      EXPECT_EQ(a.failure->action, Action::LetGo);
      EXPECT_EQ(a.failure->state, a.at);
    }
  }
  EXPECT_EQ(follows, r.follows);
  EXPECT_FALSE(std::any_of(r.attempts.begin(), r.attempts.end(), [](const Attempt& a) {
    return a.kind == AttemptKind::Follow && a.at == 9;
  })) << "no follow where the holding arm cannot let go";
  const std::vector<std::tuple<AttemptKind, int, std::size_t, std::size_t, bool>> expected{
      {AttemptKind::TakeOver, 0, 0, 0, false},
      {AttemptKind::TakeOver, 0, 1, 0, true},
      {AttemptKind::LetGo, 0, 1, 9, false},
      {AttemptKind::TakeOver, 1, 2, 6, true},
      {AttemptKind::Finish, 1, 2, 19, true}};
  EXPECT_EQ(others, expected);
  EXPECT_EQ(reasons, (std::vector<std::string>{"scripted: arm 0 grasp 0 fails at 0", "", "scripted: cannot let go at 9",
                                               "", ""}));
  EXPECT_STREQ(toString(AttemptKind::LetGo), "let_go");
}

TEST(Search, OnlyGraspsThatCarryPastTheOldReachAreCandidates) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 10);
  space.follows(1, 0, 9, 1);  // reaches state 9 only: no progress, never tried
  space.follows(1, 1, 9, 11);
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success());
  for (const auto& p : space.planned) EXPECT_NE(p, std::make_tuple(1, std::size_t{0}, std::size_t{9}));
}

TEST(Search, HandsOverEarlierWhenNothingWorksAtTheLastState) {
  ScriptedSpace space(30);
  space.follows(0, 0, 0, 21);   // reaches state 20; nobody can take it there
  space.follows(1, 1, 10, 20);  // but at state 10 the other arm can, to the goal
  SearchSettings settings;
  settings.earlier_handover_points = 1;  // tries state 20, then state 10
  const auto r = searchGrasps(space, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 0, 0}, {1, 1, 10}}));
}

TEST(Search, PaperPlansEveryCandidateLazyOnlyTheChosenOne) {
  auto script = [](ScriptedSpace& s) {
    for (std::size_t g = 0; g < 3; ++g) {
      s.follows(0, g, 0, 4 + g);
      s.follows(1, g, 0, 3 + g);
    }
    // After arm 0 grasp 2 (reach 6): grasps 1 and 2 carry on; grasp 0 holds but gets nowhere.
    s.follows(1, 0, 5, 1);
    for (std::size_t g = 1; g < 3; ++g) s.follows(1, g, 5, 15);
  };
  ScriptedSpace lazy(20), paper(20);
  script(lazy);
  script(paper);
  const auto rl = searchGrasps(lazy, noEarlierPoints(Strategy::Lazy));
  const auto rp = searchGrasps(paper, noEarlierPoints(Strategy::Paper));
  ASSERT_TRUE(rl.success());
  ASSERT_TRUE(rp.success());
  EXPECT_EQ(holds(rl), holds(rp)) << "both choose the longest follow";
  EXPECT_EQ(lazy.planned.size(), 2u);
  EXPECT_EQ(paper.planned.size(), 6u + 3u) << "all six first grasps, then all three that hold, progress or not";
}

TEST(Search, LazySkipsAHandoverStateWhereTheHoldingArmCannotLetGo) {
  // Arm 0 carries to state 9; at 9 it cannot let go, at 6 (an earlier point) it can.
  auto script = [](ScriptedSpace& s) {
    s.follows(0, 0, 0, 10);
    for (std::size_t g = 0; g < 3; ++g) s.follows(1, g, 9, 11);
    s.follows(1, 1, 6, 14);
    s.cannotLetGoAt(9);
  };
  SearchSettings settings;
  settings.earlier_handover_points = 2;  // 9, then 6 and 3
  ScriptedSpace lazy(20), paper(20);
  script(lazy);
  script(paper);
  settings.strategy = Strategy::Lazy;
  const auto rl = searchGrasps(lazy, settings);
  settings.strategy = Strategy::Paper;
  const auto rp = searchGrasps(paper, settings);
  ASSERT_TRUE(rl.success()) << rl.reason;
  ASSERT_TRUE(rp.success()) << rp.reason;
  const std::vector<std::tuple<int, std::size_t, std::size_t>> expected{{0, 0, 0}, {1, 1, 6}};
  EXPECT_EQ(holds(rl), expected);
  EXPECT_EQ(holds(rp), expected);
  EXPECT_EQ(rl.no_let_go, 1u);
  EXPECT_FALSE(lazy.followed.contains(9)) << "lazy follows no grasp where the old arm is stuck";
  EXPECT_TRUE(paper.followed.contains(9));
  EXPECT_EQ(lazy.planned.size(), 1u + 1u) << "the first grasp, then the one at 6";
  EXPECT_EQ(paper.planned.size(), 1u + 3u + 1u) << "paper also plans the three at 9 that fail";
}

TEST(Search, NoSequenceIsAValueWithAReason) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 5);
  const auto r = searchGrasps(space, noEarlierPoints());
  EXPECT_EQ(r.status, SearchStatus::NoSolution);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_TRUE(r.chain.empty());
}

TEST(Search, ATimeLimitStopsTheSearch) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 20);
  SearchSettings settings;
  settings.time_limit = 0.0;
  const auto r = searchGrasps(space, settings);
  EXPECT_EQ(r.status, SearchStatus::Timeout);
}

TEST(Search, StrategyNames) {
  EXPECT_EQ(strategyFromString("lazy"), Strategy::Lazy);
  EXPECT_EQ(strategyFromString("paper"), Strategy::Paper);
  EXPECT_FALSE(strategyFromString("fast").has_value());
}

// A cancel flag stops the search as its time limit would, and says it was cancelled.
TEST(Search, ACancelFlagStopsTheSearch) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 20);
  std::atomic<bool> cancel{true};
  SearchSettings settings;
  settings.cancel = &cancel;
  const auto r = searchGrasps(space, settings);
  EXPECT_EQ(r.status, SearchStatus::Timeout);
  EXPECT_NE(r.reason.find("cancelled"), std::string::npos) << r.reason;
  cancel = false;
  EXPECT_TRUE(searchGrasps(space, settings).success());
}

// A stall (so many take-overs in a row without carrying the object farther: work, not time)
// asks the caller: true ends the search (stalled, so that the planner tries something else or
// gives up), false lets it go on (and asks again at the next stall).
TEST(Search, AStallAsksOnceAndEndsOnlyWhenThereIsSomethingElse) {
  for (const std::size_t stall : {std::size_t{0}, std::size_t{3}}) {
    for (const bool give_up : {true, false}) {
      // Six first grasps reach the goal; the first five (longest first, stable) fail to plan.
      ScriptedSpace space(20);
      for (int arm = 0; arm < 2; ++arm)
        for (std::size_t g = 0; g < 3; ++g) {
          space.follows(arm, g, 0, 20);
          if (arm == 0 || g < 2) space.failsToPlan(arm, g, 0);
        }
      int asked = 0;
      SearchSettings settings;
      settings.stall_take_overs = stall;
      settings.on_stall = [&](std::size_t farthest) {
        ++asked;
        EXPECT_EQ(farthest, 0u);
        return give_up;
      };
      const auto r = searchGrasps(space, settings);
      if (stall == 0) {  // never asked
        EXPECT_EQ(asked, 0);
        EXPECT_TRUE(r.success()) << r.reason;
        EXPECT_EQ(r.longest_stall, 6u);
        continue;
      }
      EXPECT_EQ(asked, 1);  // after the third failed take-over
      if (give_up) {
        EXPECT_EQ(r.status, SearchStatus::NoSolution);
        EXPECT_TRUE(r.stalled);
        EXPECT_EQ(r.take_overs, 3u);
        EXPECT_NE(r.reason.find("stalled"), std::string::npos) << r.reason;
        EXPECT_NE(r.reason.find("3 take-overs"), std::string::npos) << r.reason;
      } else {
        EXPECT_TRUE(r.success()) << r.reason;
        EXPECT_FALSE(r.stalled);
        EXPECT_EQ(r.take_overs, 6u);
        EXPECT_EQ(r.longest_stall, 3u);  // the count started again at the stall
      }
    }
  }
}

TEST(Search, OneArmChangesGraspsByPuttingTheObjectDownWhereItRests) {
  ScriptedSpace space(30, 3, /*arms=*/1);
  space.follows(0, 0, 0, 12);  // carries the object to state 11 and no farther
  space.restsAtState(6);       // where it rests on the way (a table under it)
  space.follows(0, 2, 6, 24);  // the same arm, another grasp, from there to the goal
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 0, 0}, {0, 2, 6}}));
}

TEST(Search, OneArmWithNowhereToPutTheObjectDownDeadEnds) {
  ScriptedSpace space(30, 3, /*arms=*/1);
  space.follows(0, 0, 0, 12);
  space.follows(0, 2, 6, 24);  // would carry it on, but the object cannot be left at state 6
  const auto r = searchGrasps(space, noEarlierPoints());
  EXPECT_EQ(r.status, SearchStatus::NoSolution);
  EXPECT_EQ(space.followed, (std::set<std::size_t>{0}));  // no handover points with one arm
}

TEST(Search, APlacementJustPastTheReachIsCarriedTo) {
  // The hold reaches state 9; state 10 is a placement (level 1's path through it begins there).
  ScriptedSpace space(30, 3, /*arms=*/1);
  space.follows(0, 1, 0, 10);
  space.restsAtState(10);
  space.follows(0, 0, 10, 20);
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 1, 0}, {0, 0, 10}}));
}

TEST(Search, TwoArmsHandOverBeforeTheyPutTheObjectDown) {
  ScriptedSpace space(30);
  space.follows(0, 0, 0, 12);
  space.restsAtState(6);
  space.follows(1, 1, 11, 19);  // a handover at the last state reaches the goal
  space.follows(0, 2, 6, 24);   // so does a put-down, but it is tried only after
  const auto r = searchGrasps(space, noEarlierPoints());
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 0, 0}, {1, 1, 11}}));
  EXPECT_FALSE(space.followed.contains(6));
}

TEST(Search, ThePaperStrategyConfirmsOnlyTheTakeOversItFollows) {
  ScriptedSpace space(20);
  space.follows(0, 0, 0, 20);  // the longest: planned, then not confirmed (a graze found late)
  space.follows(0, 1, 0, 20);
  space.follows(1, 2, 0, 5);  // planned (it holds), never followed: never confirmed
  space.failsToConfirm(0, 0, 0);
  const auto r = searchGrasps(space, noEarlierPoints(Strategy::Paper));
  ASSERT_TRUE(r.success()) << r.reason;
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 1, 0}}));
  EXPECT_EQ(space.planned.size(), 3u);
  EXPECT_EQ(space.confirmed, (std::vector<std::tuple<int, std::size_t, std::size_t>>{{0, 0, 0}, {0, 1, 0}}));
}

TEST(Search, AnInitialHoldIsTheChainsFirstNodeAndNoTakeOverAtTheStart) {
  // The object starts held by arm 1 with grasp 2, which carries it to state 6 of 10; arm 0 takes
  // it there with grasp 0 to the end. Arm 0's grasp 1 would carry it from the start all the
  // way, but nobody takes the object at the start: it is held already.
  ScriptedSpace space(10);
  space.follows(1, 2, 0, 7);
  space.follows(0, 1, 0, 10);
  space.follows(0, 0, 6, 4);
  auto settings = noEarlierPoints();
  settings.initial_hold = std::make_pair(1, std::size_t{2});
  const auto r = searchGrasps(space, settings);
  ASSERT_TRUE(r.success()) << r.reason;
  ASSERT_EQ(space.started_held.size(), 1u);
  EXPECT_EQ(holds(r), (std::vector<std::tuple<int, std::size_t, std::size_t>>{{1, 2, 0}, {0, 0, 6}}));
  for (const auto& p : space.planned) EXPECT_NE(std::get<2>(p), 0u) << "a take-over was planned at the start";
  // A hold that cannot carry the object at all, or a space that cannot start held: no solution, said why.
  ScriptedSpace none(10);
  const auto stuck = searchGrasps(none, settings);
  EXPECT_EQ(stuck.status, SearchStatus::NoSolution);
  EXPECT_NE(stuck.reason.find("cannot carry it"), std::string::npos) << stuck.reason;
  ScriptedSpace refuses(10);
  refuses.follows(1, 2, 0, 7);
  refuses.can_start_held = false;
  EXPECT_NE(searchGrasps(refuses, settings).reason.find("tuck"), std::string::npos);
  settings.initial_hold = std::make_pair(5, std::size_t{0});
  EXPECT_THROW(searchGrasps(space, settings), std::invalid_argument);
}
