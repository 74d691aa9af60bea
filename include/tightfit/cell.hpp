// The linearized configuration-space cell (paper sections 4.3-4.5, equation 3), made exact.
//
// A cell is built about a base pose q0 = (p0, theta0).  Its variables are the step
// x = (eps_x, eps_y, beta) with beta = R * alpha, so that all three are lengths (R = robot radius) and
// facet normals are comparable directions.  The step moves the robot from q0 to
// (p0 + eps, theta0 + alpha) along the path contract's straight line.
//
// Two kinds of contact constraints, both linearized about the robot's own reference point p0 (the
// paper's equation 2 rotates about the world origin, which couples eps and alpha through |p|):
//   * moving vertex / fixed edge (equation 3): each robot point stays inside its convex cover region;
//   * moving edge / fixed vertex (the paper's section 6 extension): the robot is split into convex
//     pieces, and each obstacle vertex near a piece stays on the outer side of one edge line of that
//     piece -- its guard.  Outside one edge line of a convex piece means outside the piece.
// Robot vertices in free convex regions and obstacle vertices outside every piece exclude every first
// contact between the two polygons, so a straight step inside the cell is collision-free for the whole
// robot polygon, not only for its sample points.
//
// Guards migrate like points (section 4.6): a guard line is part contact (the piece's edge) and part
// artificial (its extension); an obstacle vertex that reaches the extension passes to the guard of the
// next edge.  Each vertex takes the guard it is farthest outside of, so the choice is a function of
// the pose, and it is part of the cell's name.
//
// The small-motion approximation is made conservative: rotating u by alpha departs from its
// linearization by at most e(alpha) = |u| (alpha^2/2 + |alpha|^3/6).  e is convex, so its
// piecewise-linear interpolant at 0, alpha_max/2 and alpha_max lies above it and is the largest of its
// secants: each constraint gives one row per secant and sign (+s|u|alpha + c|u|, -s|u|alpha + c|u|),
// a margin that grows with the rotation actually made (a fixed margin for alpha_max would eat half of
// a 0.5 % gap) and so close to e for small rotations that tight funnels keep long cells; it also
// leaves pure translations free to slide along walls.  A guard has one more
// second-order term, |alpha| |eps| (the edge turns while the contact point slides), which is not
// linear, so every step is certified afterwards from exact values: each constraint function f(t) along
// the straight step is known exactly at both ends and |f''| is bounded, so f >= 0 on the whole step
// follows from f(t) >= (1-t) f(0) + t f(1) - t (1-t) max|f''| / 2; a step that fails is shortened.
//
// Pruning (CellContext::prune): a many-vertex robot beside a curved wall has hundreds of guards per
// cell, nearly all far from binding.  The cell clips its constraints nearest first in growing
// batches; after each batch the box around what is left (the *envelope*) bounds |eps| and |alpha| for
// every step of the cell, and a constraint whose rows keep a margin over the whole envelope and whose
// exact function provably stays positive on every step inside it (the rows bound f from below up to
// the cross term |alpha| |eps|, and the certification's own chord bound loses at most max|f''| / 8)
// is left out: it is no facet, and it passes every certification inside the envelope.  A step that
// leaves the envelope is certified against every constraint.  The polytope's facets and every
// certified step are those of the full constraint set.
#pragma once

#include <array>
#include <span>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/polytope.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

/// The robot as points (section 4.1): its vertices first (they make the cell exact), then samples
/// spread along the boundary by arc length until there are `count` points.  count <= number of
/// vertices gives the vertices only.
std::vector<Vec2> robot_points(const Polygon& robot, int count);

/// A decomposition of a simple counter-clockwise polygon into convex counter-clockwise pieces (ear
/// clipping, then Hertel-Mehlhorn merging: at most 4x the optimal number of pieces); a convex polygon
/// is its own single piece.  Run once per problem.  O(n r) worst case for r non-convex vertices (the
/// ear tests look at the non-convex vertices near the ear through a grid: a 20,000-vertex star takes
/// milliseconds, docs/limits.md), polling `termination` at least every few tens of microseconds of
/// work: throws Stopped once it has expired.  Throws InternalError if the polygon has no ear left
/// (it was not simple or not counter-clockwise).
std::vector<Polygon> convex_pieces(const Polygon& polygon, const Termination& termination = Termination());

