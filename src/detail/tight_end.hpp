// Which end of a query is the tight one (docs/planner.md, "Searching from the tight end").
//
// Insertion tasks are tight at one end: a cart that wraps a rail can hardly move but along it.  The
// measure is how far the robot can translate from the pose before it touches anything, averaged
// over directions: a mean reach.  It is a property of the pose and the walls alone.  The volume of
// the linearized cell at the pose is not: it also depends on the cover.  Beside a ring of 100 edges
// every region is a thin strip; on curved_rail_s110_0_10 (scripts/make_user_scenes.py --seed 110)
// the start, in the open, has a cell of 2e-4 of the full range, only 7x the goal's on the rail,
// where the reach says 10x as free (1.1 R against 0.11 R).  Forward that scene takes 19,103 cells
// and 28 s, from the goal 53 cells.
#pragma once

#include "tightfit/geometry.hpp"
#include "tightfit/termination.hpp"
#include "tightfit/validate.hpp"

namespace tightfit::detail {

/// Directions of mean_reach: every 45 degrees, from +x.
inline constexpr int kReachDirections = 8;
/// Halvings of mean_reach's bisection: a reach is known to cap / 2^kReachHalvings.
inline constexpr int kReachHalvings = 6;

/// The mean over kReachDirections directions (every 45 degrees from +x, in the plane; theta fixed)
/// of the longest translation from q, up to `cap`, that PoseChecker::translation_free certifies
/// free (no penetration): `cap` when free all the way, else a bisection to cap / 2^kReachHalvings,
/// rounding down (a certified length).  0 when q itself is in collision, or in contact all round.
/// Precondition: cap > 0.  At most kReachDirections (1 + kReachHalvings) translation checks; stops
/// (and returns what it has, low) once `termination` expired, asked before each check.
double mean_reach(const PoseChecker& checker, const Pose& q, double cap, const Termination& termination = Termination());

/// The tight-end rule: search from the goal when the start's mean reach (cap 2 R) is more than
/// kTightEndRatio times the goal's.  Measured: every curved rail, shipped and generated
/// (scripts/make_user_scenes.py, seeds 5, 13, 41, 101-110 and 2026, at 10 % and 0.5 %; 111 scenes)
/// has a start / goal ratio of 4.1 or more; every other scene (the corpus, OMPL.app's seven and the
/// generated keyholes, mazes and open rooms: 169 scenes) 1.9 or less.  The 640 keyholes and curved
/// rails of seeds 101-110, 201-210 and 301-320 (bench/unseen_families.py) all plan within 0.9 s.
inline constexpr double kTightEndRatio = 3.0;

}  // namespace tightfit::detail
