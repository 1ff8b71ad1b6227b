#pragma once
/// \file
/// \brief A split ring's pose in the numbers that say how it threads a plate (the card): the
///        two points where its centreline crosses the plate's plane, the tilt of its plane
///        about the chord between them, and where its missing arc sits. Six numbers, as many
///        as SE(3) has, but in them the passages of the ring-and-card puzzles are wide boxes
///        (a crossing in a hole, off the plate, or on the material with the gap there) where
///        SE(3)'s own coordinates make them thin sheets. The automatic builder samples and
///        walks in them.

#include <cstddef>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include "tangle/geometry/HoledPlate.h"
#include "tangle/geometry/Pose.h"
#include "tangle/geometry/SplitRing.h"
#include "tangle/scene/Scene.h"

namespace tangle::object_planning {

/// \brief A ring pose (plate frame: the plate in z = 0) whose centreline of radius `radius`
///        crosses the plate's plane at `a` and `b` (0 < |b - a| <= 2 radius, else
///        std::invalid_argument). `tilt` turns the ring's plane about the chord: pi/2 or
///        -pi/2 is square to the plate, the centre on the -z or +z side. The gap (the ring's
///        +x) sits `gap_from_a` along the circle from `a`, toward `b` for positive angles
///        (ringAngleBetween(a, b, radius) puts it at `b`); `turned_over` turns the ring half
///        a turn about its gap axis: the same space taken, the other way round.
geometry::Pose ringThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius, double tilt,
                           double gap_from_a, bool turned_over = false);

/// \brief The angle along a circle of `radius` between two of its points `a` and `b` (the short arc).
double ringAngleBetween(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius);

/// \brief Threading coordinates of a split ring against plates: a scene's plate fixtures (type
///        card), poses in the scene's reference frame, or any plates given (the object's own,
///        in its frame, when the ring is the fixture). Immutable after construction.
class RingThreading {
 public:
  /// \brief A ring pose as it threads one plate: the crossings (plate frame, ordered so that
  ///        the ring's own z turns a to b the short way round), the tilt and the gap's place
  ///        (the arguments of ringThrough, never turned over: the order of a and b says it).
  struct Threading {
    std::size_t plate = 0;
    Eigen::Vector2d a = Eigen::Vector2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    double tilt = 0.0;
    double gap_from_a = 0.0;
  };

  /// \brief A plate the ring threads: its pose in the frame the ring's poses are in.
  struct Plate {
    geometry::Pose pose;
    geometry::CardParams params;
  };

  /// \brief Against the scene's plate fixtures (type card), poses in its reference frame.
  RingThreading(const scene::Scene& scene, const geometry::RingParams& ring);
  /// \brief Against the given plates.
  RingThreading(const geometry::RingParams& ring, std::vector<Plate> plates);

  /// \brief True when the scene has no plate fixture.
  [[nodiscard]] bool empty() const { return plates_.empty(); }
  /// \brief How `pose` threads the first plate whose plane its centreline crosses, if any.
  [[nodiscard]] std::optional<Threading> threading(const geometry::Pose& pose) const;
  /// \brief The pose of a threading (the inverse of threading()).
  [[nodiscard]] geometry::Pose pose(const Threading& t) const;
  /// \brief Where the gap is: at crossing a (0), at b (1), or at neither (-1).
  [[nodiscard]] int gapAt(const Threading& t) const;
  /// \brief When `base` has its gap where it crosses a plate, `moved` (a small step from it)
  ///        rolled about its own axis so that its gap sits on the nearest crossing as before;
  ///        otherwise `moved` unchanged. A Gaussian step alone almost always takes the gap off
  ///        a 4 mm card and the wire into it; rolled back, the step follows the passage.
  [[nodiscard]] geometry::Pose keepGapOnCrossing(const geometry::Pose& base, const geometry::Pose& moved) const;
  /// \brief A pose whose crossings are drawn from the regions where a crossing can be free:
  ///        in a hole, off the plate (a band one ring radius wide), or on the material with
  ///        the gap there (at most one such); the tilt is near square to the plate more often
  ///        than not, the ring either way round.
  [[nodiscard]] geometry::Pose sample(std::mt19937& rng) const;

 private:
  [[nodiscard]] std::optional<std::pair<double, double>> crossingAngles(const Plate& plate,
                                                                        const geometry::Pose& pose) const;
  [[nodiscard]] Eigen::Vector2d crossing(const geometry::CardParams& p, int kind, std::mt19937& rng) const;

  geometry::RingParams ring_;
  std::vector<Plate> plates_;
};

}  // namespace tangle::object_planning
