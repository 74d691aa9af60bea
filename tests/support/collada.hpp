// Small COLLADA files written by the tests of the OMPL.app importer (OMPL.app's own files stay out of
// the repository): meshes with node transforms, in a Z_UP or a Y_UP document, and extruded outlines
// such as OMPL.app's planar problems are made of.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "tightfit/geometry.hpp"

namespace tightfit_support {

enum class UpAxis { y_up, z_up };

using Matrix4 = std::array<double, 16>;  ///< row-major, as COLLADA's <matrix> lists it

inline constexpr Matrix4 kIdentity = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

/// A translation by (x, y, z) after the rotation by `turns` quarter turns about the axis `axis`
/// (0 = x, 1 = y, 2 = z), in the file's coordinates.
inline Matrix4 node_matrix(int axis, int turns, double x, double y, double z) {
  const int c[4] = {1, 0, -1, 0}, s[4] = {0, 1, 0, -1};
  const double co = c[turns & 3], si = s[turns & 3];
  Matrix4 m = kIdentity;
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;  // the rotated plane (i, j), counter-clockwise
  m[4 * i + i] = co, m[4 * i + j] = -si, m[4 * j + i] = si, m[4 * j + j] = co;
  m[3] = x, m[7] = y, m[11] = z;
  return m;
}

struct ColladaMesh {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<int, 3>> triangles;  ///< indices into positions
  Matrix4 matrix = kIdentity;                 ///< the transform of the node that instances the mesh
};

/// A file point for plane point p at height h: assimp's output x-y plane is the file's (x, z) for
/// Z_UP (its root transform maps file (x, y, z) to (x, z, -y)) and the file's (x, y) for Y_UP.
inline std::array<double, 3> file_point(UpAxis up, tightfit::Vec2 p, double h) {
  return up == UpAxis::z_up ? std::array<double, 3>{p.x, -h, p.y} : std::array<double, 3>{p.x, p.y, h};
}

/// The outline (plane coordinates) extruded over heights [h0, h1]: its triangulation `faces` (indices
/// into outline) on top and bottom, and two triangles per edge on the sides.
inline ColladaMesh extruded(UpAxis up, const tightfit::Polygon& outline, const std::vector<std::array<int, 3>>& faces,
                            double h0 = 0.0, double h1 = 1.0, Matrix4 matrix = kIdentity) {
  ColladaMesh m;
  m.matrix = matrix;
  const int n = static_cast<int>(outline.size());
  for (const tightfit::Vec2& p : outline) m.positions.push_back(file_point(up, p, h0));
  for (const tightfit::Vec2& p : outline) m.positions.push_back(file_point(up, p, h1));
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[2], f[1]});
    m.triangles.push_back({n + f[0], n + f[1], n + f[2]});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

/// The triangles of a fan from vertex 0: the faces of a convex outline of n vertices.
inline std::vector<std::array<int, 3>> fan(int n) {
  std::vector<std::array<int, 3>> f;
  for (int i = 1; i + 1 < n; ++i) f.push_back({0, i, i + 1});
  return f;
}

inline std::string collada_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// A COLLADA 1.4.1 document: one geometry and one node per mesh, all under one visual scene.
inline std::string collada_document(UpAxis up, const std::vector<ColladaMesh>& meshes) {
  std::string geometries, nodes;
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    const ColladaMesh& m = meshes[k];
    std::string id = "g";
    id += std::to_string(k);
    std::string floats, indices, matrix;
    for (const auto& p : m.positions)
      for (double v : p) floats += collada_number(v) + " ";
    for (const auto& t : m.triangles)
      for (int i : t) indices += std::to_string(i) + " ";
    for (double v : m.matrix) matrix += collada_number(v) + " ";
    geometries += "<geometry id=\"" + id + "\"><mesh>\n<source id=\"" + id + "-pos\"><float_array id=\"" + id +
                  "-arr\" count=\"" + std::to_string(3 * m.positions.size()) + "\">" + floats +
                  "</float_array>\n<technique_common><accessor source=\"#" + id + "-arr\" count=\"" +
                  std::to_string(m.positions.size()) +
                  "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
                  "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
                  "<vertices id=\"" + id + "-vtx\"><input semantic=\"POSITION\" source=\"#" + id + "-pos\"/></vertices>\n"
                  "<triangles count=\"" + std::to_string(m.triangles.size()) +
                  "\"><input semantic=\"VERTEX\" source=\"#" + id + "-vtx\" offset=\"0\"/><p>" + indices +
                  "</p></triangles>\n</mesh></geometry>\n";
    nodes += std::string("<node id=\"n") + std::to_string(k) + "\"><matrix>" + matrix + "</matrix><instance_geometry url=\"#" + id +
             "\"/></node>\n";
  }
  return std::string("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
                     "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
                     "<asset><up_axis>") +
         (up == UpAxis::z_up ? "Z_UP" : "Y_UP") + "</up_axis></asset>\n<library_geometries>\n" + geometries +
         "</library_geometries>\n<library_visual_scenes><visual_scene id=\"scene\">\n" + nodes +
         "</visual_scene></library_visual_scenes>\n<scene><instance_visual_scene url=\"#scene\"/></scene>\n</COLLADA>\n";
}

}  // namespace tightfit_support
