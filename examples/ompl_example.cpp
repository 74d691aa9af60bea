// tightfit inside OMPL: an OMPL SimpleSetup on a tightfit scene, planned twice --
//   1. with OMPL's RRT-Connect, states checked by tightfit's exact pose test and motions certified
//      continuously for the whole polygon (CertifiedMotionValidator), then
//   2. with tightfit's CellPlanner as an OMPL planner (CellPlannerAdapter),
// and both paths certified again with tightfit::validate_path.
//
//   ompl_example [SCENE.json] [SECONDS]     (default: examples/scenes/peg_slot_10.json, 10 s)
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "tightfit/ompl/motion_validator.hpp"
#include "tightfit/ompl/planner.hpp"
#include "tightfit/ompl/se2.hpp"
#include "tightfit/ompl/state_validity.hpp"
#include "tightfit/path.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

/// The solution path of `ss` as tightfit poses (OMPL's interpolation: theta the short way round).
std::vector<tightfit::Pose> solution_poses(og::SimpleSetup& ss) {
  std::vector<tightfit::Pose> states;
  const og::PathGeometric& p = ss.getSolutionPath();
  for (std::size_t i = 0; i < p.getStateCount(); ++i) states.push_back(tightfit_ompl::from_state(p.getState(i)));
  return tightfit::short_way_round(states);
}

/// The scene with its goal at the winding the path arrives with.
tightfit::Validation certify(tightfit::Scene scene, const std::vector<tightfit::Pose>& path) {
  scene.goal.theta = path.back().theta;
  tightfit::ValidationOptions vo;
  vo.endpoint_digits = 15;  // the ends went through OMPL's [-pi, pi] theta
  return tightfit::validate_path(scene, path, vo);
}

int plan(const tightfit::Scene& scene, double seconds, bool with_tightfit) {
  auto space = tightfit_ompl::make_space(scene);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<tightfit_ompl::StateValidityChecker>(si, scene));
  si->setMotionValidator(std::make_shared<tightfit_ompl::CertifiedMotionValidator>(si, scene));
  ob::ScopedState<> start(space), goal(space);
  tightfit_ompl::to_state(scene.start, start.get());
  tightfit_ompl::to_state(scene.goal, goal.get());
  ss.setStartAndGoalStates(start, goal, 1e-9 * scene.robot_diameter());
  if (with_tightfit)
    ss.setPlanner(std::make_shared<tightfit_ompl::CellPlannerAdapter>(si, scene, tightfit::options_from_scene(scene)));
  else
    ss.setPlanner(std::make_shared<og::RRTConnect>(si));
  const ob::PlannerStatus status = ss.solve(seconds);
  const std::string name = ss.getPlanner()->getName();
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    std::printf("%s: %s after %.3f s\n", name.c_str(), status.asString().c_str(), ss.getLastPlanComputationTime());
    return 1;
  }
  const std::vector<tightfit::Pose> path = solution_poses(ss);
  const tightfit::Validation v = certify(scene, path);
  std::printf("%s: %s in %.3f s, %zu states, validate_path: %s\n", name.c_str(), status.asString().c_str(),
              ss.getLastPlanComputationTime(), path.size(), v.valid ? "certified" : v.reason.c_str());
  return v.valid ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string file = argc > 1 ? argv[1] : TIGHTFIT_SCENES_DIR "/peg_slot_10.json";
  const double seconds = argc > 2 ? std::stod(argv[2]) : 10.0;
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    const tightfit::Scene scene = tightfit::load_scene(file);
    const int a = plan(scene, seconds, false);
    const int b = plan(scene, seconds, true);
    return a == 0 && b == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ompl_example: %s\n", e.what());
    return 2;
  }
}
