// Importing OMPL.app's planar problems: a problem config (.cfg) and its mesh files become a tightfit
// scene that is the same planning problem.
//
// The mapping is OMPL.app's own (its RigidBodyGeometry, assimpUtil and FCL checker):
// - the config's [problem] section gives `robot` and `world` (mesh files, relative to the config's
//   folder unless absolute), `start.x`, `start.y`, `start.theta`, `goal.*` (radians), and optionally
//   `volume.min.x`, `volume.min.y`, `volume.max.x`, `volume.max.y`, the bounds of the robot's
//   reference point.  `name` names the scene (else the config's file name).  Other keys and the other
//   sections are OMPL.app's planner and benchmark settings and are ignored; `start.z` or `goal.z`
//   (an SE(3) problem) is refused.
// - meshes are read with assimp as OMPL.app reads them (see src/import/mesh.hpp); the plane is the x-y
//   plane of assimp's output after the node transforms.  For COLLADA's Z_UP files, which assimp turns
//   Y-up through the root node, that is the file's (x, z), and OMPL.app's meshes are extruded along the
//   file's y; for Y_UP files it is the file's (x, y).
// - a mesh's footprint is the union of its triangles projected to the plane (an extrusion's side
//   faces have no area; its top and bottom faces tile it), computed exactly (src/import/footprint.hpp).
//   OMPL.app collides the meshes in 3-D, so a world mesh whose height range does not meet the robot's
//   can never be hit; such meshes are left out.
// - the robot frame's origin is OMPL.app's getRobotCenter(): the mean of every vertex assimp produced
//   for the robot file, in single precision, its height dropped; the robot's triangles are shifted by
//   it in single precision, as OMPL.app does.  tightfit's robot is one simple polygon: a footprint of
//   several pieces (OMPL.app's Barriers robot is three bars 0.07 and 0.17 apart) is joined by closing
//   the gaps between them, up to 1 % of the robot's bounding-box diagonal wide (the smallest closing
//   that joins them; src/import/footprint.hpp).  The joined robot contains OMPL.app's, so every
//   tightfit path is collision-free for OMPL.app's robot too; an OMPL.app path that threads an
//   obstacle through such a gap is not a tightfit path.  A footprint with a hole is refused.
// - the world's footprint becomes the obstacles: its connected pieces, a piece with holes (a maze's
//   outer wall round its corridors) cut into simple polygons along vertical lines through its holes.
//   Obstacles may touch; that is allowed by the scene contract.
// - the boundary: OMPL.app bounds the robot's reference point by the volume box (or, without
//   volume.*, by the bounding box of the world's vertices); tightfit's boundary bounds the whole robot
//   polygon.  The boundary is that box enlarged on every side by the robot radius R (the largest
//   distance of a robot vertex from the reference point): the smallest box that holds the robot at
//   every pose OMPL.app allows, so that every OMPL.app solution is a tightfit solution.  Start and goal
//   must lie in the volume box (OMPL.app refuses them otherwise).
// A pose (x, y, yaw) places robot point r at Rot(yaw) r + (x, y) in both planners.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {

/// An imported problem: the scene and what was read to make it.
struct OmplappProblem {
  std::string config;       ///< the config file, as given
  Scene scene;              ///< parsed and normalized as load_scene would (boundary given)
  Vec2 robot_center;        ///< getRobotCenter()'s (x, y) in the robot file's plane coordinates
  Box volume;               ///< bounds of the reference point: volume.* or the world's bounding box
  bool volume_given = false;
  std::size_t robot_vertices = 0;      ///< vertices assimp produced for the robot (the centre's mean)
  std::size_t robot_triangles = 0;     ///< triangles of the robot file
  std::size_t world_triangles = 0;     ///< triangles of the world file
  std::size_t world_parts_skipped = 0; ///< world meshes outside the robot's height range
  std::size_t robot_pieces = 1;        ///< simple polygons the robot's footprint consists of
  double robot_gap_closed = 0.0;       ///< width of the gaps closed to join them (0: one piece)
  /// The scene file's JSON: scene_to_json(scene) with an "omplapp" key recording the source (config
  /// file name, robot centre, volume); unknown top-level keys are ignored by load_scene.
  nlohmann::json to_json() const;
};

/// Imports the OMPL.app problem config `cfg` and its meshes as described above.
/// Throws SceneError with one line naming the file (the config, with its line, or the mesh) and what
/// is wrong: an unreadable, malformed or unsupported file, a missing or non-numeric key, a mesh
/// assimp cannot import or without triangles of positive area in the plane, a robot footprint that is
/// not one simple polygon, a start or goal outside the volume, or a result the scene loader rejects.
/// Cost: O(k log k) for k triangles (assimp's import and the exact union dominate).
OmplappProblem import_omplapp_problem(const std::filesystem::path& cfg);

/// The files import_omplapp_problem(cfg) reads: `cfg` and the robot and world meshes it names (those
/// of the two keys present), as the import resolves them, so that an output naming one of them can be
/// refused before any work (`tightfit import omplapp`).  Reads only the config: SceneError as
/// import_omplapp_problem for an unreadable or malformed one.  O(size of the config).
std::vector<std::filesystem::path> omplapp_input_files(const std::filesystem::path& cfg);

/// import_omplapp_problem(cfg).scene.
Scene import_omplapp(const std::filesystem::path& cfg);

/// Reads an OMPL.app solution path file: one state "x y yaw" per line (blank lines skipped).  Throws
/// SceneError "FILE:LINE: ..." for a line that is not three finite numbers, or for an empty file.
std::vector<Pose> load_omplapp_path(const std::filesystem::path& file);

}  // namespace tightfit
