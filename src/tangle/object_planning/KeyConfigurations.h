#pragma once
/// \file
/// \brief The file of start/goal pairs a person placed to grow the roadmap (Algorithm 1's
///        input), format in docs/roadmap-format.md.

#include <filesystem>
#include <string>
#include <vector>

#include "tangle/scene/Scene.h"

namespace tangle::object_planning {

/// \brief One start/goal pair, poses in the scene's reference frame.
struct KeyPair {
  std::string start_label;
  std::string goal_label;
  geometry::Pose start = geometry::Pose::Identity();
  geometry::Pose goal = geometry::Pose::Identity();
  /// The frames the ends are written in when that is not the reference frame (a goal on the
  /// table), with the poses there: the grown vertices are attached to them
  /// (RoadmapVertex::frame). Empty: the reference frame.
  std::string start_frame, goal_frame;
  geometry::Pose start_local = geometry::Pose::Identity(), goal_local = geometry::Pose::Identity();
  int line = 0;  ///< where the pair is written, for messages
  /// Written [start, goal, keep]: add the pair even when both ends already link to one
  /// component (a person's alternative route, for scenes that block the first one).
  bool keep = false;
};

/// \brief The pairs in the order a person placed them.
struct KeyConfigurations {
  std::filesystem::path file;
  std::vector<KeyPair> pairs;
};

/// \brief Reads a key-configuration file against a scene; names resolve to the file's own
///        poses first, then to the scene's. Bad input is a scene::SceneError.
KeyConfigurations loadKeyConfigurations(const std::filesystem::path& file, const scene::Scene& scene);

}  // namespace tangle::object_planning
