// The overlapping free-space cover (paper section 4.1), computed from the scene's polygons.
//
// Free space F = interior of the boundary minus the union of the obstacles.  The cover is the union of
// two convex decompositions of F -- one with vertical walls, one with horizontal walls -- so that every
// point of F that is not on an obstacle lies in at least two convex regions, and a point on an
// artificial wall of one region lies inside a region of the other family.  Each family starts as a
// trapezoidal map; adjacent regions of a family whose union is convex are then merged (thinnest
// first), because a wall from every vertex cuts ramps and bends into slivers far thinner than the
// passage, and a robot point must stop at every artificial wall.  The paper assumes the cover is given;
// tightfit builds it.
#pragma once

#include <functional>
#include <limits>
#include <mutex>
#include <span>
#include <stdexcept>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

namespace detail {
class StopPoll;  // src/detail/stop_poll.hpp
}

/// The closed half-plane { x : dot(normal, x) + offset <= 0 } bounding a convex region; `normal` is the
/// outward unit normal of the region edge.
struct HalfPlane {
  Vec2 normal;
  double offset = 0.0;
  double eval(Vec2 p) const { return dot(normal, p) + offset; }  ///< <= 0 inside
};

/// One convex region of the cover.
struct Region {
  enum class Family { vertical, horizontal };
  Family family = Family::vertical;
  Polygon vertices;                  ///< convex, counter-clockwise, 3 or more vertices, no two
                                     ///< consecutive edges collinear within the cover's tolerance
  std::vector<HalfPlane> edges;      ///< edges[i] supports the edge vertices[i] -> vertices[i+1]
  /// Per edge: the sub-segments of that edge that are artificial (free space on both sides), as pairs
  /// of end points.  An edge lying on an obstacle or the boundary has none; a wall can be part obstacle,
  /// part artificial, so this is decided per point, not per edge.
  std::vector<std::vector<std::pair<Vec2, Vec2>>> artificial;
  Box box;
  bool edge_is_artificial(std::size_t i) const { return !artificial[i].empty(); }
};

struct CoverOptions {
  /// Merge adjacent regions of one family while their union stays convex.  false keeps the plain
  /// trapezoidal maps (for comparisons; the bench prints both counts).
  bool merge_convex = true;
  /// Merging never makes a region of more vertices than this (0: no bound).  A cell lists every edge
  /// of every point's region as a candidate constraint (it keeps only those that can bind), and point
  /// location tests every edge; a curved boundary of thousands of vertices would otherwise become one
  /// region.  64 instead of 32 merged the inside of the keyholes' arcs into fewer, wider regions
  /// (keyhole_10 / 0.5 closed cells 568 / 1,438 -> 535 / 1,396) but lost a generated keyhole at 0.5 %
  /// (scripts/make_user_scenes.py --seed 7: 1,130 closed cells -> limit at 10 s), so it stays 32.
  int max_region_vertices = 32;
  /// Polled during construction (every 128 steps of the sweep, the merge, the grid and the
  /// self-check; docs/limits.md has the longest measured gap): once it has expired the constructor
  /// gives up and throws Stopped.  The planner passes its own, so that a time limit or a stop request
  /// also bounds building the cover of a large scene (40,000 obstacle vertices take seconds).  The
  /// default never expires.
  Termination termination = Termination();
};

/// The name the cover's cancellation had before one Stopped served every stage (source compatibility).
using CoverCancelled = Stopped;

class FreeSpaceCover {
 public:
  /// Builds the cover.  Precondition: `scene` passed parse_scene.  O(m log m) for m polygon edges plus
  /// O(k log k) for the k trapezoids merged.  Throws InternalError (with a reproducer) if an invariant
  /// fails, Stopped when options.termination expired.
  explicit FreeSpaceCover(const Scene& scene, const CoverOptions& options = {});

