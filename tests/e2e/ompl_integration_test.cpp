// tightfit::ompl inside OMPL: the certified motion validator's contract, RRT-Connect under it (every
// path it returns, raw and simplified, is certified by validate_path), and CellPlanner as an OMPL
// planner (statuses, planner data, termination, ompl::tools::Benchmark).
#include <gtest/gtest.h>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "tightfit/ompl/motion_validator.hpp"
#include "tightfit/ompl/planner.hpp"
#include "tightfit/ompl/se2.hpp"
#include "tightfit/ompl/state_validity.hpp"
#include "tightfit/ompl/termination.hpp"
#include "tightfit/path.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

namespace ob = ::ompl::base;
namespace og = ::ompl::geometric;
namespace to = tightfit_ompl;

Scene easy_scene() {
  return parse_scene(nlohmann::json::parse(R"({
    "robot": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "obstacles": [[[4, 4], [6, 4], [6, 6], [4, 6]]],
    "boundary": [[0, 0], [10, 0], [10, 10], [0, 10]],
    "start": [2, 5, 0], "goal": [8, 5, 0]
  })"));
}

Scene corpus(const std::string& name) { return load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json"); }

/// A SimpleSetup on `scene` with tightfit's state validity checker and certified motion validator.
std::unique_ptr<og::SimpleSetup> certified_setup(const Scene& scene) {
  auto ss = std::make_unique<og::SimpleSetup>(to::make_space(scene));
  const ob::SpaceInformationPtr& si = ss->getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<to::StateValidityChecker>(si, scene));
  si->setMotionValidator(std::make_shared<to::CertifiedMotionValidator>(si, scene));
  ob::ScopedState<> start(ss->getStateSpace()), goal(ss->getStateSpace());
  to::to_state(scene.start, start.get());
  to::to_state(scene.goal, goal.get());
  ss->setStartAndGoalStates(start, goal, 1e-9 * scene.robot_diameter());
  return ss;
}

/// validate_path on an OMPL path (OMPL's interpolation; ends compared with theta modulo 2 pi).
Validation certify(const Scene& scene, const og::PathGeometric& p) {
  std::vector<Pose> states;
  for (std::size_t i = 0; i < p.getStateCount(); ++i) states.push_back(to::from_state(p.getState(i)));
  ValidationOptions vo;
  vo.endpoint_digits = 15;
  return validate_path(scene, short_way_round(states), vo);
}

class OmplIntegration : public ::testing::Test {
 protected:
  void SetUp() override { ::ompl::msg::setLogLevel(::ompl::msg::LOG_WARN); }
};

TEST_F(OmplIntegration, MotionValidatorFillsTheLastValidStateAndCounts) {
  const Scene scene = easy_scene();
  auto space = to::make_space(scene);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<to::StateValidityChecker>(si, scene));
  auto mv = std::make_shared<to::CertifiedMotionValidator>(si, scene);
  si->setMotionValidator(mv);
  si->setup();
  ob::ScopedState<> a(space), b(space), c(space), last(space);
  to::to_state({2, 5, 0}, a.get());
  to::to_state({8, 5, 0}, b.get());   // straight through the obstacle: the robot enters at x = 3.5
  to::to_state({2, 2, 0}, c.get());   // below it: free
  std::pair<ob::State*, double> lv{last.get(), -1.0};
  EXPECT_FALSE(mv->checkMotion(a.get(), b.get(), lv));
  EXPECT_NEAR(lv.second, 0.25, 1e-5);
  EXPECT_LE(lv.second, 0.25 + 1e-12);  // certified free up to there, never past the contact
  EXPECT_NEAR(to::from_state(last.get()).x, 3.5, 1e-4);
  EXPECT_TRUE(si->isValid(last.get()));
  EXPECT_TRUE(mv->checkMotion(a.get(), c.get()));
  EXPECT_FALSE(mv->checkMotion(a.get(), b.get()));
  EXPECT_EQ(mv->getValidMotionCount(), 1u);
  EXPECT_EQ(mv->getInvalidMotionCount(), 2u);
}

