#pragma once
/// \file
/// \brief One call of planManipulation: its clock, the problem as planned (where the robot
///        stands may change), and the stages its algorithm is made of, each in a file of its
///        own: the object path sources (ObjectPathSources.cpp: the given path, the stored
///        roadmap, a detour, a path through a placement), the grasps (GraspSelection.cpp: those
///        that fit the hand, generated ones), the search on each path (PlanningRun.cpp) and the
///        plan's assembly, timing and validation (PlanCompletion.cpp).

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tangle/manipulation/GraspGeneration.h"
#include "tangle/manipulation/ManipulationPlanner.h"
#include "tangle/manipulation/detail/HandoverSpace.h"
#include "tangle/object_planning/RoadmapQuery.h"

namespace tangle::manipulation::detail {

/// \brief An object path to search on: level 1's answer (in the roadmap's frame) and the states
///        the holding arm carries the object to by a planned motion (a put-down, HandoverSpace).
struct ObjectPath {
  object_planning::QueryResult query;
  std::vector<std::size_t> carries;
};

class PlanningRun {
 public:
  using Clock = std::chrono::steady_clock;

  PlanningRun(const scene::Problem& asked, std::shared_ptr<const robot::RobotModel> model, const GraspSet& grasps,
              std::shared_ptr<const object_planning::Roadmap> roadmap, const ManipulationSettings& settings,
              const ProgressFn& progress);

  /// \brief The result with this status and reason, its total time measured now.
  ManipulationResult done(ManipulationStatus status, std::string reason);

  // ---- the robot (PlanningRun.cpp) ----
  /// \brief What is wrong with the robot's start (limits, collision, the hold it starts in), or nothing.
  [[nodiscard]] std::optional<std::string> badStart() const;
  /// \brief Searches where the robot stands along `object` when the problem or settings ask;
  ///        the reason when that fails as bad input.
  std::optional<std::string> placeRobot(const ObjectPath& object);
  [[nodiscard]] bool placementSearched() const { return placing_.search; }
  /// \brief After every path dead-ended where the robot stands: moves it to the next ranked
  ///        placement (true), the object paths to be tried afresh from `first`.
  bool moveToNextPlacement();

  // ---- the grasps (GraspSelection.cpp) ----
  /// \brief Leaves out the given grasps the closed hand presses too deep into the object with
  ///        (after their fingers are stopped at the object where both pads then press it), and
  ///        finds the hold the object starts in; the reason when none is left (bad input).
  std::optional<std::string> fitGrasps();
  /// \brief Grasps that close further than the object lets them get the finger value where
  ///        the hand presses the generator's squeeze, and a name of their own (kStoppedSuffix);
  ///        their new names. Not the grasp the object starts in (the problem names it).
  std::set<std::string> stopFingersAtTheObject(const std::vector<HandDepth>& depths, double limit);
  static constexpr const char* kStoppedSuffix = "_stopped";
  /// \brief A batch of grasps generated from the object's shape joins the set; false when none.
  bool addGeneratedGrasps();

  // ---- the object paths (ObjectPathSources.cpp) ----
  /// \brief The given path where it is free (else up to where it is blocked and level 1 on from
  ///        there), else the stored roadmap's; its query's status says whether there is one.
  ObjectPath firstObjectPath();
  /// \brief Level 1 asked again: a path around the stretch from `stuck` on, or nothing.
  std::optional<ObjectPath> detour(std::size_t stuck);
  /// \brief A path through a stable placement near `stuck` (the object put down there and taken
  ///        again), or nothing.
  std::optional<ObjectPath> throughPlacement(std::size_t stuck);

  // ---- the search (PlanningRun.cpp) ----
  /// \brief Level 2 on `object`: the grasp search on it, asking for what to try next when it
  ///        stalls (more grasps, another path). True when a chain of grasps was found.
  bool searchOn(const ObjectPath& object);
  /// \brief After a search on `object` that failed: what to try next (more grasps on it, another
  ///        path, the first path again where the robot stands elsewhere), `object` set to the
  ///        path to search; false when nothing is left. Notes what stopped it.
  bool tryNext(ObjectPath& object);
  /// \brief The result of the search that found nothing.
  ManipulationResult failed();

  // ---- the plan (PlanCompletion.cpp) ----
  /// \brief The plan along the chain found, timed and (settings.validate) validated.
  ManipulationResult complete();

 private:
  std::optional<object_planning::QueryResult> givenPath();
  object_planning::QueryResult storedPath(std::uint32_t seed);
  std::vector<geometry::Pose> stopsAfter(std::size_t passed) const;
  bool seen(const std::vector<geometry::Pose>& waypoints) const;
  void limitQuery(object_planning::QuerySettings& q) const;
  bool prepareNext(std::size_t stuck);
  void note(const std::string& text);
  void alsoTried(const std::string& text);
  void report(const std::string& message) const {
    if (progress_) progress_(message);
  }
  [[nodiscard]] double elapsed() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

  std::unique_lock<std::mutex> ompl_seed_lock_;  // first: held from before the seed until the run ends
  const scene::Problem& asked_;
  scene::Problem problem_;  // as planned: where the robot stands (and its torso) may be chosen
  std::shared_ptr<const robot::RobotModel> model_;
  const GraspSet& given_grasps_;
  const ManipulationSettings& settings_;
  const ProgressFn& progress_;
  Clock::time_point t0_;
  double overall_ = 0.0;  // the time limit [s]
  Clock::time_point deadline_;
  ManipulationResult result_;
  ManipulationSettings used_;  // the settings the spaces see (the follow's IK seeded)
  std::size_t max_paths_ = 1;
  bool lazy_ = true, one_arm_ = false;

  // The grasps: the set's own that fit, then generated ones.
  GraspSet all_;
  std::size_t own_grasps_ = 0, grasp_rounds_ = 0, rounds_done_ = 0;
  std::vector<bool> stopped_;        // per grasp of all_: its fingers stop at the object (written into the plan)
  std::size_t searched_grasps_ = 0;  // in the last search
  std::optional<std::pair<int, std::size_t>> initial_hold_;

  // Level 1.
  object_planning::RoadmapQuery& query();
  std::shared_ptr<const object_planning::Roadmap> roadmap_;
  std::optional<object_planning::RoadmapQuery> query_;  // made when first asked
  geometry::Pose frame_, to_frame_;
  object_planning::QuerySettings query_settings_;
  std::vector<std::vector<geometry::Pose>> tried_;  // the waypoints of each object path searched
  std::vector<geometry::Pose> path_;                // the current one, dense, world poses
  std::vector<std::size_t> carries_;                // its carried put-downs
  std::optional<ObjectPath> first_object_;
  std::size_t put_down_paths_ = 0;
  std::vector<geometry::Pose> put_down_places_;  // asked for already

  // Where the robot stands.
  RobotPlacementSettings placing_;
  RobotPlacementResult placement_;  // ranked: where else the robot may stand if level 2 dead-ends
  std::size_t placement_used_ = 0;

  // The search.
  std::unique_ptr<HandoverSpace> space_;
  SearchResult found_;
  std::optional<ObjectPath> next_;  // the path to try next, when level 1 gave another
  bool again_ = false;              // the same path again, with more grasps
  std::string history_;             // per path: how far the arms carried the object, and what stopped them
  std::string last_note_;
  std::string then_;  // what was tried during or after a path's search, noted after that path's entry
  std::vector<std::string> also_tried_;  // its parts
};

}  // namespace tangle::manipulation::detail
