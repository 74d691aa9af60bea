// The linearized configuration-space cell (paper sections 4.3-4.5, equation 3), made exact.
//
// A cell is built about a base pose q0 = (p0, theta0) and an assignment of every robot point to a
// convex cover region.  Its variables are the step x = (eps_x, eps_y, beta) with beta = R * alpha, so
// that all three are lengths (R = robot radius) and facet normals are comparable directions.  The step
// moves the robot from q0 to (p0 + eps, theta0 + alpha) along the path contract's straight line.
//
// Two kinds of contact constraints, both linearized about the robot's own reference point p0 (the
// paper's equation 2 rotates about the world origin, which couples eps and alpha through |p|):
//   * moving vertex / fixed edge (equation 3): each robot point stays inside its region;
//   * moving edge / fixed vertex (the paper's section 6 extension): each obstacle vertex near a robot
//     edge stays on the outer side of that edge's line.
// Robot vertices in free convex regions and obstacle vertices outside robot edges exclude every
// first contact between the two polygons, so a straight step inside the cell is collision-free for the
// whole robot polygon, not only for its sample points.  The small-motion approximation is made
// conservative: rotating u by alpha departs from its linearization by at most
// |u| (alpha^2/2 + |alpha|^3/6) <= |u| k |alpha| with k = alpha_max/2 + alpha_max^2/6, so each wall
// gives two rows (+k|u|alpha and -k|u|alpha) -- a margin proportional to |alpha| that leaves pure
// translations free to slide along walls.  The edge/vertex contact has one more second-order term,
// |alpha| |eps| (the edge's normal turns while the contact point slides); it is not linear, so it is
// checked on each step afterwards and the step is shortened when needed (step_fraction).
#pragma once

#include <span>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/polytope.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {

/// The robot as points (section 4.1): its vertices first (they make the cell exact), then samples
/// spread along the boundary by arc length until there are `count` points.  count <= number of
/// vertices gives the vertices only.
std::vector<Vec2> robot_points(const Polygon& robot, int count);

/// What a cell constraint stands for.
struct ConstraintSource {
  enum class Kind { point_in_region, vertex_outside_edge };
  Kind kind = Kind::point_in_region;
  int point = -1;        ///< robot point (point_in_region)
  int region = -1;       ///< its region
  int region_edge = -1;  ///< which edge of the region
  int robot_edge = -1;   ///< robot edge i -> i+1 (vertex_outside_edge)
  int obstacle_vertex = -1;  ///< index into FreeSpaceCover::obstacle_vertices()
  /// True when crossing this constraint's plane can move the robot to a neighbouring cell: an
  /// artificial wall (the point migrates).  Obstacle walls and vertex contacts bound C-free itself.
  bool crossable = false;
};

/// What every cell of one planning problem shares.
struct CellContext {
  const Scene* scene = nullptr;
  const FreeSpaceCover* cover = nullptr;
  std::vector<Vec2> points;  ///< robot points, robot frame; the first robot.size() are the vertices
  double radius = 1.0;       ///< R: largest distance of a robot vertex from the robot origin
  double alpha_max = 0.2;    ///< radians
  double tol = 1e-12;        ///< absolute geometric tolerance (scene diameter * 1e-12)
};

class LinearizedCell {
 public:
  /// Builds the cell about `base` for `assignment` (a region per robot point, each containing its
  /// point within ctx.tol).  O(n + v) constraints for n points and v nearby obstacle vertices; the
  /// canonical form by polytope clipping, O((n + v) F) for F facets.
  LinearizedCell(const CellContext& ctx, const Pose& base, std::span<const int> assignment);

  const Pose& base() const { return base_; }
  const Polytope& polytope() const { return polytope_; }
  bool empty() const { return polytope_.empty(); }
  const std::vector<HalfSpace>& constraints() const { return constraints_; }
  const ConstraintSource& source(int constraint) const {
    return sources_[static_cast<std::size_t>(constraints_[static_cast<std::size_t>(constraint)].tag)];
  }
  /// True when facet f is a way out of the cell: an artificial wall or the |alpha| <= alpha_max bound.
  bool facet_is_crossable(std::size_t f) const;

  Vec3 step_to(const Pose& q) const;   ///< the step x that moves base() to q
  Pose pose_at(const Vec3& x) const;   ///< the pose base() + x

  /// Largest lambda in (0, 1] (by halving) such that the straight step lambda * x is certified: every
  /// linear row holds and the edge/vertex rows also absorb their |alpha||eps| term.  0 if none.
  double step_fraction(const Vec3& x) const;
  /// True when q is reachable from base() by a certified straight step inside the cell.
  bool contains(const Pose& q) const { return step_fraction(step_to(q)) == 1.0; }

 private:
  bool certified(const Vec3& x) const;
  const CellContext* ctx_;
  Pose base_;
  std::vector<HalfSpace> constraints_;
  std::vector<ConstraintSource> sources_;
  std::vector<double> cross_weight_;  ///< per constraint: 1 for edge/vertex rows (the |alpha||eps| term)
  Polytope polytope_;
};

}  // namespace tightfit
