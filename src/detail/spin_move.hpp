// Spin moves: turning in place where the robot's swing disc fits.
//
// Turned about a point m of its own frame, every point of the robot stays within the disc about m
// of radius max |p - m|; that radius is least, r, when m is the centre of the robot's smallest
// enclosing circle (the swing disc).  Where the disc about the world position of m is free, every
// orientation is reachable by turning about m: the key in the keyhole's round cavity, a part in a
// pocket just larger than its swing.  A linearized cell there can barely rotate: its points sit near
// a curved wall whose tangents the linearized rotation leaves (a cell turns by about sqrt(2 g / r)
// against a gap g), and each point that crosses an artificial wall of the cover ends the cell.  A
// quarter turn at a 0.5 % gap took hundreds to thousands of cells (docs/planner.md, "Spin moves").
//
// A spin move, from a pose whose cell cannot turn as far as its rotation range: find the point c*
// of widest clearance near the swing disc's centre (a pattern search, within `reach` of it); if the
// disc of radius r about c* is free with a margin, translate the robot to put m at c* (straight, or
// along the robot's axes one after the other; certified by the swept area) and turn about c* to
// each of a fan of orientations.  Straight motions in (x, y,
// theta) between turned poses leave the exact turn by at most |m| (1 - cos(step / 2)), so steps
// that keep this below the margin keep the robot inside the free disc: the spin is certified by
// construction.
#pragma once

#include <optional>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit::detail {

/// The smallest circle enclosing a polygon's vertices (so the polygon): Welzl's algorithm, iterative
/// with move-to-front, over the vertices in a fixed shuffled order.  O(n) expected.
/// Precondition: at least one vertex.
struct SwingDisc {
  Vec2 centre;        ///< in the polygon's frame
  double radius = 0;  ///< max distance from the centre to a vertex
};
SwingDisc swing_disc(const Polygon& polygon);

/// The distance from points to the forbidden set of a scene (its obstacles and the outside of its
/// boundary): exact, O(edges) a query.
class PointClearance {
 public:
  explicit PointClearance(const Scene& scene);
  /// The distance from p to the nearest obstacle or boundary edge when p is free (inside the
  /// boundary, outside every obstacle); -1 when it is not.
  double operator()(Vec2 p) const;

 private:
  struct Edge {
    Vec2 a, b;
  };
  const Scene& scene_;
  std::vector<Edge> edges_;
};

/// The free point within `reach` of `c` where the clearance is largest, by a pattern search from c
/// (eight directions, step halved when none improves, from reach / 2 down to `resolution`); stops
/// early once the clearance reaches `enough`.  Returns the point and its clearance.  A local
/// search: it finds the widest point of the pocket c is in.  O(log(reach / resolution)) rounds of
/// eight clearance queries.
struct WidestPoint {
  Vec2 point;
  double clearance = -1.0;
};
WidestPoint widest_point_near(const PointClearance& clearance, Vec2 c, double reach, double resolution,
                              double enough, double need = -INFINITY);

/// A point where the swing disc fits: its clearance exceeds the disc's radius.
struct SpinSite {
  Vec2 point;
  double clearance = 0.0;
};

/// The spin sites one search has found, so that a pocket's centre is searched for once: a round
/// cavity's pattern search takes tens of clearance queries, and every cell in the cavity asks.
class SpinSites {
 public:
  /// A site within `reach` of c: a known one, or else the widest point near c when its clearance
  /// exceeds `disc.radius` by a margin (1e-9 of it).  nullopt when there is none.  O(sites) for a
  /// known one; else widest_point_near's cost.
  std::optional<SpinSite> near(const PointClearance& clearance, const SwingDisc& disc, Vec2 c, double reach);
  std::size_t size() const { return sites_.size(); }

 private:
  std::vector<SpinSite> sites_;
};

/// One spin: the poses after `base` (excluded) to the turned pose (included), each joined to the one
/// before by a straight motion that keeps the robot free.
using SpinChain = std::vector<Pose>;

struct SpinOptions {
  /// Orientations of the fan: base.theta + k 2 pi / turns, k = +-1 .. +-turns / 2.
  int turns = 16;
  /// How far from the swing disc's centre a site is looked for, as a fraction of the swing radius.
  double reach = 0.25;
  /// Orientations allowed (the search's bound on theta, which is not wrapped).
  double theta_lo = -INFINITY, theta_hi = INFINITY;
};

/// The spins from `base` about `site` (see the file comment): empty when no translation, straight or
/// along the robot's axes, puts the disc's centre on the site free of the walls.  Every motion of
/// every chain is free for the whole robot (the translation by PoseChecker::translation_free, the
/// turn by the site's margin).  At most five swept-area checks, plus O(turns x steps) poses.
std::vector<SpinChain> spin_chains(const SpinSite& site, const SwingDisc& disc, const PoseChecker& checker,
                                   const Pose& base, const SpinOptions& options = {});

}  // namespace tightfit::detail
