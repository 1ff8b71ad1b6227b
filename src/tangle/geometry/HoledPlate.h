#pragma once
/// \file
/// \brief The holed plate primitive, a plate with round holes through it (the paper's card):
///        its parameters, mesh and distance. Everything tangle knows of this shape's geometry
///        is here.

#include <Eigen/Core>
#include <vector>

#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief A circular hole through the plate, centre in the plate's x-y plane.
struct CardHole {
  Eigen::Vector2d center{0.0, 0.0};
  double radius = 0.012;
};

/// \brief A plate with circular holes. Frame: centre at the origin, width along x, height
///        along y, thickness along z.
struct CardParams {
  double width = 0.16;
  double height = 0.08;
  double thickness = 0.004;
  std::vector<CardHole> holes{{{-0.035, 0.0}, 0.012}, {{0.035, 0.0}, 0.012}};
  int boundary_segments = 16;  ///< segments per side of each hole's cell (sets the hole's polygon)
};

/// \brief Throws std::invalid_argument naming the parameter when the plate cannot be built.
void validate(const CardParams& params);

/// \brief Closed, outward-wound mesh of the plate with its holes.
TriangleMesh makeCard(const CardParams& params);

/// \brief Signed distance from `p` (plate frame) to the plate: exact for holes inside the
///        plate and apart (what validation ensures).
double signedDistance(const CardParams& plate, const Eigen::Vector3d& p) noexcept;

/// \brief The plate grown by `pad` [m] on every side (its holes shrunk by as much).
CardParams grown(const CardParams& plate, double pad);

}  // namespace tangle::geometry
