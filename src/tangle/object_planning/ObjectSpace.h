#pragma once
/// \file
/// \brief Level 1's configuration space: the object as a free-flying rigid body in SE(3)
///        among the obstacles, in the scene's reference frame (a fixture's), on OMPL.

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <memory>

#include "tangle/collision/MotionCheck.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/scene/Scene.h"

namespace tangle::object_planning {

/// \brief Settings of the object's space.
struct ObjectSpaceSettings {
  /// Largest distance any point of the object moves between two checked states [m].
  double resolution = 0.002;
  /// Margin of the position bounds around the fixtures and the named poses [m].
  double bounds_margin = 0.15;
  /// Largest rotation of one straight motion [rad]. Near 180 deg the shortest rotation is
  /// not unique, so a "straight" motion would mean different motions to different readers.
  double max_rotation = 2.0943951023931953;  // 120 deg
};

/// \brief Which obstacles an object space checks against.
enum class Obstacles {
  All,          ///< the whole scene
  Fixtures,     ///< the roadmap's reference geometry (the fixtures)
  NonFixtures,  ///< everything else: what a stored roadmap's edges are re-checked against
};

/// \brief The object in SE(3) with validity and motion checks from the collision layer.
///        Poses are in the reference frame. Holds a collision world as scratch, so one
///        ObjectSpace serves one thread: the checks, which move the object in it, are not const.
class ObjectSpace {
 public:
  ObjectSpace(const scene::Scene& scene, Obstacles obstacles, ObjectSpaceSettings settings = {});
  ~ObjectSpace();
  ObjectSpace(const ObjectSpace&) = delete;
  ObjectSpace& operator=(const ObjectSpace&) = delete;

  /// \brief OMPL's view: SE(3) with bounds, our validity checker and motion validator.
  [[nodiscard]] const ompl::base::SpaceInformationPtr& spaceInformation() const { return si_; }
  [[nodiscard]] const ObjectSpaceSettings& settings() const { return settings_; }
  /// \brief World pose of the reference frame (its obstacle's pose).
  [[nodiscard]] const geometry::Pose& frame() const { return frame_; }
  /// \brief Radius of the object about its origin; weighs rotation in the metric.
  [[nodiscard]] double objectRadius() const { return radius_; }
  /// \brief Whether the space checks any obstacle at all.
  [[nodiscard]] bool hasObstacles() const { return obstacle_count_ > 0; }

  /// \brief Upper bound on the travel of any object point from a to b [m]: |dt| + radius * angle.
  [[nodiscard]] double distance(const geometry::Pose& a, const geometry::Pose& b) const;
  /// \brief True when the object at `pose` touches no obstacle.
  [[nodiscard]] bool isValid(const geometry::Pose& pose);
  /// \brief Name of the obstacle the object touches at `pose`, empty when free.
  [[nodiscard]] std::string contactAt(const geometry::Pose& pose);
  /// \brief Checks the straight motion at the resolution.
  [[nodiscard]] collision::MotionCheckResult checkMotion(const geometry::Pose& a, const geometry::Pose& b);
  /// \brief Checks the straight motion at another resolution [m], e.g. finer, to certify an
  ///        edge that the usual resolution passed (a discrete check can step over a graze).
  [[nodiscard]] collision::MotionCheckResult checkMotion(const geometry::Pose& a, const geometry::Pose& b,
                                                         double resolution);
  /// \brief Whether the pose lies within the space's bounds.
  [[nodiscard]] bool inBounds(const geometry::Pose& pose) const;

  void toState(const geometry::Pose& pose, ompl::base::State* state) const;
  [[nodiscard]] geometry::Pose toPose(const ompl::base::State* state) const;

  /// \brief Counters for statistics.
  [[nodiscard]] std::size_t stateChecks() const { return state_checks_; }

 private:
  ObjectSpaceSettings settings_;
  geometry::Pose frame_;
  double radius_ = 0.0;
  std::size_t obstacle_count_ = 0;
  std::unique_ptr<collision::CollisionWorld> world_;  // scratch: poses change on every check
  collision::BodyId object_ = 0;
  std::shared_ptr<ompl::base::SE3StateSpace> space_;
  ompl::base::SpaceInformationPtr si_;
  std::size_t state_checks_ = 0;
};

}  // namespace tangle::object_planning

namespace tangle::object_planning {

/// \brief A fingerprint (hex) of the shapes a roadmap is validated against: the object's,
///        every fixture's (by name), and the resolution. Poses are compared apart, within a
///        tolerance (fixturePoses, sameFixturePoses): files round numbers.
std::string geometryFingerprint(const scene::Scene& scene, double resolution);

/// \brief A fingerprint (hex) of the object's shape alone: a roadmap of another object is
///        refused, one whose fixtures changed is revalidated (fitRoadmap).
std::string objectFingerprint(const scene::Scene& scene);

/// \brief The fixtures' poses relative to the reference frame, sorted by name.
std::vector<FixturePose> fixturePoses(const scene::Scene& scene);

/// \brief Empty when both lists hold the same fixtures within 1e-5 m and 1e-4 rad; otherwise
///        a sentence naming the first fixture that differs.
std::string fixtureDifference(const std::vector<FixturePose>& stored, const std::vector<FixturePose>& current);

}  // namespace tangle::object_planning
