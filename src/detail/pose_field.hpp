// PoseField: a cost-to-go over an (x, y, theta) lattice that knows the robot's shape, built when the
// 2-D field misleads the search (issue 8: the "orientation-bound gaps" of OMPL.app's Barriers and
// UniqueSolutionMaze).
//
// The 2-D field (heuristic_field.hpp) follows the robot's inscribed disc, which passes every gap wider
// than the disc whatever the robot's orientation.  Where a gap lets the robot through only turned one
// way, or not at all (a corridor as wide as the robot, whose corners it cannot turn), the disc's field
// leads the search into it, and A* then closes every cell of the dead end at every orientation before
// it looks elsewhere: on UniqueSolutionMaze, 2,200 of 6,100 closed cells lay in such a corridor
// outside the maze, most of the rest behind it.  This field is the shortest lattice path from the goal
// through poses where the robot's footprint misses the obstacles, as a lattice planner's
// (SBPL's x-y-theta Dijkstra) -- a heuristic only: A* still decides with the certified cells.
//
// An obstacle pixel is one the forbidden set touches (so that no wall, however thin, has a gap), and
// the robot's footprint at orientation theta_k is the pixels whose centres lie at least
// footprint_depth pixels deep inside the rotated robot.  Both are approximations of a pixel's size in
// opposite directions: the obstacle pixels grow the forbidden set by up to a pixel's diagonal, the
// depth shrinks the robot.  Measured over examples/scenes and OMPL.app's problems (closed cells):
// depth 0.35 (the default) fish 2,226 -> 283, keyhole_5 988 -> 123, Barriers 6,851 -> 546,
// UniqueSolutionMaze 6,136 -> 411; depth 0 closes keyhole_5's passage (4,036 cells), depth 0.7 opens
// UniqueSolutionMaze's dead-end corridor again (6,036).  Lattice poses are not certified, and the
// search never relies on them: a passage the lattice closes only makes the heuristic wrong there.  The
// orientation is periodic (K steps over a turn), so the field does not see which way round the robot
// turns; the Euclidean part of the heuristic does.
//
// Levels.  The two approximations cancel about where the clearance is zero, so a passage of 0.5 %
// may or may not let the lattice through, by how it falls on the pixels (the generated keyholes'
// cavity, where the key turns).  A lattice of several levels enters each node at the shallowest
// inset at which its footprint misses the obstacle pixels, and charges level_penalty pixels per
// level; pose_field_for_query builds one for a query whose start and goal the scene's lattice (one
// level) resolves but does not connect.  Keyholes at 0.5 %: 5,568 / 6,997 -> 541 / 799 closed cells
// (docs/planner.md, "The pose field").
//
// Cost: O(P log D / 64 + K (P r / 64 + (D + F) m) + N) to build, for P pixels, a footprint of F
// pixels, D across, with r runs along x, a robot of m vertices and N = K P lattice nodes (bit-parallel
// dilation of the obstacle bitmap by each footprint, two shifted ORs per run, then Dial's algorithm
// over the nodes; K = 24).  Polls the termination every few thousand nodes.
#pragma once

#include <cstdint>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit::detail {

struct PoseFieldOptions {
  /// Upper bound on pixels per orientation: the pixel size s is the larger of extent / sqrt(max_pixels)
  /// and `min_pixel`.
  long max_pixels = 1L << 14;
  int orientations = 24;
  /// The robot footprint's inset, in pixels (see above).  Negative grows it: at -sqrt(1/2) or less
  /// every point of the robot lies in a footprint pixel, so a free node's pose is free (guide_route.hpp).
  double footprint_depth = 0.35;
  /// Footprint levels: level l has the inset footprint_depth + l * depth_step (see above); a node free
  /// only at level l costs l * level_penalty pixels more to enter.
  int depth_levels = 1;
  static constexpr int kGradedLevels = 7;
  /// pose_field_for_query builds the graded lattice only when start's and goal's components of the
  /// base level each hold this share of the lattice's nodes or more.
  static constexpr double kGradedMinShare = 0.005;
  double depth_step = 0.35 / 3;
  double level_penalty = 4.0 / 3;
  /// Rotation weight: a turn by a costs rotation_weight * |a| (the planner's R).
  double rotation_weight = 1.0;
  /// Polled every few thousand nodes; once expired, the construction stops (the field is then
  /// unavailable).
  Termination termination = Termination();
};

