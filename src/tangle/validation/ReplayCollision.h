#pragma once
/// \file
/// \brief The validator's own collision model, a second opinion beside the planner's
///        (robot::RobotCollision with the scene's contact-test plug-ins): the robot's collision
///        elements and the SRDF's disabled pairs read again from the files, placed where the
///        validator's kinematics put the links; the scene's shapes as FCL primitives, or as
///        triangle meshes the validator builds from the shapes' own parameters
///        (ReplayShapes.h), their vertices on the true surface and no facet farther than
///        `mesh_tolerance` from it. No special-purpose tests: FCL decides every pair, and a body wholly inside
///        another (which FCL's mesh tests do not see) is found by a point-inside test.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangle/geometry/Pose.h"
#include "tangle/geometry/TriangleMesh.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"
#include "tangle/validation/UrdfKinematics.h"

namespace tangle::validation {

/// \brief Two bodies in contact, by name (a link, an obstacle, or the object).
struct ReplayContact {
  std::string a, b;
};

class ReplayCollision {
 public:
  /// \brief `model` names the robot's files (its URDF's collision elements are read again
  ///        here; mesh elements use the meshes the model loaded) and its gripping arms;
  ///        `kinematics` numbers the links setLinkPoses() takes. The object starts at the
  ///        scene's origin, touchable by nothing.
  ReplayCollision(const robot::RobotModel& model, const UrdfKinematics& kinematics, const scene::Scene& scene,
                  double mesh_tolerance);
  ~ReplayCollision();
  ReplayCollision(const ReplayCollision&) = delete;
  ReplayCollision& operator=(const ReplayCollision&) = delete;

  /// \brief Every link's world pose, indexed as `kinematics` numbers them.
  void setLinkPoses(const std::vector<geometry::Pose>& poses);
  void setObjectPose(const geometry::Pose& pose);
  /// \brief The links the object may touch now (a holding or closing gripper's).
  void setObjectTouchable(const std::vector<std::string>& links);

  /// \brief The first pair in contact that may not touch, or nothing. The object's pairs with
  ///        the obstacles are not tested again while it has moved less than a gap measured at an
  ///        earlier pose (the answer is the same: it cannot have reached the obstacle). Not
  ///        const: it keeps those gaps (one ReplayCollision per thread).
  [[nodiscard]] std::optional<ReplayContact> firstContact();
  /// \brief Forgets the poses seen before (the gaps measured, the last pose's answer): the
  ///        next firstContact() tests every pair.
  void forgetPoses();
  /// \brief Separation of a link's collision bodies from the object (<= 0 touching; infinity
  ///        for a link without bodies), whatever may touch.
  [[nodiscard]] double distanceToObject(const std::string& link) const;
  /// \brief How deep the object's surface reaches into a link's primitive bodies [m]: the
  ///        largest depth of its mesh's vertices inside them (0 when none is inside). Mesh
  ///        bodies are not measured (their contact is). Not const: it keeps the object's
  ///        vertices at its pose and the links' surface samples.
  [[nodiscard]] double depthInObject(const std::string& link);
  /// \brief The mean world position of a link's bodies' centres (nothing for a link without).
  [[nodiscard]] std::optional<Eigen::Vector3d> bodyCentre(const std::string& link) const;
  /// \brief The object's mesh as the validator built it.
  [[nodiscard]] const geometry::TriangleMesh& objectMesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tangle::validation
