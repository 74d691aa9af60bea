// OMPL.app's own planar problems, when TIGHTFIT_OMPLAPP_DIR names their folder (e.g. a copy of
// OMPL.app's resources/2D; their licence keeps them out of this repository): each imports, its start
// and goal are free, and every state of OMPL.app's shipped solution path (NAME.path beside NAME.cfg)
// is free in the imported scene -- the mapping to the plane is OMPL.app's.  Skipped, saying so, when
// the variable is unset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tightfit/import_omplapp.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> problem_configs(const fs::path& dir) {
  std::vector<fs::path> cfgs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".cfg") cfgs.push_back(e.path());
  std::sort(cfgs.begin(), cfgs.end());
  return cfgs;
}

TEST(OmplappProblems, StartGoalAndShippedSolutionStatesAreFree) {
  const char* dir = std::getenv("TIGHTFIT_OMPLAPP_DIR");
  if (dir == nullptr || *dir == '\0')
    GTEST_SKIP() << "TIGHTFIT_OMPLAPP_DIR is not set: set it to a folder of OMPL.app planar problems "
                    "(e.g. /work/shared/omplapp/2D) to import them";
  ASSERT_TRUE(fs::is_directory(dir)) << "TIGHTFIT_OMPLAPP_DIR=" << dir << " is not a folder";
  const std::vector<fs::path> cfgs = problem_configs(dir);
  ASSERT_FALSE(cfgs.empty()) << "no .cfg in " << dir;
  std::size_t paths = 0;
  for (const fs::path& cfg : cfgs) {
    SCOPED_TRACE(cfg.string());
    OmplappProblem p;
    ASSERT_NO_THROW(p = import_omplapp_problem(cfg));
    const PoseChecker checker(p.scene);
    const PoseCheck start = checker.check(p.scene.start), goal = checker.check(p.scene.goal);
    EXPECT_FALSE(start.collision) << "start: " << start.what;
    EXPECT_FALSE(goal.collision) << "goal: " << goal.what;
    fs::path solution = cfg;
    solution.replace_extension(".path");
    if (!fs::exists(solution)) continue;
    ++paths;
    const std::vector<Pose> states = load_omplapp_path(solution);
    // OMPL.app's path runs from its start to its goal (within its own printing precision).
    EXPECT_NEAR(states.front().x, p.scene.start.x, 1e-5);
    EXPECT_NEAR(states.back().y, p.scene.goal.y, 1e-5);
    for (std::size_t i = 0; i < states.size(); ++i) {
      const PoseCheck c = checker.check(states[i]);
      EXPECT_FALSE(c.collision) << solution.filename().string() << " state " << i << ": " << c.what;
    }
  }
  std::printf("imported %zu OMPL.app problems from %s; checked %zu shipped solution paths\n", cfgs.size(), dir, paths);
}

// Each of the seven is planned, solved, and its path certified for the whole polygon.
TEST(OmplappProblems, EachIsSolvedAndCertified) {
  const char* dir = std::getenv("TIGHTFIT_OMPLAPP_DIR");
  if (dir == nullptr || *dir == '\0')
    GTEST_SKIP() << "TIGHTFIT_OMPLAPP_DIR is not set: set it to a folder of OMPL.app planar problems "
                    "(e.g. /work/shared/omplapp/2D) to plan them";
  const std::vector<fs::path> cfgs = problem_configs(dir);
  ASSERT_FALSE(cfgs.empty()) << "no .cfg in " << dir;
  for (const fs::path& cfg : cfgs) {
    SCOPED_TRACE(cfg.string());
    const OmplappProblem p = import_omplapp_problem(cfg);
    CellPlanner planner(p.scene, options_from_scene(p.scene));
    const PlanResult r = planner.solve(Termination(300.0));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
    EXPECT_EQ(r.path.front(), p.scene.start);
    EXPECT_EQ(r.path.back(), p.scene.goal);
    const Validation v = validate_path(p.scene, r.path);
    EXPECT_TRUE(v.valid) << v.to_json().dump();
    std::printf("%s: %ld closed cells, %.3f s\n", cfg.stem().c_str(), r.stats.closed_nodes, r.stats.time_s);
  }
}

}  // namespace
}  // namespace tightfit
