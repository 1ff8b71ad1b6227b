#pragma once
/// \file
/// \brief SE(3) poses on Eigen, with the file conventions of the project (quaternions w,x,y,z).

#include <Eigen/Geometry>
#include <array>

namespace tangle::geometry {

/// \brief A rigid transform in SE(3). Units: metres.
using Pose = Eigen::Isometry3d;

/// \brief Builds a pose from a translation and a (normalised) rotation.
Pose makePose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

/// \brief Builds a pose from x,y,z and a quaternion given as w,x,y,z (the file order).
Pose poseFromXyzWxyz(const std::array<double, 3>& xyz, const std::array<double, 4>& wxyz);

/// \brief The quaternion of a pose, normalised, with w >= 0 (one canonical sign).
Eigen::Quaterniond orientationOf(const Pose& pose);

/// \brief Interpolates two poses: linear in translation, slerp in rotation; t in [0, 1].
Pose interpolate(const Pose& a, const Pose& b, double t);

/// \brief Rotation angle (radians, in [0, pi]) of a.inverse() * b.
double rotationAngle(const Pose& a, const Pose& b);

/// \brief Upper bound on how far any point within `radius` of the body origin moves
///        along the straight motion a -> b (translation plus arc of the rotation).
double maxPointDisplacement(const Pose& a, const Pose& b, double radius);

}  // namespace tangle::geometry