/// The part of a PoseField that does not depend on the query: the lattice (pixel size, extent,
/// orientations) and its blocked nodes, the obstacle bitmap dilated by the robot's footprint at each
/// orientation.  Built once per scene (environment.hpp) and shared, read-only, by the fields of every
/// query.  O(K P F / 64).
struct PoseLattice {
  Box box;
  double s = 1.0;
  double dtheta = 0.0;
  int nx = 0, ny = 0, nk = 0;
  int levels = 1;  ///< PoseFieldOptions::depth_levels
  /// Per node, 0 where blocked at every level, else 1 + the shallowest level at which it is free:
  /// entry index(i, j, k), each orientation's plane padded by one blocked node on every side (i in
  /// [-1, nx], j in [-1, ny]).
  std::vector<unsigned char> free;
  bool complete = false;             ///< false when options.termination stopped the construction
  std::size_t index(int i, int j, int k) const;
  bool is_blocked(int i, int j, int k) const;
  /// The index of q's node: the pixel holding q's origin, the orientation nearest q's theta (modulo a
  /// turn); -1 outside the lattice.  O(1).
  long node(const Pose& q) const;
};
/// The pixel size of a lattice of `scene` (build_pose_lattice): the larger of `min_pixel` and the size
/// at which the boundary's box, padded by the robot's radius, holds max_pixels pixels.  O(boundary).
double lattice_pixel(const Scene& scene, double min_pixel, long max_pixels);
PoseLattice build_pose_lattice(const Scene& scene, const FreeSpaceCover& cover, double min_pixel,
                               const PoseFieldOptions& options = {});

class PoseField {
 public:
  /// Builds the field from `goal`, for pixels no smaller than `min_pixel` (the planner passes half the
  /// robot's inscribed radius).  `available()` is false when the lattice does not connect `start` to
  /// `goal` (a passage narrower than a pixel's optimism, or a goal in a pocket smaller than a pixel),
  /// or when the termination stopped it.
  PoseField(const Scene& scene, const FreeSpaceCover& cover, double min_pixel, const Pose& start,
            const Pose& goal, const PoseFieldOptions& options = {});
  /// The same on a lattice built already (build_pose_lattice with the same min_pixel and options);
  /// not available when the lattice is not complete.  O(N) (Dial's algorithm).
  PoseField(const PoseLattice& lattice, const Pose& start, const Pose& goal, const PoseFieldOptions& options = {});

  bool available() const { return available_; }
  double pixel_size() const { return s_; }
  long nodes() const { return dist_.empty() ? 0 : static_cast<long>(nx_) * ny_ * nk_; }
  /// Lattice path length (translation plus rotation_weight times rotation) from q's node to the goal;
  /// for a node the lattice does not reach, the best neighbour's plus the step to it; +inf when none.
  /// O(1).
  double distance(const Pose& q) const;
  /// The same length with no obstacles: octile translation plus the weighted rotation the short way
  /// round.  distance(q) minus this is the detour that the robot's shape and the walls force.
  double open_distance(const Pose& q) const;
  /// The largest finite distance in the field (0 when not available).
  double max_distance() const { return max_distance_; }
  /// The nodes the field reached from the goal (its component of the lattice), also when it is not
  /// available; 0 when stopped.
  long reached_nodes() const { return reached_; }

 private:
  Box box_;  ///< the lattice's pixels tile this box (the boundary's, padded by the robot's radius)
  double s_ = 1.0;
  double dtheta_ = 0.0;
  double rotation_weight_ = 1.0;
  int nx_ = 0, ny_ = 0, nk_ = 0;
  Pose goal_;
  std::vector<std::uint32_t> dist_;  ///< per node (PoseLattice::index), in units of s / kUnit; kUnreached where unreached
  double max_distance_ = 0.0;
  long reached_ = 0;
  bool available_ = false;
  long node_of(const Pose& q) const;  ///< the node's PoseLattice::index; -1 outside the lattice
  double node_distance(int i, int j, int k) const;
};

/// Whether the component of `lattice` that q's node opens into holds `least`
/// nodes or more: q's node (free or not) and the free nodes joined to it by PoseField's steps (8
/// translations, a turn by one orientation either way), the nodes PoseField(lattice, q, q) would
/// reach.  A breadth-first search that stops at `least` nodes: O(least), where the field costs
/// O(component).  False when q is outside the lattice.
bool component_holds(const PoseLattice& lattice, const Pose& q, long least);

/// The query's field on the scene's `lattice` (of one level, built with `min_pixel` and `options`).
/// When that does not connect start and goal although each lies in a component of it that holds
/// kGradedMinShare of its nodes or more (a passage narrower than a pixel's optimism between two
/// regions the lattice resolves), the field on this query's own lattice of kGradedLevels levels
/// instead (which may again be unavailable).
PoseField pose_field_for_query(const Scene& scene, const FreeSpaceCover& cover, double min_pixel,
                               const PoseLattice& lattice, const Pose& start, const Pose& goal,
                               const PoseFieldOptions& options = {});

}  // namespace tightfit::detail
