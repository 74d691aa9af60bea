// The guide route: one long certified way to the goal, tried before A* builds its cells.
//
// In open space A* over cells a robot radius wide needs a cell per radius of the way (OMPL.app's
// RandomPolygons: 212 cells for a route a sampling planner finds with a few straight motions).  The
// route is a shortest path on a *conservative* (x, y, theta) lattice -- PoseLattice with the robot's
// footprint grown by sqrt(1/2) pixel, so that every point of the robot lies in a footprint pixel and a
// free node's pose misses the obstacle pixels, hence the obstacles -- found by A* guided by the 2-D
// field, then pulled straight into a few motions each certified for the whole polygon by check_motion
// (move_generation.hpp, certified_route).  Where the lattice has no route (every passage narrower than
// a few pixels, as in the tight scenes) or a motion fails, the search goes on with its cells:
// the route never prunes anything, so no_path still means the cells were exhausted.
//
// Cost: the lattice once per scene, as PoseLattice (pose_field.hpp); per query O(E log E) for the E
// lattice nodes A* expands (at most max_expansions), then at most certified_route's motion checks.
#pragma once

#include <vector>

#include "detail/heuristic_field.hpp"
#include "detail/pose_field.hpp"
#include "tightfit/termination.hpp"

namespace tightfit::detail {

/// The footprint's inset of the conservative lattice, in pixels: -sqrt(1/2) less a margin for rounding.
inline constexpr double kRouteFootprintDepth = -0.75;

/// The lattice's pixel is the robot's diameter over kRoutePixelsPerDiameter, or larger where the
/// lattice would have more than kRouteMaxPixels pixels per orientation; kRouteOrientations
/// orientations.  The grown footprint closes gaps narrower than the robot's width plus about
/// 2 x 0.75 pixels (a fifth of its diameter), and the turn-safe level more.  The lattice's cost goes
/// as the cube of the pixels per diameter: callgrind instructions of a whole plan (Environment::plan)
/// with 12 / 10 / 8 pixels per diameter and 24 / 16 / 16 orientations on OMPL.app's problems:
/// Barriers 279 / 106 / 64 M (349 M without the route), RandomPolygons 125 / 87 / 80 M (200 M),
/// UniqueSolutionMaze 203 / 139 / 110 M (494 M); all seven solved by the route at each.
inline constexpr double kRoutePixelsPerDiameter = 8.0;
inline constexpr long kRouteMaxPixels = 1L << 18;
inline constexpr int kRouteOrientations = 16;
/// lattice_route's bound on A* expansions.
inline constexpr long kRouteMaxExpansions = 50000;

/// The pixel of `scene`'s route lattice.  O(1).
double route_pixel(const Scene& scene);

/// The conservative lattice (see above) of `scene`.  O(K P F / 64), as build_pose_lattice.
PoseLattice build_route_lattice(const Scene& scene, const FreeSpaceCover& cover,
                                const Termination& termination = Termination());

/// A shortest lattice path (translation plus rotation_weight times rotation) from start's node to
/// goal's node, by weighted A* with the 2-D `field`'s distance (or the octile distance where it is not
/// available) as heuristic: the poses of its nodes but the goal's (the robot's origin at the pixel's
/// centre, theta unwrapped to within half a step of the pose before), then `goal` itself.  An end
/// whose node is blocked starts from the nearest free node within two pixels instead.  Empty when
/// there is none, when there is no path, after `max_expansions`, or when the path's turns add up
/// to the goal's orientation only modulo a full turn.  Not
/// certified: a free node's pose is free, the steps between nodes are not checked.  Polls
/// `termination` every 256 expansions and gives up (empty) once it expired.  Measured expansions:
/// OMPL.app's Barriers 15,409, UniqueSolutionMaze 7,733, the others 148-1,824.
std::vector<Pose> lattice_route(const PoseLattice& lattice, const HeuristicField* field, double rotation_weight,
                                const Pose& start, const Pose& goal, long max_expansions = kRouteMaxExpansions,
                                const Termination& termination = Termination());

}  // namespace tightfit::detail
