#pragma once
/// \file
/// \brief Mesh files: loading (STL, OBJ, DAE and what else assimp reads) and export (STL, OBJ).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "tangle/geometry/TriangleMesh.h"

namespace tangle::geometry {

/// \brief Raised when a mesh file cannot be read or written; the message names the file.
class MeshIOError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief The largest coordinate a loaded mesh vertex may have [m], after scaling: beyond it a
///        number is a typo or a unit mistake (a scene spans metres, not kilometres).
inline constexpr double kMaxMeshCoordinate = 1000.0;
/// \brief The largest mesh file read [bytes] and the most triangles a mesh may have: a
///        collision mesh of a million triangles already takes seconds to load and check.
inline constexpr std::uintmax_t kMaxMeshFileBytes = 64u << 20;
inline constexpr std::size_t kMaxMeshTriangles = 1'000'000;

/// \brief Loads every mesh of a file into one triangle mesh, scaled per axis, vertices welded.
///        MeshIOError naming the file when it cannot be read, is larger than kMaxMeshFileBytes,
///        holds no triangle or more than kMaxMeshTriangles, or a vertex is not finite or lies
///        beyond kMaxMeshCoordinate (a NaN would reach the collision checks,
///        which then answer wrongly).
TriangleMesh loadMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// \brief Writes the mesh as STL (binary) or OBJ, chosen by the extension (.stl / .obj).
///        The file is written to a temporary name and renamed, so it is never half-written.
void saveMesh(const TriangleMesh& mesh, const std::filesystem::path& file);

}  // namespace tangle::geometry
