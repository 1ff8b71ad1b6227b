#pragma once
/// \file
/// \brief Reading scene and problem files (format: docs/scene-format.md). Every bad input
///        is one SceneError naming file, field and line.

#include <filesystem>
#include <memory>

#include "tangle/scene/Scene.h"
#include "tangle/scene/SceneError.h"

namespace tangle::scene {

/// \brief Current versions of the file formats.
inline constexpr int kSceneFormatVersion = 1;
inline constexpr int kProblemFormatVersion = 1;

/// \brief Loads and validates a scene file.
std::shared_ptr<const Scene> loadScene(const std::filesystem::path& file);

/// \brief Loads a problem file and the scene it names (or `scene_override`, for the same
///        task in a changed scene: named poses resolve in that scene); checks that start and
///        goal are collision-free among the obstacles.
Problem loadProblem(const std::filesystem::path& file, const std::filesystem::path& scene_override = {});

}  // namespace tangle::scene