/// What every cell of one planning problem shares.
struct CellContext {
  const Scene* scene = nullptr;
  const FreeSpaceCover* cover = nullptr;
  std::vector<Vec2> points;     ///< robot points, robot frame; the first robot.size() are the vertices
  std::vector<Polygon> pieces;  ///< convex pieces of the robot, robot frame
  double radius = 1.0;          ///< R: largest distance of a robot vertex from the robot origin
  double alpha_max = 0.2;       ///< radians: the cell's rotation range is +-alpha_max
  double step = 1.0;            ///< the cell's translation range is +-step in x and in y
  double tol = 1e-12;           ///< absolute geometric tolerance (scene diameter * 1e-12)
  double locate_tol = 1e-9;     ///< how far outside a region a point still counts as in it
  /// Leave out of each cell the constraints that provably never bind in it (LinearizedCell).  false
  /// builds every row and checks every constraint on every step: the same cells and verdicts, slower;
  /// kept for comparisons (the unit tests hold the two against each other).
  bool prune = true;
  /// Per obstacle vertex (FreeSpaceCover::obstacle_vertices()): 1 when it needs no guard, because the
  /// forbidden set covers more than a half-plane around it (unguarded_vertices()).  Empty: every
  /// vertex is guarded, which is also exact, only slower.
  std::vector<char> unguarded;
};

/// Which obstacle vertices need no guard: a vertex of an obstacle whose interior angle there exceeds
/// 180 degrees, or a convex corner of the boundary.  Where the forbidden set covers a closed sector
/// wider than a half-plane, no robot edge can touch the vertex without the two interiors already
/// overlapping, and a robot vertex at it cannot let it in either (the free side is a sector narrower
/// than a half-plane, which cannot hold both the vertex's motion and its opposite); so the first
/// contact of an overlap is never at such a vertex, and the robot's vertices in their regions and
/// the other vertices' guards already exclude every other first contact (cell.hpp).  Decided per
/// input polygon from the turn at the vertex, with a relative margin of 1e-9 (far above rounding); a vertex of several
/// polygons is unguarded when one of them says so (a union only adds forbidden area).  O(m log m).
std::vector<char> unguarded_vertices(const Scene& scene, const FreeSpaceCover& cover);

/// An obstacle vertex kept outside a robot piece by one of the piece's edge lines.
struct Guard {
  int vertex = -1;  ///< index into FreeSpaceCover::obstacle_vertices()
  int piece = -1;
  int edge = -1;    ///< piece edge i -> i+1
  friend bool operator==(const Guard&, const Guard&) = default;
};

/// The name of a cell (section 4.3): its point->region matching and guards, and which rotation and
/// translation range it is in.
struct CellName {
  std::vector<int> regions;
  std::vector<Guard> guards;
  long angle_bucket = 0;
  long x_bucket = 0, y_bucket = 0;
  friend bool operator==(const CellName&, const CellName&) = default;
};

/// What a cell constraint stands for.
struct ConstraintSource {
  enum class Kind { point_in_region, guard };
  Kind kind = Kind::point_in_region;
  int point = -1;        ///< robot point (point_in_region)
  int region = -1;       ///< its region
  int region_edge = -1;  ///< which edge of the region
  Guard guard;           ///< (guard)
  bool artificial = false;  ///< an artificial region wall (point_in_region)
  double slack0 = 0.0;   ///< exact value of the constraint function at the base pose (>= 0)
  double lever = 0.0;    ///< |u| (robot point from the robot origin) or |d| (obstacle vertex from it)
};

/// The name of the cell that LinearizedCell(ctx, q) would build, without building it.  O(n + v p)
/// for n robot points and v obstacle vertices near p convex pieces; a piece's bounding circle
/// settles most vertex-piece pairs of a many-vertex robot without looking at its edges.
CellName cell_name(const CellContext& ctx, const Pose& q);
/// The rotation and translation range of pose q (CellName's angle, x and y buckets): the part of the
/// name that depends on the pose alone.  O(1).
CellName cell_range(const CellContext& ctx, const Pose& q);

namespace detail {
struct CellCandidate;  // src/cell.cpp: a constraint before the cell keeps or drops it
struct CellInternals;  // tests/unit/cell_test.cpp: checks the pruned cell's fallback on its own
}

