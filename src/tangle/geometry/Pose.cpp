#include "tangle/geometry/Pose.h"

#include <algorithm>
#include <cmath>

namespace tangle::geometry {

Pose makePose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  Pose pose = Pose::Identity();
  pose.linear() = orientation.normalized().toRotationMatrix();
  pose.translation() = position;
  return pose;
}

Pose poseFromXyzWxyz(const std::array<double, 3>& xyz, const std::array<double, 4>& wxyz) {
  return makePose(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]), Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]));
}

Eigen::Quaterniond orientationOf(const Pose& pose) {
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return q;
}

Pose interpolate(const Pose& a, const Pose& b, double t) {
  const Eigen::Quaterniond qa(a.rotation());
  const Eigen::Quaterniond qb(b.rotation());
  return makePose((1.0 - t) * a.translation() + t * b.translation(), qa.slerp(t, qb));
}

double rotationAngle(const Pose& a, const Pose& b) {
  const Eigen::Quaterniond qa(a.rotation());
  const Eigen::Quaterniond qb(b.rotation());
  return qa.angularDistance(qb);
}

double maxPointDisplacement(const Pose& a, const Pose& b, double radius) {
  return (b.translation() - a.translation()).norm() + radius * rotationAngle(a, b);
}

}  // namespace tangle::geometry
