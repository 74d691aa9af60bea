// A mesh file read with assimp exactly as OMPL.app reads it (the same post-processing flags, the node
// transforms applied from the root down, single-precision arithmetic), so that the vertex list, and
// with it getRobotCenter(), is OMPL.app's to the bit.
#pragma once

#include <filesystem>
#include <vector>

namespace tightfit::import_detail {

/// assimp's ai_real: OMPL.app's geometry is single precision.
struct Vec3f {
  float x = 0.0f, y = 0.0f, z = 0.0f;
};

/// The triangles of one mesh attached to one node (a mesh referenced by two nodes is two parts).
struct MeshPart {
  std::vector<Vec3f> corners;  ///< three per triangle, node transforms applied
  float z_lo = 0.0f, z_hi = 0.0f;  ///< height range of the corners (empty part: 0, 0)
};

struct MeshScene {
  std::string file;
  /// Every vertex assimp produced (triangles, lines and points alike), node transforms applied, in
  /// OMPL.app's order (scene::extractVertices: depth first from the root, a node's meshes in order).
  std::vector<Vec3f> vertices;
  std::vector<MeshPart> parts;  ///< one per (node, mesh) with at least one triangle, same order
  std::size_t triangles() const;
};

/// Reads `file` with assimp (aiProcess_GenNormals | Triangulate | JoinIdenticalVertices |
/// SortByPType | OptimizeGraph, OMPL.app's flags).  Any format assimp reads is accepted, as in
/// OMPL.app; COLLADA's Z_UP files come out Y-up through the root node's transform.  Throws SceneError
/// "FILE: ..." (one line) when the file is missing, unreadable, too big (SceneLimits::max_file_bytes),
/// rejected by assimp, has no mesh, or a non-finite coordinate.  O(size of the file).
MeshScene read_mesh_scene(const std::filesystem::path& file);

/// OMPL.app's scene::sceneCenter: the mean of scene.vertices, summed and divided in single precision
/// in their order.  Precondition: at least one vertex.
Vec3f mean_vertex(const MeshScene& scene);

}  // namespace tightfit::import_detail
