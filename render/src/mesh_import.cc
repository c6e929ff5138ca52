// Environment meshes through assimp (scene.h ImportMesh): the only file that includes
// assimp. OBJ, STL, glTF, PLY and the other formats assimp reads.

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <stdexcept>

#include "manikin/render/scene.h"

namespace manikin::render {

namespace {

// Appends the meshes of `node` and its children, transformed to the file's root frame.
void Collect(const aiScene* s, const aiNode* node, const aiMatrix4x4& parent, float scale,
             Mesh& out) {
  const aiMatrix4x4 X = parent * node->mTransformation;
  aiMatrix3x3 R(X);
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = s->mMeshes[node->mMeshes[k]];
    const auto base = static_cast<std::uint32_t>(out.positions.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = X * m->mVertices[v];
      out.positions.emplace_back(scale * p.x, scale * p.y, scale * p.z);
      aiVector3D n = m->HasNormals() ? R * m->mNormals[v] : aiVector3D(0, 0, 1);
      n.Normalize();
      out.normals.emplace_back(n.x, n.y, n.z);
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      out.triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) Collect(s, node->mChildren[c], X, scale, out);
}

}  // namespace

Mesh ImportMesh(const std::string& path, float scale) {
  if (!std::filesystem::exists(path)) throw std::invalid_argument(path + ": no such file");
  if (!(scale > 0)) throw std::invalid_argument(path + ": the scale must be > 0");
  Assimp::Importer importer;
  const aiScene* s =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_GenSmoothNormals | aiProcess_SortByPType);
  if (!s || !s->mRootNode || (s->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    throw std::invalid_argument(path + ": cannot read the mesh (" + importer.GetErrorString() +
                                ")");
  }
  Mesh m;
  Collect(s, s->mRootNode, aiMatrix4x4(), scale, m);
  if (m.triangles.empty()) throw std::invalid_argument(path + ": the file has no triangles");
  return m;
}

void AddMesh(SceneGeometry& geometry, const std::string& name, int body, Mesh mesh, Colour colour) {
  if (body < -1 || body >= static_cast<int>(geometry.body_names.size())) {
    throw std::invalid_argument("mesh " + name + ": body index " + std::to_string(body) +
                                " out of range");
  }
  geometry.items.push_back({name, body, static_cast<int>(geometry.meshes.size()),
                            Eigen::Isometry3f::Identity(), colour, true});
  geometry.meshes.push_back(std::move(mesh));
}

}  // namespace manikin::render
