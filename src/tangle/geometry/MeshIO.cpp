#include "tangle/geometry/MeshIO.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdio>
#include <memory>
#include <system_error>

namespace tangle::geometry {
namespace {

std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void appendNode(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent, const Eigen::Vector3d& scale,
                TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[mi]];
    const auto base = static_cast<std::uint32_t>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      out.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      out.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) appendNode(scene, node->mChildren[c], transform, scale, out);
}

}  // namespace

TriangleMesh loadMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw MeshIOError("mesh " + file.string() + " is a folder, not a file");
  if (!std::filesystem::is_regular_file(file, ec)) throw MeshIOError("mesh file not found: " + file.string());
  if (const auto bytes = std::filesystem::file_size(file, ec); !ec && bytes > kMaxMeshFileBytes)
    throw MeshIOError("mesh " + file.string() + " is " + std::to_string((bytes + (1u << 20) - 1) >> 20) +
                      " MiB, more than the " + std::to_string(kMaxMeshFileBytes >> 20) +
                      " MiB a mesh file may have (simplify it)");
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    throw MeshIOError("cannot read mesh " + file.string() + ": " + importer.GetErrorString());
  TriangleMesh mesh;
  appendNode(scene, scene->mRootNode, aiMatrix4x4(), scale, mesh);
  if (mesh.triangles.empty()) throw MeshIOError("mesh " + file.string() + " holds no triangles");
  if (mesh.triangles.size() > kMaxMeshTriangles)
    throw MeshIOError("mesh " + file.string() + " has " + std::to_string(mesh.triangles.size()) +
                      " triangles, more than the " + std::to_string(kMaxMeshTriangles) +
                      " a mesh may have (simplify it)");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    if (!v.allFinite() || v.cwiseAbs().maxCoeff() > kMaxMeshCoordinate) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "vertex %zu (as read) is (%g, %g, %g) m", i, v.x(), v.y(), v.z());
      throw MeshIOError("mesh " + file.string() + ": " + buf +
                        ": every coordinate must be finite and within 1000 m of the origin (after scale)");
    }
  }
  weldVertices(mesh, 1e-9);
  if (mesh.triangles.empty())
    throw MeshIOError("mesh " + file.string() + " holds no triangles of three distinct vertices");
  return mesh;
}

void saveMesh(const TriangleMesh& mesh, const std::filesystem::path& file) {
  const std::string ext = lowerExtension(file);
  std::string format;
  if (ext == ".stl")
    format = "stlb";
  else if (ext == ".obj")
    format = "objnomtl";
  else
    throw MeshIOError("cannot write " + file.string() + ": extension must be .stl or .obj");

  // Build a one-mesh aiScene; its destructor frees what we allocate here.
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode();
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh() };
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  aiMesh* out = scene->mMeshes[0];
  out->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  out->mMaterialIndex = 0;
  out->mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  out->mVertices = new aiVector3D[mesh.vertices.size()];
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    out->mVertices[i] =
        aiVector3D(static_cast<ai_real>(v.x()), static_cast<ai_real>(v.y()), static_cast<ai_real>(v.z()));
  }
  out->mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  out->mFaces = new aiFace[mesh.triangles.size()];
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    aiFace& face = out->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3]{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
  }

  const std::filesystem::path tmp = file.string() + ".tmp";
  Assimp::Exporter exporter;
  if (exporter.Export(scene.get(), format, tmp.string()) != AI_SUCCESS) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw MeshIOError("cannot write " + file.string() + ": " + exporter.GetErrorString());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw MeshIOError("cannot write " + file.string() + ": " + ec.message());
}

}  // namespace tangle::geometry
