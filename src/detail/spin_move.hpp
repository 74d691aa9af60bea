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
// The scene's spin sites are found once: the pockets of free space where the swing disc fits, from
// a distance transform of the heuristic field's grid, each refined to its widest point c* by a
// pattern search on the exact clearance (find_spin_sites).  A spin move, from a pose whose cell
// cannot turn as far as its rotation range: for the sites within reach of the swing disc's centre,
// nearest first, translate the robot straight to put m at c* (certified by the swept area) and turn
// about c* to each of a fan of orientations.  Straight motions in (x, y, theta) between turned
// poses leave the exact turn by at most |m| (1 - cos(step / 2)), so steps that keep this below the
// disc's margin keep the robot inside the free disc: the spin is certified by construction.
#pragma once

#include <vector>

#include "detail/heuristic_field.hpp"
#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"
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
/// boundary): exact.  O(boundary edges + obstacles) a query, plus the edges of the obstacles whose
/// boxes are nearer than the nearest edge found.
class PointClearance {
 public:
  explicit PointClearance(const Scene& scene);
  /// The distance from p to the nearest obstacle or boundary edge when p is free (inside the
  /// boundary, outside every obstacle); -1 when it is not.
  double operator()(Vec2 p) const;
  /// The distance from p to the nearest obstacle or boundary edge, for a p known to be free (within
  /// the clearance of a free point): the same as operator() without its containment tests.
  double distance(Vec2 p) const;

 private:
  const Scene& scene_;
  std::vector<Box> boxes_;  ///< of the obstacles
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

/// A point where the swing disc fits: a widest point whose clearance exceeds the disc's radius.
using SpinSite = WidestPoint;

/// The least margin of a spin site, as a fraction of the swing disc's radius: a thinner one makes
/// the turn steps, and so the chains, long (at 1e-3 a half turn takes at most about 50 steps).
inline constexpr double kSpinMinMargin = 1e-3;

/// The scene's spin sites: for each connected pocket of the heuristic grid where the swing disc
/// may fit (a grid distance transform from the blocked cells, within 1.5 cells of the disc's
/// radius), its widest point (widest_point_near from the pocket's best cell, exact), kept when the
/// disc fits there with a margin of kSpinMinMargin of its radius.  Every site is exact; a pocket
/// narrower than the grid can tell may be missed (spin moves are extra moves: the search does not
/// need them).  O(N) for the N grid cells, plus a pattern search per pocket.  Built once per scene
/// (environment_state.hpp).
struct SpinSites {
  std::vector<SpinSite> sites;
  bool complete = false;  ///< false when the termination stopped the construction
};
SpinSites find_spin_sites(const HeuristicGrid& grid, const SwingDisc& disc, const PointClearance& clearance,
                          const Termination& termination = Termination());

/// The sites within `reach` of c, nearest first.  O(sites log sites).
std::vector<const SpinSite*> sites_near(const SpinSites& sites, Vec2 c, double reach);

/// One spin: the poses after `base` (excluded) to the turned pose (included), each joined to the one
/// before by a straight motion that keeps the robot free.
using SpinChain = std::vector<Pose>;

struct SpinOptions {
  /// Orientations of the fan: base.theta + k 2 pi / turns, k = +-1 .. +-turns / 2.
  int turns = 16;
  /// How far from the swing disc's centre a site may be, as a multiple of the swing radius: a key
  /// whose bow has just left the slot it came down bow first is 1.5 radii above the cavity's centre,
  /// and still straight (keyhole_0.5: closed cells 377 with a reach of 1 or less, 118 with 2).
  double reach = 2.0;
  /// Orientations allowed (the search's bound on theta, which is not wrapped).
  double theta_lo = -INFINITY, theta_hi = INFINITY;
};

/// The spins from `base` about `site` (see the file comment): empty when the straight translation
/// that puts the disc's centre on the site is not free.  Every motion of every chain is free for the
/// whole robot (the translation by PoseChecker::translation_free, the turn by the site's margin).
/// One swept-area check, plus O(turns x steps) poses.
std::vector<SpinChain> spin_chains(const SpinSite& site, const SwingDisc& disc, const PoseChecker& checker,
                                   const Pose& base, const SpinOptions& options = {});

}  // namespace tightfit::detail
