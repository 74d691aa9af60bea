// Mesh files through assimp, the importer OMPL.app itself uses.
#include "import/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <string>
#include <sys/stat.h>

#include "detail/scene_input.hpp"
#include "tightfit/scene.hpp"

namespace tightfit::import_detail {
namespace {

// OMPL.app's RigidBodyGeometry::addRobotMesh / addEnvironmentMesh.
constexpr unsigned kOmplappFlags = aiProcess_GenNormals | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                   aiProcess_SortByPType | aiProcess_OptimizeGraph;

Vec3f to_vec(const aiVector3D& v) { return {v.x, v.y, v.z}; }

bool finite(const aiVector3D& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_file(const std::string& file) {
  detail::check_input_file(file);
  struct stat st {};
  if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) && st.st_size == 0)
    throw SceneError(file + ": empty file");
}

/// scene::extractVerticesAux and extractTrianglesAux of OMPL.app in one walk: the same transform
/// product (parent * child, in single precision) applied to the same vertices in the same order.
void walk(const aiScene& scene, const aiNode& node, aiMatrix4x4 transform, MeshScene& out) {
  transform *= node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      if (!finite(p)) throw SceneError(out.file + ": vertex " + std::to_string(v) + " of mesh \"" + mesh.mName.C_Str() + "\" is not finite");
      out.vertices.push_back(to_vec(p));
    }
    MeshPart part;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // lines and points: no area (OMPL.app skips them too)
      for (unsigned k = 0; k < 3; ++k) part.corners.push_back(to_vec(transform * mesh.mVertices[face.mIndices[k]]));
    }
    if (part.corners.empty()) continue;
    part.z_lo = part.z_hi = part.corners.front().z;
    for (const Vec3f& c : part.corners) {
      part.z_lo = std::min(part.z_lo, c.z);
      part.z_hi = std::max(part.z_hi, c.z);
    }
    out.parts.push_back(std::move(part));
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) walk(scene, *node.mChildren[c], transform, out);
}

}  // namespace

std::size_t MeshScene::triangles() const {
  std::size_t n = 0;
  for (const MeshPart& p : parts) n += p.corners.size() / 3;
  return n;
}

MeshScene read_mesh_scene(const std::filesystem::path& path) {
  MeshScene out;
  out.file = path.string();
  check_file(out.file);
  Assimp::Importer importer;
  // Without meshes assimp would make a skeleton mesh of the node tree, for display; here that would
  // be made-up geometry.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, true);
  // Read, then post-process: what ReadFile(file, flags) does in one call (assimp's Importer runs the
  // same steps in the same order), with the check for meshes in between -- OptimizeGraph on a scene
  // without meshes fails and leaks (assimp 5.2).
  const aiScene* scene = importer.ReadFile(out.file.c_str(), 0);
  if (scene != nullptr && (!scene->HasMeshes() || scene->mRootNode == nullptr))
    throw SceneError(out.file + ": no mesh in the file");
  if (scene != nullptr) scene = importer.ApplyPostProcessing(kOmplappFlags);
  if (scene == nullptr) {
    std::string why = importer.GetErrorString();
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    throw SceneError(out.file + ": assimp cannot import it: " + why);
  }
  if (!scene->HasMeshes() || scene->mRootNode == nullptr) throw SceneError(out.file + ": no mesh in the file");
  walk(*scene, *scene->mRootNode, aiMatrix4x4(), out);
  if (out.vertices.empty()) throw SceneError(out.file + ": no vertex in the file's node tree");
  return out;
}

Vec3f mean_vertex(const MeshScene& scene) {
  aiVector3D c(0.0f, 0.0f, 0.0f);
  for (const Vec3f& v : scene.vertices) c += aiVector3D(v.x, v.y, v.z);
  c /= static_cast<float>(scene.vertices.size());
  return to_vec(c);
}

}  // namespace tightfit::import_detail
