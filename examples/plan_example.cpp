// tightfit as a library: load a scene, plan with the scene's own settings and a 10 s limit, write the
// path file.  Built as build/plan_example (CMakeLists.txt); the README quotes this file.
//   build/plan_example examples/scenes/wrench.json wrench.path.json
#include <cstdio>

#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENE.json PATH.json\n", argv[0]);
    return 2;
  }
  try {
    const tightfit::Scene scene = tightfit::load_scene(argv[1]);  // throws SceneError on bad input
    tightfit::PlannerOptions options = tightfit::options_from_scene(scene);  // the "tightfit" key
    options.robot_points = 0;                                     // the robot's vertices are enough
    tightfit::CellPlanner planner(scene, options);
    const tightfit::PlanResult result = planner.solve(tightfit::Termination(10.0));
    // Outcomes are values: solved, no_path, limit, invalid_start, invalid_goal.  A solved path has
    // been certified for the whole polygon (options.certify).
    std::printf("%s: %s, %zu poses, %ld cells\n", tightfit::to_string(result.status), result.reason.c_str(),
                result.path.size(), result.stats.cells);
    tightfit::write_file_atomically(argv[2], tightfit::path_to_json(result).dump());
    return result.status == tightfit::PlanStatus::solved ? 0 : 1;
  } catch (const tightfit::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