TEST_F(OmplIntegration, MotionValidatorTurnsTheShortWayRoundAsOmpl) {
  // A long thin robot in a corridor 1.2 wide: turning from 3 to -3 through pi sweeps 0.28 rad and
  // fits; turning the long way (-6 rad) would hit the walls.  OMPL's interpolation is the short way.
  const Scene scene = parse_scene(nlohmann::json::parse(R"({
    "robot": [[-2, -0.1], [2, -0.1], [2, 0.1], [-2, 0.1]],
    "obstacles": [],
    "boundary": [[-10, -0.6], [10, -0.6], [10, 0.6], [-10, 0.6]],
    "start": [0, 0, 3.0], "goal": [0, 0, -3.0]
  })"));
  auto space = to::make_space(scene);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  auto mv = std::make_shared<to::CertifiedMotionValidator>(si, scene);
  ob::ScopedState<> a(space), b(space);
  to::to_state({0, 0, 3.0}, a.get());
  to::to_state({0, 0, -3.0}, b.get());
  EXPECT_TRUE(mv->checkMotion(a.get(), b.get()));
  // The same end poses joined linearly by tightfit (-6 rad) collide: the check does follow OMPL.
  EXPECT_FALSE(check_motion(PoseChecker(scene), {0, 0, 3.0}, {0, 0, -3.0}).free);
}

TEST_F(OmplIntegration, RrtConnectUnderTheCertifiedValidatorReturnsOnlyCertifiedPaths) {
  int solved = 0;
  for (const std::string name : {"peg_slot_10", "bend_10", "open_room"}) {
    const Scene scene = corpus(name);
    for (int run = 0; run < 3; ++run) {
      SCOPED_TRACE(name + " run " + std::to_string(run));
      auto ss = certified_setup(scene);
      ss->setPlanner(std::make_shared<og::RRTConnect>(ss->getSpaceInformation()));
      const ob::PlannerStatus status = ss->solve(10.0);
      if (status != ob::PlannerStatus::EXACT_SOLUTION) continue;
      ++solved;
      const Validation raw = certify(scene, ss->getSolutionPath());
      EXPECT_TRUE(raw.valid) << raw.reason;
      ss->simplifySolution(1.0);  // shortcutting and smoothing check their motions with it too
      const Validation simplified = certify(scene, ss->getSolutionPath());
      EXPECT_TRUE(simplified.valid) << simplified.reason;
    }
  }
  EXPECT_GE(solved, 3) << "too few solved runs to say anything";
}

TEST_F(OmplIntegration, AdapterSolvesAndReportsPlannerData) {
  const Scene scene = corpus("peg_slot_10");
  auto ss = certified_setup(scene);
  PlannerOptions options = options_from_scene(scene);
  // The progress properties follow the solve in progress: read from inside the search's own
  // progress callback, they give the counts it reports.
  std::shared_ptr<to::CellPlannerAdapter> adapter;
  long reports = 0, agreed = 0;
  options.progress = [&](const PlanProgress& pr) {
    ++reports;
    const auto& props = adapter->getPlannerProgressProperties();
    if (props.at("closed cells INTEGER")() == std::to_string(pr.closed_nodes) &&
        props.at("opened nodes INTEGER")() == std::to_string(pr.opened_nodes))
      ++agreed;
  };
  adapter = std::make_shared<to::CellPlannerAdapter>(ss->getSpaceInformation(), scene, options);
  ss->setPlanner(adapter);
  ASSERT_EQ(ss->solve(60.0), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_GE(reports, 1);  // at least the final report
  EXPECT_EQ(agreed, reports);
  const og::PathGeometric& p = ss->getSolutionPath();
  const Validation v = certify(scene, p);
  EXPECT_TRUE(v.valid) << v.reason;
  const PlanResult* last = adapter->last_result();
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->path.size(), p.getStateCount());
  // The planner data: the search tree (every cell the search built, an edge from the cell whose
  // move reached it), then the path.
  const std::size_t cells = last->cells.size();
  EXPECT_EQ(static_cast<long>(cells), last->stats.opened_nodes);
  std::size_t roots = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    const int parent = last->cells[i].parent;
    if (parent < 0) {
      ++roots;
    } else {
      EXPECT_LT(static_cast<std::size_t>(parent), i);
    }
  }
  EXPECT_EQ(roots, 1u);
  ob::PlannerData pd(ss->getSpaceInformation());
  ss->getPlannerData(pd);
  EXPECT_EQ(pd.numVertices(), cells + p.getStateCount());
  EXPECT_EQ(pd.numEdges(), (cells - roots) + (p.getStateCount() - 1));
  for (std::size_t i = 0; i < cells; ++i) {
    const Pose q = to::from_state(pd.getVertex(static_cast<unsigned>(i)).getState());
    EXPECT_EQ(q.x, last->cells[i].pose.x);
    EXPECT_EQ(q.y, last->cells[i].pose.y);
    if (last->cells[i].parent >= 0) {
      EXPECT_TRUE(pd.edgeExists(static_cast<unsigned>(last->cells[i].parent), static_cast<unsigned>(i)));
    }
  }
  EXPECT_EQ(pd.numStartVertices(), 1u);
  EXPECT_EQ(pd.numGoalVertices(), 1u);
  EXPECT_EQ(pd.properties.at("closed cells INTEGER"), std::to_string(adapter->last_result()->stats.closed_nodes));
  EXPECT_GT(std::stol(pd.properties.at("closed cells INTEGER")), 0);
  // After the solve, the progress properties report the finished solve.
  const auto& props = adapter->getPlannerProgressProperties();
  ASSERT_EQ(props.count("closed cells INTEGER"), 1u);
  EXPECT_EQ(props.at("closed cells INTEGER")(), pd.properties.at("closed cells INTEGER"));
}

