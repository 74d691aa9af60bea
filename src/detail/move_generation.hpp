// Move generation: the candidate motions out of an expanded cell (paper sections 4.6-4.7).
//
// * Facet moves.  Each crossable facet (an artificial wall where the point meets it, a guard's
//   extension, a side of the rotation or translation range) gives two steps: to its centroid, and to
//   its corner nearest the goal drawn a tenth of the way back to the centroid.  The paper moves to the
//   LP optimum, a vertex of the cell that is not unique and leaves the robot in contact with every
//   constraint there; at a facet's centroid only that facet is tight.  A wide facet at a narrow mouth
//   has its useful part (the aligned bar at the bend's arm) at a corner.
// * Extreme rotations: the cell's vertex of least and of greatest rotation, drawn a tenth of the way
//   back to the mean vertex.  Where the walls end the turn before the rotation range does, no facet
//   move reaches that far round.
// * The goal ray: straight towards the goal as far as the cell allows.
// * The guide move: a long translation along the heuristic field's 2-D guide, certified for the
//   whole polygon by its swept area.  A cell spans at most +-R of translation; in an open room this
//   move replaces tens of cells.
// * The continuation: the motion that led into the cell, repeated while the exact motion test
//   certifies it (continued_motion below); the arc move: a turn about a centre of curvature of the
//   walls, repeated the same way (arc_motion below).
// * The guide route (guide_route.hpp): the whole way to the goal along a route of the conservative
//   lattice, pulled straight into certified motions (certified_route below).  Tried at the first
//   expansion: where it passes, A* needs no more cells.
// Steps are in the cell's coordinates (eps_x, eps_y, R alpha) from its base pose; the search shortens
// each with LinearizedCell::step_fraction, which certifies it.
#pragma once

#include <optional>
#include <vector>

#include "detail/heuristic_field.hpp"
#include "tightfit/cell.hpp"
#include "tightfit/validate.hpp"

namespace tightfit::detail {

/// Two steps per crossable facet (centroid, goal-side corner), in facet order, then the two extreme
/// rotations (least alpha, greatest alpha) when the cell has vertices, then the goal ray if it is not
/// empty.  O(F V) for F facets of V vertices each.
std::vector<Vec3> cell_moves(const LinearizedCell& cell, const CellContext& ctx, const Pose& goal);

/// The longest step from the cell's base straight towards `goal` that stays inside every linear
/// constraint and the cell's rotation and translation range; nullopt when it is empty.  Not yet
/// certified (step_fraction does that).  O(constraints).
std::optional<Vec3> goal_ray(const LinearizedCell& cell, const CellContext& ctx, const Pose& goal);

/// The robot at `base` translated (theta fixed) so that the field's robot point reaches the waypoint
/// 64, 32, 16 or 8 grid steps down the field: the farthest whose swept area is free for the whole
/// polygon (PoseChecker::translation_free with no penetration allowed).  nullopt when the field is not
/// available, when no waypoint is farther than `min_length`, or when none is free.  At most four
/// swept-area checks.
std::optional<Pose> guide_move(const HeuristicField& field, const PoseChecker& checker, const Pose& base,
                               double min_length);

/// continued_motion's bound on repetitions.
inline constexpr int kContinuationRepeats = 16;

/// The continuation move: the rigid motion that took the robot from `from` to `to` (a turn by
/// to.theta - from.theta about its fixed point, or a translation) applied again and again, each
/// repetition a straight motion (linear in x, y, theta) that check_motion certifies free: the poses
/// after `to` up to the last certified one, at most `repeats`, none beyond [theta_lo, theta_hi];
/// `termination` is asked before each motion check.
/// Where the walls curve, the cells along them are short (a cell slides along an arc only as far as
/// its linearized constraints stay inside the arc's chords), and the motion that carried the robot
/// into a cell carries it on: the cart round its rail, the wrench along its bent pipe.  O(repeats)
/// motion checks.
std::vector<Pose> continued_motion(const PoseChecker& checker, const Pose& from, const Pose& to,
                                   int repeats = kContinuationRepeats, double theta_lo = -INFINITY,
                                   double theta_hi = INFINITY, const Termination& termination = Termination());

/// A centre of curvature of the scene's walls: where five consecutive vertices of an obstacle or the
/// boundary lie on one circle (three triples with one circumcentre, to 1e-6 of the robot's
/// diameter), each edge turning by less than 30 degrees, its centre, with the least and greatest
/// radius of the walls about it.  A polygon of fewer than six vertices has none (a rectangle's four
/// corners are concyclic).
struct ArcCentre {
  Vec2 centre;
  double r_lo = 0.0, r_hi = 0.0;
};
/// O(vertices).
std::vector<ArcCentre> arc_centres(const Scene& scene);

/// The arc move: the robot turned about `centre` by `step` (signed), again and again while
/// check_motion certifies each straight motion, from `base`: the poses after base, at most
/// `repeats`, none beyond [theta_lo, theta_hi].  A cart sliding round a rail follows the rail's
/// centre of curvature; the cells there are short at any clearance (see continued_motion), and
/// their steps need not be concentric for the continuation to carry on.  O(repeats) motion checks.
std::vector<Pose> arc_motion(const PoseChecker& checker, const Pose& base, Vec2 centre, double step, int repeats,
                             double theta_lo, double theta_hi, const Termination& termination = Termination());

/// certified_route's bound on motion checks.
inline constexpr int kRouteMaxMotionChecks = 256;

/// A chain of poses from `base` (not included) to the last waypoint (included), each joined to the
/// one before by a straight motion (linear in x, y, theta) that check_motion certifies free: from
/// each pose it tries the free waypoint `ahead` on (8 at first, doubled up to 64 after a certified
/// motion, halved after a failed one), skipping waypoints in collision.  nullopt when the next
/// waypoint's motion fails, after `max_checks` motion checks, or once `termination` expired (asked
/// before each motion check).  Every pose returned is free and every motion certified, whatever the
/// waypoints.
std::optional<std::vector<Pose>> certified_route(const PoseChecker& checker, const Pose& base,
                                                 const std::vector<Pose>& waypoints,
                                                 int max_checks = kRouteMaxMotionChecks,
                                                 const Termination& termination = Termination());

}  // namespace tightfit::detail
