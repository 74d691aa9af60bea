// CellPlanner: A* over linearized configuration-space cells (paper sections 4.3-4.8).
//
// The contract follows OMPL's: the problem (a Scene) is apart from the planner; setup() builds what
// does not depend on the query (the free-space cover), solve(termination) plans, clear() forgets the
// search so that the planner can be reused.  Planning outcomes are values (PlanStatus), never
// exceptions; misuse and malformed input throw at the boundary.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

class FreeSpaceCover;
class Environment;

enum class PlanStatus { solved, no_path, limit, invalid_start, invalid_goal };
/// "solved", "no_path", "limit", "invalid_start", "invalid_goal" -- the path file's status strings.
const char* to_string(PlanStatus s);

/// What the search reports while it runs (PlannerOptions::progress).
struct PlanProgress {
  long opened_nodes = 0;  ///< cells constructed so far (both searches, when the careful one runs)
  long closed_nodes = 0;  ///< cells expanded so far
  /// The smallest distance (x, y and R theta) from a closed cell's pose to the search's target (the
  /// goal, or the start when the search runs from the goal); infinite before the first cell.
  double best_remaining = INFINITY;
  double elapsed_s = 0.0;  ///< since the search began (the cover and the fields are built before it)
};

/// Planner settings with their defaults in place (Box2D style).  A scene's "tightfit" key may set the
/// same fields by name (see options_from_scene).
struct PlannerOptions {
  /// Robot points (section 4.1): the robot's vertices, plus samples on its edges so that there are at
  /// least this many points.  0 = the robot's vertices only; the cells are exact for the polygon
  /// either way (robot vertices stay in free regions, obstacle vertices outside robot edges).  At most
  /// max_robot_points (the scene key, the CLI flag and the constructor refuse more).
  int robot_points = 0;
  /// Every cell costs O(points) rows and is built between two polls of the termination, so the count
  /// bounds the longest stretch without a poll (docs/limits.md: about 28 ms per cell of rail.json at
  /// this bound; at 100,000 points the first cells took over a second each).
  static constexpr int max_robot_points = 10'000;
  /// Largest rotation of a cell, radians (section 4.6).  0 = 0.2.  The margin it costs is
  /// proportional to the rotation actually made (cell.hpp), so a large value is cheap.
  double alpha_max = 0.0;
  /// Half-width of a cell's translation range, like alpha_max for rotation.  0 = the robot radius.
  double step = 0.0;
  /// Weight of the heuristic in f = g + w h.  1 is plain A* (the paper's choice); the default 4
  /// (weighted A*) is what makes the Table I scenes solve in under a second -- docs/planner.md has the
  /// measurements.  Paths are then at most w times longer than the shortest in the cell graph.
  double heuristic_weight = 4.0;
  /// Wall-clock limit of solve() (<= 0: none), for all of it: building the cover, the search and
  /// certifying the path each poll the Termination (docs/limits.md has the measured overrun).
  double time_limit_s = 60.0;
  long max_nodes = 2'000'000;   ///< limit on opened nodes (cells constructed)
  /// Limit on the memory the search holds, in MiB, by the planner's own count of its containers (the
  /// nodes with their names, facets and pending moves, the open list and the cell index; the cover is
  /// not counted: it is sized by the scene, not the search).  Reaching it ends solve() with `limit`.
  /// About 3 KiB per opened node on fish.json (the count tracks the process's resident-memory growth
  /// there), so the default allows over a million nodes; a std::bad_alloc anywhere in solve() also
  /// ends it with `limit` (docs/limits.md).
  double max_memory_mb = 4096.0;
  bool certify = true;          ///< run validate_path on the result before calling it solved
  /// Shorten and smooth a solved path before certifying it (shorten.hpp): every changed stretch is
  /// certified on its own, within the same termination (at most half of the time left, so that the
  /// final certification has the rest).  false keeps the search's raw cell steps (--raw-path).
  bool shorten = true;
  /// Called from the search loop, on the thread that runs solve(), where the search polls its
  /// termination (before each expansion), at most once per progress_interval_s and once more when
  /// the search ends.  It must be cheap and must not call back into the planner.  Empty: not called.
  /// Not read from a scene file.
  std::function<void(const PlanProgress&)> progress;
  double progress_interval_s = 0.1;  ///< the rate limit of `progress`, seconds
  /// Fill PlanResult::cells with the search tree.  Off by default: it copies every node (a pose and
  /// an index each) at the end of the search.  The OMPL adapter turns it on for its planner data.
  /// Not read from a scene file.
  bool record_cells = false;
};

/// Reads the scene's "tightfit" settings over `base` (unknown keys are rejected with SceneError).
PlannerOptions options_from_scene(const Scene& scene, PlannerOptions base = {});