  const std::vector<Region>& regions() const { return regions_; }
  /// Regions whose closure meets region r's closure (the overlap graph), sorted ascending.  Computed
  /// for all regions on the first call (thread-safe); point location does not need it.
  const std::vector<int>& neighbors(int r) const;

  /// Indices of all regions containing p (every edge evaluates <= tol).  Sorted ascending.
  void regions_containing(Vec2 p, double tol, std::vector<int>& out) const;
  /// The region containing p (within tol) whose artificial walls are farthest from p -- the region a
  /// robot point migrates to (section 4.6).  `hint` (a region p was in before) speeds the search up by
  /// looking at its neighbours first.  -1 when no region contains p.
  int deepest_region(Vec2 p, double tol, int hint = -1) const;
  /// Distance from p to the artificial parts of region r's boundary; +inf when r has none.
  double depth(int r, Vec2 p) const;

  /// Every vertex of the forbidden set's boundary: obstacle and boundary vertices and the points where
  /// edges of different polygons cross.  The planner keeps each of them outside the robot (the paper's
  /// moving-edge / fixed-vertex contacts, section 6).
  const std::vector<Vec2>& obstacle_vertices() const { return obstacle_vertices_; }
  /// Indices into obstacle_vertices() of the vertices in the closed box, ascending.  A uniform grid of
  /// about one vertex per cell answers it in O(c + k log k) for the c grid cells the box meets and the
  /// k vertices returned, instead of a scan of all of them (the planner asks once per cell it names).
  void obstacle_vertices_in(const Box& box, std::vector<int>& out) const;

  /// Self-check of the cover's invariants (convexity, regions free); throws InternalError (a
  /// std::logic_error) with the scene and the region at fault.
  void check_invariants(const Scene& scene) const;

 private:
  std::vector<Region> regions_;
  /// The neighbour lists, built on first use.  A copy starts empty and builds its own.
  struct NeighborCache {
    std::once_flag once;
    std::vector<std::vector<int>> lists;
    NeighborCache() = default;
    NeighborCache(const NeighborCache&) {}
    NeighborCache& operator=(const NeighborCache&) { return *this; }
  };
  mutable NeighborCache neighbors_;
  std::vector<Vec2> obstacle_vertices_;
  // obstacle_vertices_in: a uniform grid over the vertices' box, cell lists in CSR form.
  Box vertex_box_;
  int vertex_nx_ = 1, vertex_ny_ = 1;
  std::vector<int> vertex_cell_start_, vertex_cell_items_;
  void build_vertex_grid();
  // point location: a uniform grid of region indices
  Box grid_box_;
  int grid_nx_ = 1, grid_ny_ = 1;
  std::vector<int> grid_start_, grid_items_;  ///< cell c's regions: grid_items_[grid_start_[c] .. grid_start_[c + 1])
  std::span<const int> grid_regions(int cell) const;
  /// Regions are filed in the grid by the box of their outward offset by locate_tol_, so one cell
  /// answers every query with tol <= locate_tol_ exactly; larger tol falls back to a scan of all regions.
  double locate_tol_ = 0.0;
  double eps_ = 0.0;  ///< geometric tolerance: 1e-12 of the scene diameter
  /// Regions whose offset box leaves grid_box_ (needle-like slivers): checked on every query.
  std::vector<int> always_check_;

  /// An edge's artificial parts as sorted parameter spans along the edge line, so that depth() is a
  /// binary search even for a wall with a hundred openings.
  struct ArtificialWall {
    Vec2 origin, dir;  ///< edge start and unit direction
    std::vector<std::pair<double, double>> spans;
  };
  std::vector<std::vector<ArtificialWall>> walls_;  ///< per region

  void check_invariants(const Scene& scene, const Termination& termination) const;
  bool contains(int r, Vec2 p, double tol) const;
  int grid_cell(Vec2 p) const;  ///< -1 outside grid_box_
  void build_grid(detail::StopPoll& poll);
  std::vector<std::vector<int>> build_neighbors() const;
};

}  // namespace tightfit
