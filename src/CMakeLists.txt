# One library, one folder per layer. Lower layers never include higher ones.
add_library(tangle
  tangle/geometry/Pose.cpp
  tangle/geometry/TriangleMesh.cpp
  tangle/geometry/ProceduralMeshes.cpp
  tangle/geometry/MeshIO.cpp
  tangle/collision/AllowedCollisionMatrix.cpp
  tangle/collision/FclCollisionWorld.cpp
  tangle/collision/MotionCheck.cpp
  tangle/collision/RingPlateContact.cpp
  tangle/scene/SceneError.cpp
  tangle/scene/YamlReader.cpp
  tangle/scene/Scene.cpp
  tangle/scene/SceneLoader.cpp
)
add_library(tangle::tangle ALIAS tangle)
target_include_directories(tangle PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(tangle
  PUBLIC Eigen3::Eigen fcl yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp tangle_options)
# Eigen + FCL headers trigger warnings we do not own.
target_compile_definitions(tangle PUBLIC TANGLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
