#include "render/scene_export.hpp"

#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <filesystem>
#include <fmt/format.h>
#include <map>

namespace tunnelsim::render {
namespace {

std::string formatFor(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  static const std::map<std::string, std::string> formats = {
      {".obj", "obj"}, {".gltf", "gltf2"}, {".glb", "glb2"}, {".ply", "ply"}, {".stl", "stl"}};
  const auto it = formats.find(ext);
  if (it == formats.end()) {
    throw SceneError(fmt::format("{}: cannot export '{}' files (use .obj, .gltf, .glb, .ply or .stl)", path, ext));
  }
  return it->second;
}

}  // namespace

void exportScene(const Scene& scene, const std::string& path) {
  const std::string format = formatFor(path);
  const size_t n_materials = scene.materials().size();
  aiScene out;  // owns everything attached below and frees it
  out.mRootNode = new aiNode("tunnel");
  out.mNumMaterials = static_cast<unsigned>(n_materials);
  out.mMaterials = new aiMaterial*[n_materials];
  out.mNumMeshes = static_cast<unsigned>(n_materials);
  out.mMeshes = new aiMesh*[n_materials];
  out.mRootNode->mNumMeshes = out.mNumMeshes;
  out.mRootNode->mMeshes = new unsigned[n_materials];
  for (size_t m = 0; m < n_materials; ++m) {
    auto* material = new aiMaterial();
    const aiString name(scene.materialNames()[m]);
    material->AddProperty(&name, AI_MATKEY_NAME);
    const float albedo = float(scene.materials()[m].albedo);
    const aiColor3D colour(albedo, albedo, albedo);
    material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
    out.mMaterials[m] = material;

    std::vector<const Vertex*> vertices;
    for (const Vertex& v : scene.vertices())
      if (v.material == int(m)) vertices.push_back(&v);
    auto* mesh = new aiMesh();
    mesh->mName = name;
    mesh->mMaterialIndex = static_cast<unsigned>(m);
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(vertices.size());
    mesh->mVertices = new aiVector3D[vertices.size()];
    mesh->mNormals = new aiVector3D[vertices.size()];
    for (size_t i = 0; i < vertices.size(); ++i) {
      const Vertex& v = *vertices[i];
      mesh->mVertices[i] = aiVector3D(v.p_world.x(), v.p_world.y(), v.p_world.z());
      mesh->mNormals[i] = aiVector3D(v.normal_world.x(), v.normal_world.y(), v.normal_world.z());
    }
    mesh->mNumFaces = static_cast<unsigned>(vertices.size() / 3);
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = new unsigned[3]{3 * f, 3 * f + 1, 3 * f + 2};
    }
    out.mMeshes[m] = mesh;
    out.mRootNode->mMeshes[m] = static_cast<unsigned>(m);
  }
  Assimp::Exporter exporter;
  if (exporter.Export(&out, format, path) != AI_SUCCESS) {
    throw SceneError(fmt::format("{}: export failed: {}", path, exporter.GetErrorString()));
  }
}

}  // namespace tunnelsim::render
