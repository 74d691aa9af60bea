// HeuristicField: a 2-D cost-to-go that knows the walls, computed once per query (issue 8's lead,
// the obstacle heuristic of lattice planners: SBPL's 2-D Dijkstra, Nav2 Smac's "obstacle heuristic").
//
// The Euclidean distance of section 4.8 ignores walls: in a maze A* floods every corridor.  This
// field is the length of the shortest 8-connected grid path from the goal to each grid cell through
// free space, for one point c of the robot: the centre of a large disc inscribed in the robot.  In
// every free pose that disc lies in free space, so c's world position keeps at least the disc's radius
// rho from the forbidden set; the field is therefore computed in free space eroded by rho (less the
// grid's own error, below), which closes the gaps the robot cannot pass whatever its orientation --
// in a field of random polygons that is what matters (issue 8: 994 -> 99 cells).
//
// Never wrong about connectivity.  A cell is *blocked* when the forbidden set's boundary meets it
// (every edge is rasterized into every cell its segment touches) or its centre is not free.  A cell
// of size s is *open* when it is not blocked and its centre is at least rho - 1.5 s from every
// blocked cell's centre.  A disc-centre path that keeps rho from the forbidden set only visits open
// cells (the centre of a visited cell is within s/sqrt(2) of the path, and a blocked cell's centre
// within s/sqrt(2) of the forbidden set), and consecutive cells of a continuous path are 8-connected
// without cutting a blocked corner; so the grid disconnects nothing the robot can pass.  When rho is
// below 1.5 s the field is the free space's own (no erosion).  The planner uses the field only as a
// heuristic: a pose the field does not reach gets a large finite value, not infinity, so A* still
// exhausts every cell before it says no_path.
//
// Cost: O(N) for the N <= max_cells grid cells (a row scan classifies them, the erosion looks at most
// three rows away, and Dial's algorithm runs over a grid padded by closed cells), O(m (L / s + 1)) to
// rasterize m edges of length L.  Polls the stop predicate every few thousand cells.
#pragma once

#include <functional>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit::detail {

/// A disc inside a simple polygon: its centre and radius (the distance from the centre to the
/// polygon's boundary).  Found by sampling a grid of `samples` x `samples` candidate centres over
/// the polygon's box and keeping the one farthest from the boundary: not the largest inscribed disc,
/// but within a grid step of it.  O(samples^2 n), polling `termination` every 2^16 vertex visits
/// (a 20,000-vertex robot took about 0.2 s here: docs/limits.md); throws Stopped when it expired.
struct InscribedDisc {
  Vec2 centre;
  double radius = 0.0;
};
InscribedDisc inscribed_disc(const Polygon& polygon, int samples = 48, const Termination& termination = Termination());

struct HeuristicFieldOptions {
  /// Upper bound on the number of grid cells: the grid's cell size s is the larger of
  /// extent / sqrt(max_cells) and rho / 2 (no finer than the erosion needs).
  long max_cells = 1L << 16;
  /// Polled every few thousand cells; true stops the construction (the field is then unavailable).
  Termination termination = Termination();
};

/// The part of a field that does not depend on the query: the grid (the field's cell size s is the
/// larger of extent / sqrt(max_cells) and rho / 4), its blocked cells and the cells open in the eroded
/// free space.  Built once per scene (environment.hpp) and shared, read-only, by the fields of every
/// query.  O(N + m (L / s + 1)).
struct HeuristicGrid {
  Box box;
  double s = 1.0;
  int nx = 0, ny = 0;
  std::vector<char> blocked;
  /// Not blocked, and the centre at least `erosion` from every blocked centre; empty when erosion <= 0.
  std::vector<char> clear;
  double erosion = 0.0;     ///< rho - 1.5 s
  bool complete = false;    ///< false when options.termination stopped the construction
};
HeuristicGrid build_heuristic_grid(const Scene& scene, const FreeSpaceCover& cover, const InscribedDisc& disc,
                                   const HeuristicFieldOptions& options = {});

class HeuristicField {
 public:
  /// Builds the field from `goal` for the robot point `disc.centre` (robot frame) with erosion
  /// `disc.radius`; `start` is the pose it must reach.  Precondition: the goal pose is free.  `available()` is false when the grid
  /// leaves the start cut off from the goal (only possible for passages narrower than a grid cell,
  /// which then falls back to the free space without erosion, and failing that to no field), or when
  /// the termination stopped it.
  HeuristicField(const Scene& scene, const FreeSpaceCover& cover, const InscribedDisc& disc, const Pose& start,
                 const Pose& goal, const HeuristicFieldOptions& options = {});
  /// The same on a grid built already (build_heuristic_grid with the same disc and options); the
  /// field is not available when the grid is not complete.  O(N) (Dial's algorithm).
  HeuristicField(const HeuristicGrid& grid, const InscribedDisc& disc, const Pose& start, const Pose& goal,
                 const HeuristicFieldOptions& options = {});

  bool available() const { return available_; }
  bool eroded() const { return eroded_; }  ///< the field is in free space eroded by the disc
  double cell_size() const { return s_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  /// Grid path length from the goal to the robot point c placed at q; +inf where the field does not
  /// reach (or when not available).  Within a blocked cell, the best of its open neighbours plus the
  /// step to them.  O(1).
  double distance(const Pose& q) const;
  /// The same for a world point.
  double distance_at(Vec2 p) const;
  /// The grid distance from the goal to q's robot point c with no obstacles: max(dx, dy) +
  /// (sqrt 2 - 1) min(dx, dy), the length of an 8-connected path in open space.  distance(q) minus
  /// this is the detour the walls force, 0 in the open.
  double octile(const Pose& q) const;
  /// The point `cells` grid steps down the field's steepest descent from world point p (each step to
  /// the neighbour nearest the goal), or c's goal position once the descent reaches the goal's cell:
  /// a waypoint of the 2-D guide.  p itself when the field does not reach it.  O(cells).
  Vec2 waypoint(Vec2 p, int cells) const;
  /// The robot point c at pose q, world frame.
  Vec2 robot_point(const Pose& q) const { return place(q, c_); }
  /// The largest finite distance in the field (0 when not available).
  double max_distance() const { return max_distance_; }

 private:
  Vec2 c_;  ///< the robot point, robot frame
  Vec2 goal_c_;  ///< c at the goal
  Box box_;
  double s_ = 1.0;
  int nx_ = 0, ny_ = 0;
  std::vector<float> dist_;  ///< per cell, +inf where unreachable
  double max_distance_ = 0.0;
  bool available_ = false;
  bool eroded_ = false;
  int cell_of(Vec2 p) const;  ///< -1 outside the grid
};

}  // namespace tightfit::detail
