// tightfit's CellPlanner as an ompl::base::Planner, so that OMPL code, SimpleSetup and
// ompl::tools::Benchmark can run it.
#pragma once

#include <ompl/base/Planner.h>

#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

namespace tightfit_ompl {

using tightfit::PlannerOptions;
using tightfit::PlanResult;
using tightfit::Scene;

/// The OMPL problem's geometry is a tightfit scene (its robot, obstacles and boundary; the scene's
/// own start and goal are ignored); the start is the ProblemDefinition's first start state and the
/// goal its ompl::base::GoalState, both SE2 states.  solve(ptc) runs CellPlanner on them under ptc
/// (to_termination) and answers with OMPL's status values:
///   EXACT_SOLUTION  a path, certified for the whole polygon, added to the ProblemDefinition as a
///                   PathGeometric (steps that turn by more than pi are split so that OMPL's
///                   short-way interpolation follows tightfit's motion);
///   TIMEOUT         ptc expired first, or a node or memory limit of the PlannerOptions was hit;
///   INVALID_START / INVALID_GOAL   the robot collides there, or no start / goal state was given;
///   UNRECOGNIZED_GOAL_TYPE   the goal is not a GoalState;
///   ABORT           tightfit's search ended without a path (status no_path).
/// Planner progress properties (ompl::tools::Benchmark samples them from its own thread): "opened
/// nodes INTEGER" and "closed cells INTEGER" of the solve in progress (updated by the search's
/// progress callback, at most every 10 ms), "steps INTEGER" of the last finished solve.
/// getPlannerData: the search tree -- each cell's pose a vertex, an edge from the cell whose move
/// reached it -- and the path's poses as vertices (start and goal marked) with its steps as edges,
/// and the last solve's PlanStats as properties (Benchmark stores them with each run).
class CellPlannerAdapter : public ::ompl::base::Planner {
 public:
  /// Keeps a copy of the scene.  Throws SceneError for bad options (as CellPlanner).
  CellPlannerAdapter(const ::ompl::base::SpaceInformationPtr& si, const Scene& scene, PlannerOptions options = {});
  ~CellPlannerAdapter() override;

  /// Cost: CellPlanner::solve (the free-space cover, the search, the certification); polls ptc with
  /// bounded work between polls.
  ::ompl::base::PlannerStatus solve(const ::ompl::base::PlannerTerminationCondition& ptc) override;
  /// Forgets the last solve (its path and statistics).
  void clear() override;
  void getPlannerData(::ompl::base::PlannerData& data) const override;

  /// The last solve's result (status, reason, path, statistics); null before the first solve.
  const PlanResult* last_result() const { return last_ ? &*last_ : nullptr; }

 private:
  Scene scene_;
  PlannerOptions options_;
  std::optional<PlanResult> last_;
  std::atomic<long> opened_{0}, closed_{0}, steps_{0};
  std::vector<::ompl::base::State*> path_states_;  ///< the last path's states, for getPlannerData
  std::vector<::ompl::base::State*> cell_states_;  ///< the last search tree's cells, likewise
  void free_path_states();
};

}  // namespace tightfit_ompl
