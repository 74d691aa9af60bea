// Environment: what a scene's queries share -- the robot, obstacles, boundary and planner settings,
// and the per-scene structures built from them once -- apart from the queries (start, goal) planned
// against it.  OMPL draws the same line between SpaceInformation and ProblemDefinition.
//
// Per scene (built once, by setup() or the first plan()): the free-space cover (section 4.1), the
// robot's points and convex pieces (the cell context, section 4.3), the robot's inscribed disc (the
// heuristic field's erosion) and the pose checker.  Per query: the 2-D heuristic field and the pose
// field (both are cost-to-go fields from the query's goal), the cell index, the nodes and the open
// list.  So a second query costs its search only; bench/queries.cpp prints the ratio.
//
// Thread safety: every member function is const and may be called from any number of threads at
// once.  setup() runs once: a thread that finds another building waits, polling its own termination;
// if the builder's termination expires, the next caller builds afresh.  After setup the environment
// is immutable; each plan() has its own search state and its own Termination.
#pragma once

#include <memory>
#include <vector>

#include "tightfit/geometry.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit {

class FreeSpaceCover;

class Environment {
 public:
  /// Keeps its own copy of `scene` (start and goal are only the default query).  Throws SceneError
  /// for options out of range, with the same messages as CellPlanner's constructor.  O(scene size);
  /// builds nothing yet.
  explicit Environment(Scene scene, PlannerOptions options = {});
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  /// The per-scene structures (above), built once; polls `termination` while building and returns
  /// false when it expired first (nothing is kept; a later call starts afresh).  True at once when
  /// already built.  Thread-safe.  Cost: the cover's, O(m log m) for m polygon edges, plus the
  /// robot's convex decomposition, O(n^3) for n robot vertices.
  bool setup(const Termination& termination = Termination()) const;
  /// Whether setup() has completed.  O(1).
  bool ready() const;

  /// Plans `query`, building the per-scene structures first if need be (polling `termination`).  As
  /// CellPlanner::solve: outcomes are values (invalid_start / invalid_goal for a pose in collision,
  /// limit for the termination, max_nodes, max_memory_mb or std::bad_alloc), a solved path starts
  /// exactly at query.start and ends exactly at query.goal and is certified for the whole robot
  /// (unless options.certify is off), and InternalError is thrown on an internal failure.  The
  /// result equals that of a fresh CellPlanner on the scene with this start and goal (timings
  /// aside).  Thread-safe: concurrent calls share only the immutable per-scene structures.
  PlanResult plan(const Query& query, const Termination& termination) const;
  PlanResult plan(const Query& query) const;  ///< with options().time_limit_s

  const Scene& scene() const;
  const PlannerOptions& options() const;
  /// The cover; null before setup() has completed.
  const FreeSpaceCover* cover() const;
  /// Wall-clock seconds setup() spent on the cover (0 before).
  double cover_time_s() const;

  /// The checks of CellPlanner's constructor: throws SceneError naming the setting out of range.
  static void check_options(const Scene& scene, const PlannerOptions& options);

  struct Built;  ///< src/detail/environment_state.hpp
  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace tightfit
