// Random tight scenes with a known feasible route, for the stress test (tests/property/stress_test.cpp)
// and the stress bench (bench/stress.cpp).
//
// A scene is built around its route: a random star-shaped, non-convex robot; chambers (discs the
// robot can turn in, about its frame origin) joined by 1-3 straight corridor legs.  On each leg the
// robot holds the orientation at which it is narrowest across the leg, and the corridor is exactly
// that width plus clearance x D wide (D = robot diameter, the largest distance between two of its
// vertices -- examples/scenes/README.md's convention), so the corridor is a passage of the chosen
// clearance.  The obstacles are random polygons built on the boundary of the free region (chambers
// and corridors): a straight or tangent-polygon inner side on that boundary, a jagged outer side;
// they overlap at the corners, so the free region is closed.  The whole scene is rotated by a random
// angle, so no edge is axis-aligned by construction.  Every emitted scene has been loaded through
// tightfit::parse_scene and its route certified by tightfit::validate_path; candidates that fail are
// discarded and counted.
//
// Deterministic: the random numbers come from std::mt19937_64 (whose output the C++ standard fixes)
// mapped to [0, 1) by bit manipulation, never from <random>'s distributions, whose algorithms vary
// between standard libraries.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"

namespace tightfit_stress {

/// The clearances the stress test and bench cycle through (scene i gets kClearanceMix[i % 6]).
inline constexpr double kClearanceMix[] = {0.1, 0.05, 0.03, 0.02, 0.01, 0.005};

struct RandomSceneOptions {
  /// (passage width - robot width across it) / robot diameter.  Precondition: 0 < clearance <= 0.5.
  double clearance = 0.01;
  int min_legs = 1;  ///< corridor legs between the start and the goal chamber, 1 <= min <= max
  int max_legs = 3;
  int max_attempts = 200;  ///< candidates tried before giving up (std::runtime_error)
};

/// Why candidates were discarded (summed over the attempts of one scene).
struct RejectCounts {
  int self_approach = 0;   ///< route legs or chambers too close to each other
  int degenerate = 0;      ///< a tiny boundary piece or an ambiguous corner of the free region
  int short_corridor = 0;  ///< a leg too short to hold the whole robot between its walls
  int intrusion = 0;       ///< an obstacle piece could not be kept out of the free region
  int scene_error = 0;     ///< tightfit::parse_scene rejected the scene (e.g. a self-touching polygon)
  int route_invalid = 0;   ///< tightfit::validate_path did not certify the route
  int total() const { return self_approach + degenerate + short_corridor + intrusion + scene_error + route_invalid; }
};

struct RandomScene {
  std::uint64_t seed = 0;
  double clearance = 0.0;
  int legs = 0;
  int attempts = 0;           ///< candidates generated, including the one returned
  RejectCounts rejected;
  std::string last_scene_error;  ///< the loader's message for the last scene_error rejection
  nlohmann::json json;        ///< the scene file (exact doubles: parse_scene(json) == scene)
  tightfit::Scene scene;      ///< parse_scene(json)
  std::vector<tightfit::Pose> route;  ///< certified: first pose = scene.start, last = scene.goal
  /// Per leg, a pose on the route where the whole robot is between the corridor's walls, exactly
  /// clearance * D / 2 from each (where the passage is tightest).
  std::vector<tightfit::Pose> tight_poses;
};

/// The scene for (seed, options): the same inputs give the same scene, byte for byte.
/// Throws std::invalid_argument for options out of range, std::runtime_error when max_attempts
/// candidates all fail.  Cost: about a millisecond per candidate (mostly validate_path).
RandomScene make_random_scene(std::uint64_t seed, const RandomSceneOptions& options = {});

/// A route as a path file ("status": "solved"), e.g. for tests/oracle/validate_path.py.
nlohmann::json route_to_path_json(const std::vector<tightfit::Pose>& route);

}  // namespace tightfit_stress
