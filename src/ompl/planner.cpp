// CellPlanner as an ompl::base::Planner (planner.hpp).
#include "tightfit/ompl/planner.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "tightfit/ompl/se2.hpp"
#include "tightfit/ompl/termination.hpp"
#include "tightfit/validate.hpp"

namespace tightfit_ompl {

using namespace tightfit;

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;

CellPlannerAdapter::CellPlannerAdapter(const ob::SpaceInformationPtr& si, const Scene& scene, PlannerOptions options)
    : ob::Planner(si, "tightfit"), scene_(scene), options_(std::move(options)) {
  { CellPlanner check(scene_, options_); }  // refuses bad options now, as the constructor promises
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = false;
  specs_.multithreaded = false;
  addPlannerProgressProperty("opened nodes INTEGER", [this] { return std::to_string(opened_.load()); });
  addPlannerProgressProperty("closed cells INTEGER", [this] { return std::to_string(closed_.load()); });
  addPlannerProgressProperty("steps INTEGER", [this] { return std::to_string(steps_.load()); });
}

CellPlannerAdapter::~CellPlannerAdapter() { free_path_states(); }

void CellPlannerAdapter::clear() {
  ob::Planner::clear();
  last_.reset();
  free_path_states();
}

namespace {

/// The path as OMPL states, a step that turns by more than pi split so that OMPL's short-way
/// interpolation moves as tightfit's linear one.
void append_path(const std::vector<Pose>& path, og::PathGeometric& out) {
  ob::State* s = out.getSpaceInformation()->allocState();
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) {
      const double turn = std::fabs(path[i].theta - path[i - 1].theta);
      const int pieces = turn > std::numbers::pi ? static_cast<int>(std::ceil(turn / (0.99 * std::numbers::pi))) : 1;
      for (int k = 1; k < pieces; ++k) {
        to_state(interpolate(path[i - 1], path[i], static_cast<double>(k) / pieces), s);
        out.append(s);
      }
    }
    to_state(path[i], s);
    out.append(s);
  }
  out.getSpaceInformation()->freeState(s);
}

}  // namespace

ob::PlannerStatus CellPlannerAdapter::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const ob::ProblemDefinitionPtr& pdef = getProblemDefinition();
  if (pdef->getStartStateCount() == 0) return ob::PlannerStatus::INVALID_START;
  const auto* goal = dynamic_cast<const ob::GoalState*>(pdef->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  Scene problem = scene_;
  problem.start = from_state(pdef->getStartState(0));
  problem.goal = from_state(goal->getState());
  // The goal at the winding nearest the start (tightfit's goal theta is unwrapped; OMPL's is not).
  problem.goal.theta = problem.start.theta + std::remainder(problem.goal.theta - problem.start.theta, 2.0 * std::numbers::pi);

  PlannerOptions options = options_;
  options.record_cells = true;
  // The progress properties follow the solve in progress (Benchmark samples them while it runs).
  opened_ = 0;
  closed_ = 0;
  options.progress = [this, user = options_.progress](const PlanProgress& p) {
    opened_ = p.opened_nodes;
    closed_ = p.closed_nodes;
    if (user) user(p);
  };
  options.progress_interval_s = std::min(options_.progress_interval_s, 0.01);
  CellPlanner planner(problem, options);
  const Termination term = to_termination(ptc);
  free_path_states();
  last_ = planner.solve(term);
  for (const Pose& q : last_->path) {
    path_states_.push_back(si_->allocState());
    to_state(q, path_states_.back());
  }
  for (const SearchCell& c : last_->cells) {
    cell_states_.push_back(si_->allocState());
    to_state(c.pose, cell_states_.back());
  }
  const PlanStats& st = last_->stats;
  opened_ = st.opened_nodes;
  closed_ = st.closed_nodes;
  steps_ = st.steps;
  switch (last_->status) {
    case PlanStatus::solved: {
      auto path = std::make_shared<og::PathGeometric>(si_);
      append_path(last_->path, *path);
      pdef->addSolutionPath(path, false, 0.0, getName());
      return ob::PlannerStatus::EXACT_SOLUTION;
    }
    case PlanStatus::limit:
      return ob::PlannerStatus::TIMEOUT;
    case PlanStatus::invalid_start:
      return ob::PlannerStatus::INVALID_START;
    case PlanStatus::invalid_goal:
      return ob::PlannerStatus::INVALID_GOAL;
    case PlanStatus::no_path:
      break;
  }
  // (OMPL_INFORM names "ompl::msg", unqualified: it stays OMPL's only outside namespace tightfit.)
  ::ompl::msg::log(__FILE__, __LINE__, ::ompl::msg::LOG_INFO, "%s: no path (%s)", getName().c_str(), last_->reason.c_str());
  return ob::PlannerStatus::ABORT;
}

void CellPlannerAdapter::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  if (!last_) return;
  const PlanStats& s = last_->stats;
  data.properties["opened nodes INTEGER"] = std::to_string(s.opened_nodes);
  data.properties["closed cells INTEGER"] = std::to_string(s.closed_nodes);
  data.properties["cells INTEGER"] = std::to_string(s.cells);
  data.properties["steps INTEGER"] = std::to_string(s.steps);
  data.properties["lps INTEGER"] = std::to_string(s.lps);
  data.properties["cover regions INTEGER"] = std::to_string(s.cover_regions);
  data.properties["cover time REAL"] = std::to_string(s.cover_time_s);
  data.properties["certification time REAL"] = std::to_string(s.validate_time_s);
  // PlannerData keeps pointers to the states (and tells vertices apart by them): they are the
  // adapter's, alive until clear() or the next solve.
  // The search tree first: vertex i is cell i (tag 1), its parent's index is below i.
  for (std::size_t i = 0; i < cell_states_.size(); ++i) {
    data.addVertex(ob::PlannerDataVertex(cell_states_[i], 1));
    const int parent = last_->cells[i].parent;
    if (parent >= 0) data.addEdge(static_cast<unsigned>(parent), static_cast<unsigned>(i));
  }
  // Then the path (tag 0), start and goal marked.
  const auto base = static_cast<unsigned>(cell_states_.size());
  for (std::size_t i = 0; i < path_states_.size(); ++i) {
    const ob::PlannerDataVertex v(path_states_[i], 0);
    if (i == 0) data.addStartVertex(v);
    else if (i + 1 == path_states_.size()) data.addGoalVertex(v);
    else data.addVertex(v);
    if (i > 0) data.addEdge(base + static_cast<unsigned>(i - 1), base + static_cast<unsigned>(i));
  }
}

void CellPlannerAdapter::free_path_states() {
  for (ob::State* s : path_states_) si_->freeState(s);
  path_states_.clear();
  for (ob::State* s : cell_states_) si_->freeState(s);
  cell_states_.clear();
}

}  // namespace tightfit_ompl
