#pragma once
/// \file
/// \brief Resting on a horizontal support (the world's z up): the contact points of a posed
///        mesh, the polygon they span and whether the centre of mass stands over it. What
///        putting an object down needs, and what the validator checks of an object left alone.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"
#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief The centre of mass of a mesh of uniform density: the volume's centroid for a closed
///        mesh, else the surface's (a thin shell).
Eigen::Vector3d centreOfMass(const TriangleMesh& mesh);

/// \brief The convex hull of points in the plane, counter-clockwise, without collinear points.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

/// \brief How far `p` lies inside the convex counter-clockwise polygon (the distance to its
///        nearest edge), negative outside; -infinity for fewer than three corners.
double depthInside(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// \brief A horizontal support face: a rectangle at height `z`, centred at `centre` (x, y),
///        its half sides `half` along its own x axis turned `yaw` about the vertical.
struct SupportFace {
  std::string name;  ///< the obstacle it belongs to
  double z = 0.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  /// \brief Whether the point's (x, y) is on the face, at least `margin` inside its edges.
  [[nodiscard]] bool covers(const Eigen::Vector2d& p, double margin = 0.0) const;
  /// \brief The part of a convex polygon (counter-clockwise, world x, y) on the face.
  [[nodiscard]] std::vector<Eigen::Vector2d> clip(std::vector<Eigen::Vector2d> polygon) const;
};

/// \brief The upward faces of a box placed at `pose` (size: full sides), if one of its axes is
///        vertical within `tolerance` [rad]; else nothing.
std::optional<SupportFace> topFace(const std::string& name, const Eigen::Vector3d& size, const Pose& pose,
                                   double tolerance = 1e-3);

/// \brief How a posed mesh rests on a face.
struct Resting {
  bool stable = false;
  std::string reason;        ///< why not, for people
  double gap = 0.0;          ///< [m] the lowest point over the face (negative: into it)
  std::size_t contacts = 0;  ///< vertices within the contact tolerance of the lowest, over the face
  double margin = 0.0;       ///< [m] the centre of mass inside the contacts' polygon cut to the face
};

/// \brief Whether `mesh` at `pose` rests on `face`: its lowest point within [-contact_tolerance,
///        max_gap] of the face, and its centre of mass (`com`, mesh frame) over the polygon of
///        the vertices within `contact_tolerance` of the lowest, cut to the face, at least
///        `min_margin` inside it.
Resting restingOn(const TriangleMesh& mesh, const Eigen::Vector3d& com, const Pose& pose, const SupportFace& face,
                  double max_gap, double contact_tolerance, double min_margin);

}  // namespace tangle::geometry
