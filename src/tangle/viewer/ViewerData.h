#pragma once
/// \file
/// \brief What the browser viewer draws, as JSON: the scene's shapes, the robot's links, the
///        object roadmap, and a plan sampled for playback (link poses computed here by the
///        robot layer's forward kinematics, so the page needs no kinematics of its own). Also
///        the self-contained offline report (one HTML file that plays a plan with no server).
///        The JSON shapes are documented in docs/viewer.md.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tangle/collision/Shape.h"
#include "tangle/object_planning/Roadmap.h"
#include "tangle/plan/Plan.h"
#include "tangle/robot/RobotModel.h"
#include "tangle/scene/Scene.h"

namespace tangle::viewer {

/// \brief A pose as [x, y, z, qw, qx, qy, qz].
nlohmann::json poseJson(const geometry::Pose& pose);
/// \brief A pose from [x, y, z, qw, qx, qy, qz]; std::invalid_argument naming `field` when it is
///        not 7 finite numbers or the quaternion is not (close to) unit length.
geometry::Pose poseFromJson(const nlohmann::json& json, const std::string& field);

/// \brief A shape: primitives by their parameters ({"type": "box", "size": [...]}, sphere,
///        cylinder and capsule along z), everything else as a triangle mesh ("positions",
///        "indices").
nlohmann::json shapeJson(const collision::Shape& shape);

/// \brief The scene: obstacles (with world poses), the object's shape, the named object poses
///        (world), the reference frame, and the robot's links with their collision shapes posed at
///        positions `q`.
nlohmann::json sceneJson(const scene::Scene& scene, const robot::RobotModel& model, const Eigen::VectorXd& q);

/// \brief The roadmap in the world (`frame`: the reference frame's world pose): vertex poses,
///        edges, each vertex's connected component (0 = the largest) and the component sizes.
nlohmann::json roadmapJson(const object_planning::Roadmap& roadmap, const geometry::Pose& frame);

/// \brief The most frames a playback holds (ten minutes of motion at 0.05 s): a longer plan is
///        sampled more coarsely, so the answer's size is bounded whatever the plan's times say.
inline constexpr std::size_t kMaxPlaybackFrames = 12000;

/// \brief A plan sampled every `dt` seconds of motion for playback: per frame the poses of the
///        links that have shapes (the order of sceneJson's robot links), the object's pose and
///        who holds it; the grasp and release events; the object's path; the plan's stats.
///        std::invalid_argument when the plan names a variable the robot lacks.
nlohmann::json playbackJson(const plan::Plan& plan, const robot::RobotModel& model, double dt = 0.05);

/// \brief The plan's joint values at its waypoints, `{"variables", "time": [...], "q": [[...]...]}`:
///        the offline report's joint readout (online, the page reads them from the plan itself).
nlohmann::json jointsJson(const plan::Plan& plan);

/// \brief The folder of the built viewer (index.html, viewer.js): web/dist of the source tree.
std::filesystem::path defaultWebDir();

/// \brief One HTML file holding the viewer and `data` ({"scene": ..., "playback": ...,
///        "roadmap": ...}, any of them), which plays with no server. std::runtime_error when the
///        viewer in `web_dir` has not been built.
std::string offlineHtml(const nlohmann::json& data, const std::filesystem::path& web_dir = defaultWebDir());

/// \brief Writes (atomically) the offline report of `plan` for `problem`: the scene with the
///        robot at the plan's first waypoint, the playback and, when given, the roadmap.
void writePlanReport(const std::filesystem::path& file, const plan::Plan& plan, const scene::Problem& problem,
                     const robot::RobotModel& model, const object_planning::Roadmap* roadmap = nullptr,
                     const std::filesystem::path& web_dir = defaultWebDir());

}  // namespace tangle::viewer
