// libFuzzer: mesh files (STL, OBJ, COLLADA: the input's first byte picks which, the rest is the
// file) through the loader and, when one loads, into one collision and one distance query
// against a box (FCL's BVH built from it). Each loads or throws MeshIOError; no query of a
// loaded mesh fails.
#include <cmath>
#include <cstdlib>

#include "fuzz_common.h"
#include "tangle/collision/CollisionWorld.h"
#include "tangle/geometry/MeshIO.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kNames[] = {"input.stl", "input.obj", "input.dae"};
  const auto file = tangle::fuzz::writeInput(kNames[data[0] % 3], data + 1, size - 1);
  tangle::geometry::TriangleMesh mesh;
  try {
    mesh = tangle::geometry::loadMesh(file);
  } catch (const tangle::geometry::MeshIOError&) {
    return 0;
  }
  // What the loader promises: triangles of three distinct vertices, every one finite and near.
  if (mesh.triangles.empty()) std::abort();
  for (const auto& v : mesh.vertices)
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > tangle::geometry::kMaxMeshCoordinate) std::abort();
  for (const auto& t : mesh.triangles)
    for (const auto i : t)
      if (i >= mesh.vertices.size()) std::abort();
  auto world = tangle::collision::makeFclCollisionWorld();
  const auto body = world->addBody(
      "mesh", tangle::collision::Mesh{std::make_shared<const tangle::geometry::TriangleMesh>(std::move(mesh))},
      tangle::geometry::Pose::Identity());
  const auto box = world->addBody("box", tangle::collision::Box{Eigen::Vector3d(0.01, 0.02, 0.03)},
                                  tangle::geometry::Pose::Identity());
  (void)world->collide(body, box);
  (void)world->distance(body, box);
  world->setPose(box, tangle::geometry::makePose({0.5, 0.1, 0.2}, Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5)));
  if (std::isnan(world->distance(body, box).distance)) std::abort();
  return 0;
}