class LinearizedCell {
 public:
  /// Builds the cell about `base`; every robot point goes to its deepest region and every obstacle
  /// vertex within reach to its farthest guard (eager migration).  Precondition: the robot at `base`
  /// is collision-free.  An empty cell (name().regions has a -1) when a point is in no region.
  /// O(n + v) constraints for n points and v nearby obstacle vertices; the canonical form by
  /// polytope clipping, O((n + v) F) for F facets.
  ///
  /// With ctx.prune, the constraints are clipped nearest first in growing batches, and a constraint
  /// whose rows all keep a margin over the box around what is left -- the cell's *envelope* -- and
  /// whose exact function provably stays positive on every step inside it is left out (never_binds
  /// in cell.cpp gives the bound).  The polytope and every certification are those of the full
  /// constraint set; a step leaving the envelope is certified against the full set.  Near a curved
  /// wall most of the hundreds of guards of a many-vertex robot are such constraints.
  LinearizedCell(const CellContext& ctx, const Pose& base);
  /// The same, with the name already known.  Precondition: name == cell_name(ctx, base).
  LinearizedCell(const CellContext& ctx, const Pose& base, CellName name);

  const Pose& base() const { return base_; }
  const CellName& name() const { return name_; }
  const Polytope& polytope() const { return polytope_; }
  bool empty() const { return polytope_.empty(); }
  /// The rows the cell keeps, tagged by source.  With ctx.prune, rows that hold with a margin on the
  /// whole envelope (which contains the polytope) are left out: they are not facets, and no step
  /// inside the cell meets them.
  const std::vector<HalfSpace>& constraints() const { return constraints_; }
  const ConstraintSource& source(int constraint) const {
    return sources_[static_cast<std::size_t>(constraints_[static_cast<std::size_t>(constraint)].tag)];
  }
  /// True when facet f is a way out of the cell: an artificial wall, a guard's extension, or the
  /// cell's rotation or translation range.
  bool facet_is_crossable(std::size_t f) const { return crossable_[f] != 0; }

  Vec3 step_to(const Pose& q) const;   ///< the step x that moves base() to q
  Pose pose_at(const Vec3& x) const;   ///< the pose base() + x

  /// Largest lambda in (0, 1] (by halving) such that the straight step lambda * x is certified from
  /// exact end values and the curvature bound (see the file comment).  0 if none.
  double step_fraction(const Vec3& x) const;
  /// True when q is reachable from base() by a certified straight step inside the cell.
  /// The same segment, base() to q, whichever end the path runs from: a pose on it is base() + t x.
  /// One certification, not step_fraction's halving.
  bool contains(const Pose& q) const { return certified(step_to(q)); }

 private:
  friend struct detail::CellInternals;
  void build_all(const std::vector<detail::CellCandidate>& candidates);
  /// False (nothing kept) when the clipping ends empty: build_all then decides as before.
  bool build_pruned(const std::vector<detail::CellCandidate>& candidates);
  bool in_range(const Vec3& x) const;  ///< within the cell's rotation and translation range
  bool certified(const Vec3& x) const;
  bool crossable_at(std::size_t f) const;  ///< facet_is_crossable, computed
  /// Whether the constraint's zero set at `at` is a contact with an obstacle: an obstacle wall where
  /// the point meets it, or a guard where the vertex meets the piece's edge itself (not an artificial
  /// wall, not the edge's extension).
  bool contact_at(const ConstraintSource& s, const Placement& at) const;
  void index_rows();                         ///< fills rows_ from constraints_
  bool inside_rows(const Vec3& x) const;     ///< every row a.x <= b + tol
  /// The range, then every constraint the name implies, rows and exact values, as an unpruned cell
  /// checks them.
  bool certified_unpruned(const Vec3& x) const;
  /// One constraint's certification along the step to `at`; `quick` first tries the motion bound.
  bool holds(const ConstraintSource& s, const Placement& at, double alpha, double eps, bool quick) const;
  double exact_value(const ConstraintSource& s, const Placement& at) const;
  const CellContext* ctx_;
  Pose base_;
  CellName name_;
  std::vector<HalfSpace> constraints_;
  /// constraints_ by coordinate, for inside_rows(): every a[0], every a[1], every a[2], every b + tol.
  std::vector<double> rows_;
  std::vector<char> crossable_;  ///< per facet: facet_is_crossable
  std::vector<ConstraintSource> sources_;
  Polytope polytope_;
  bool pruned_ = false;           ///< some constraints were left out (build_pruned)
  Vec3 envelope_lo_{}, envelope_hi_{};  ///< where the left-out constraints provably hold
};

}  // namespace tightfit