/// The accepted ranges of the cell's size settings -- the one source of truth for
/// options_from_scene, the CellPlanner constructor and the CLI.  The planner drops moves shorter
/// than 10^-3 of the robot's diameter D (they only creep towards a pinch point: docs/planner.md,
/// "Moves"), so a cell must be able to move the robot farther than that:
///  * alpha_max (rotation weighted by R, the largest vertex distance from the origin, and D <= 2R):
///    0 (the default, 0.2) or [kMinAlphaMax, 0.5] radians;
///  * step: 0 (the default, R) or [min_step(scene), SceneLimits::max_abs_coordinate].
/// Smaller values used to end with no_path after two cells in an empty box.
inline constexpr double kMinAlphaMax = 2e-3;
inline constexpr double kMaxAlphaMax = 0.5;
/// The smallest step that moves the robot: 10^-3 of its diameter.  O(n^2) for n robot vertices.
double min_step(const Scene& scene);
/// Empty when `value` is in the range of setting `key` ("alpha_max" or "step"), else the message
/// (without the setting's name), e.g. "1e-12 is outside [0.002, 0.5] radians (0: the default 0.2);
/// 0.002 is the smallest that works: ...".  Numbers in their shortest round-trip form.
std::string setting_range_error(const Scene& scene, const std::string& key, double value);
/// setting_range_error for alpha_max, whose range does not depend on the scene.  O(1).
std::string alpha_max_range_error(double value);

struct PlanStats {
  long opened_nodes = 0;  ///< cells constructed (pushed on the open list)
  long closed_nodes = 0;  ///< cells expanded
  long steps = 0;         ///< motion steps in the returned path
  long cells = 0;         ///< distinct cells named
  long lps = 0;           ///< linear programs / polytope constructions solved
  long robot_points = 0;
  long cover_regions = 0;
  double alpha_max = 0.0;
  double time_s = 0.0;
  double cover_time_s = 0.0;
  double validate_time_s = 0.0;
  double field_time_s = 0.0;  ///< building the heuristic's 2-D cost-to-go field
  /// The search ran from the goal to the start (a tight goal, a loose start: the insertion case);
  /// the path is reported from start to goal all the same.
  bool searched_from_goal = false;
  /// The path's length in (x, y, R theta), its total rotation |dtheta| (radians) and its pose count,
  /// as the search returned it (raw_) and as returned (after shortening; equal when shorten is off).
  double raw_length = 0.0, raw_rotation = 0.0, length = 0.0, rotation = 0.0;
  long raw_poses = 0, poses = 0;
  double shorten_time_s = 0.0;  ///< spent shortening (inside time_s)
};

/// One cell the search constructed (PlannerOptions::record_cells): the pose it was built about and
/// the index, in PlanResult::cells, of the cell whose move reached it (-1 for the root).
struct SearchCell {
  Pose pose;
  int parent = -1;
};

struct PlanResult {
  PlanStatus status = PlanStatus::no_path;
  std::string reason;       ///< human-readable detail
  std::vector<Pose> path;   ///< when solved: starts exactly at the start, ends exactly at the goal
  PlanStats stats;
  /// With PlannerOptions::record_cells: the tree of the last search (the careful one when it ran,
  /// docs/planner.md), rooted at the start, or at the goal when stats.searched_from_goal; parents
  /// come before their children.  Empty otherwise, and when a limit on memory ended the search.
  std::vector<SearchCell> cells;
};

/// Fault injection for the tests of the internal-error path only: while true, solve() treats every
/// solved path as failing certification and throws its InternalError, as a bug in the cells would.
/// The CLI sets it when the environment has TIGHTFIT_INJECT_FAULT=certify (docs/limits.md).
extern std::atomic<bool> inject_certification_failure;

/// One scene's one query (scene.start to scene.goal): a thin wrapper over an Environment
/// (environment.hpp) built from the scene at the first setup() or solve(), and one query planned
/// in it per solve().  For many queries of one scene, or queries from several threads, use an
/// Environment directly.  Not thread-safe itself (one planner per thread, or one Environment).
class CellPlanner {
 public:
  /// The planner keeps a reference: `scene` must outlive it.  Throws SceneError for bad options.
  explicit CellPlanner(const Scene& scene, PlannerOptions options = {});
  ~CellPlanner();
  CellPlanner(const CellPlanner&) = delete;
  CellPlanner& operator=(const CellPlanner&) = delete;

  /// Builds the free-space cover and the environment's other per-scene parts (once; solve() calls it
  /// if needed).
  void setup();
  /// The same, polling `termination`: false when it expired first (nothing is kept but a complete
  /// cover; a later call resumes from there).  The CLI builds the cover of a picture this way after
  /// a solve that did not.
  bool setup(const Termination& termination);
  /// Forgets the last search; the cover is kept.
  void clear();
  /// Plans from scene.start to scene.goal (Environment::plan).  Never throws for a planning outcome: the termination's
  /// deadline or stop request, max_nodes, max_memory_mb and std::bad_alloc give `limit` with the
  /// statistics so far, and the planner stays usable.  Builds the cover first if setup() was not called,
  /// polling the termination meanwhile.  Throws InternalError (a std::logic_error) on an internal
  /// failure, e.g. a planned path that fails certification, with the scene and the poses at fault.
  PlanResult solve(const Termination& termination);
  PlanResult solve();  ///< with options.time_limit_s

  const FreeSpaceCover* cover() const;  ///< null before setup()
  const PlannerOptions& options() const { return options_; }

 private:
  const Environment& environment();  ///< made from scene_ on first use
  const Scene& scene_;
  PlannerOptions options_;
  std::unique_ptr<Environment> env_;
};

}  // namespace tightfit
