// Certified path shortening: a planned path made shorter and smoother without losing its certificate.
//
// The search's path is the chain of cell steps it took: it wiggles inside passages and turns back and
// forth.  shorten_path replaces stretches of it by shorter ones -- shortcuts between non-adjacent
// poses (greedy, like OMPL's PathSimplifier::reduceVertices, then between random points of the path,
// like shortcutPath, straightening all coordinates or only theta or only x and y), then local
// smoothing that pulls each pose towards its neighbours' midpoint, then refinement rounds that add
// poses and pull one coordinate at a time, so that a path pinned against a wall slides along it --
// and accepts a replacement only when validate_path certifies the new stretch for the whole robot
// polygon and it is strictly shorter.  Length is the planner's metric: Euclidean in (x, y, R theta),
// R = Scene::robot_radius(), so that turning counts as the distance a point at radius R travels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

/// Length and turning of a path (poses joined by linear interpolation of x, y, theta).
struct PathMeasure {
  double length = 0.0;    ///< sum over segments of sqrt(dx^2 + dy^2 + (R dtheta)^2), R = robot radius
  double rotation = 0.0;  ///< sum over segments of |dtheta|, radians
  std::size_t poses = 0;
};

/// The measure of `path` in `scene`'s metric.  O(poses).
PathMeasure measure_path(const Scene& scene, std::span<const Pose> path);

struct ShortenOptions {
  /// Seed of the random shortcuts (std::mt19937_64, mapped to [0, 1) by bit manipulation, so that the
  /// result is the same on every standard library).
  std::uint64_t seed = 1;
  /// Rounds of (vertex reduction, random shortcuts, smoothing); a round that shortens the path by
  /// less than min_gain of its length ends the work early.
  int max_rounds = 4;
  double min_gain = 1e-3;
  /// A candidate stretch is certified only when it shortens the path by at least this fraction of
  /// the path's length (never less than 1e-12, the rounding guard).  Measured on the corpus
  /// (docs/paths.md): 1e-4 instead of 1e-12 cuts the shortening time 2-12x (Maze_planar 0.073 ->
  /// 0.016 s, keyhole_10 0.49 -> 0.13 s, curved_rail_0.5 1.13 -> 0.10 s of CPU) for lengths within
  /// -0.1 % .. +1.6 %.
  double min_move_gain = 1e-4;
  /// Random shortcut attempts per round: this many per pose of the path at the round's start, at
  /// least 32 (OMPL's shortcutPath tries a fixed number; a per-pose count scales with the path).
  int shortcuts_per_pose = 2;
  /// Pulls tried per pose and smoothing pass (the fractions 1, 1/2, 1/4 ... of the way to the
  /// neighbours' midpoint), and passes per round.
  int smoothing_steps = 3;
  int smoothing_passes = 2;
  /// Refinement rounds after those: split the segments longer than densify_spacing robot diameters,
  /// smooth (up to refine_passes passes, until a pass gains less than min_move_gain, with pulls of x
  /// alone and y alone as well), vertex reduction trying every gap, random shortcuts; a round that
  /// gains less than min_gain ends them.  Measured on the corpus (docs/paths.md): fish 18.52 ->
  /// 17.78, no scene longer, shortening time 1.03 -> 2.14 s of CPU summed over 37 scenes.
  int refine_rounds = 2;
  int refine_passes = 10;
  double densify_spacing = 0.25;
};

struct ShortenResult {
  std::vector<Pose> path;  ///< the shortened path (the input itself when nothing was accepted)
  PathMeasure before, after;
  long certifications = 0;  ///< candidate stretches given to validate_path
  long accepted = 0;        ///< of those, certified and shorter, and put in
  bool stopped = false;     ///< the termination ended the work before its budget did
  double time_s = 0.0;
};

/// Shortens `path` within `scene`.
///
/// Preconditions: path.size() >= 1 (a path of one or two poses is returned as it is).
/// Guarantees:
///  * the result starts and ends with the input's first and last pose, bit for bit;
///  * every stretch that differs from the input was certified by validate_path (the exact policy,
///    tolerance 0) before it was put in, so a path that validate_path certifies stays certified, and
///    each of its segments is certified on its own;
///  * after.length <= before.length, and every accepted change made it strictly shorter (by
///    min_move_gain of its length, except vertex reduction, which also drops poses a straight
///    segment passes through);
///  * deterministic: the same scene, path and options give the same result, unless `termination`
///    expires, which only ends the work sooner (the result is then the best certified path so far; an
///    already expired termination returns the input unchanged).
/// Complexity: the work is bounded by the options, not by time: per round O(n log n) greedy and
/// shortcuts_per_pose * n random candidate stretches, plus at most smoothing_passes * 3 *
/// smoothing_steps * n pulls; per refinement round n splits, at most refine_passes * 5 *
/// smoothing_steps * n' pulls (n' the poses after the splits), O(n'^2) greedy and
/// shortcuts_per_pose * n' random candidates.  Each candidate is a validate_path of a stretch (its cost grows with length /
/// clearance: validate.hpp) after a few pose checks that reject most failing candidates cheaply.
ShortenResult shorten_path(const Scene& scene, std::span<const Pose> path, const ShortenOptions& options,
                           const Termination& termination);

}  // namespace tightfit