TEST_F(OmplIntegration, AdapterReportsInvalidStartAndGoal) {
  const Scene scene = easy_scene();
  for (const bool bad_start : {true, false}) {
    auto ss = certified_setup(scene);
    ob::ScopedState<> start(ss->getStateSpace()), goal(ss->getStateSpace());
    to::to_state(bad_start ? Pose{5, 5, 0} : scene.start, start.get());
    to::to_state(bad_start ? scene.goal : Pose{5, 5, 0}, goal.get());
    ss->setStartAndGoalStates(start, goal);
    ss->setPlanner(std::make_shared<to::CellPlannerAdapter>(ss->getSpaceInformation(), scene));
    ss->setup();
    // Straight from the planner: SimpleSetup's own checks of the start would answer first.
    const ob::PlannerStatus s = ss->getPlanner()->solve(ob::timedPlannerTerminationCondition(10.0));
    EXPECT_EQ(s, bad_start ? ob::PlannerStatus::INVALID_START : ob::PlannerStatus::INVALID_GOAL) << s.asString();
  }
}

TEST_F(OmplIntegration, AdapterStopsWithinTheTerminationCondition) {
  const Scene scene = corpus("keyhole_0.5");  // about 2 s of planning
  auto ss = certified_setup(scene);
  ss->setPlanner(std::make_shared<to::CellPlannerAdapter>(ss->getSpaceInformation(), scene, options_from_scene(scene)));
  ss->setup();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus s = ss->solve(0.05);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(s, ob::PlannerStatus::TIMEOUT) << s.asString();
  EXPECT_LT(took, 10.0);  // it stops (the bound is generous: the machine is shared)
  // A condition raised from outside stops it as well.
  bool stop = true;
  const ob::PlannerTerminationCondition ptc([&stop] { return stop; });
  EXPECT_TRUE(to::to_termination(ptc).expired());
  EXPECT_EQ(ss->getPlanner()->solve(ptc), ob::PlannerStatus::TIMEOUT);
}

TEST_F(OmplIntegration, AdapterSolvesAClearanceFamilyAtHalfAPercentInsideBenchmark) {
  const Scene scene = corpus("peg_slot_0.5");
  auto ss = certified_setup(scene);
  ::ompl::tools::Benchmark b(*ss, "tightfit peg_slot_0.5");
  b.addPlanner(std::make_shared<to::CellPlannerAdapter>(ss->getSpaceInformation(), scene, options_from_scene(scene)));
  ::ompl::tools::Benchmark::Request req(120.0, 4096.0, 1);
  req.displayProgress = false;
  req.simplify = false;
  req.saveConsoleOutput = false;  // no ompl_HOST_DATE.console file in the working folder
  b.benchmark(req);
  const auto& exp = b.getRecordedExperimentData();
  ASSERT_EQ(exp.planners.size(), 1u);
  EXPECT_EQ(exp.planners[0].name, "geometric_tightfit");
  ASSERT_EQ(exp.planners[0].runs.size(), 1u);
  const auto& run = exp.planners[0].runs[0];
  for (const char* key : {"solved BOOLEAN", "status ENUM", "closed cells INTEGER", "graph states INTEGER", "solution length REAL"})
    ASSERT_EQ(run.count(key), 1u) << key << " not recorded";
  EXPECT_EQ(run.at("solved BOOLEAN"), "1");
  EXPECT_EQ(run.at("status ENUM"), std::to_string(static_cast<int>(ob::PlannerStatus::EXACT_SOLUTION)));
  EXPECT_GT(std::stol(run.at("closed cells INTEGER")), 0);  // the planner data's properties
  EXPECT_GT(std::stol(run.at("graph states INTEGER")), 1);
  EXPECT_GT(std::stod(run.at("solution length REAL")), 0.0);
  EXPECT_EQ(run.at("correct solution BOOLEAN"), "1");
  const Validation v = certify(scene, ss->getSolutionPath());
  EXPECT_TRUE(v.valid) << v.reason;
}

}  // namespace
}  // namespace tightfit
