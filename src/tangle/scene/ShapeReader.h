#pragma once
/// \file
/// \brief Reads a shape of a scene file (`shape: {type: ...}`) into its collision shape;
///        internal to the scene loader (not installed).

#include "tangle/scene/Scene.h"
#include "tangle/scene/YamlReader.h"

namespace tangle::scene {

/// \brief The shape the field describes, its parameters checked (SceneError naming the field).
ShapeSpec readShape(const YamlField& f);

}  // namespace tangle::scene
