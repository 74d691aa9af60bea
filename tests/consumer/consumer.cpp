// A program outside tightfit, built against an installed tightfit (find_package or pkg-config) or a
// source folder (add_subdirectory, FetchContent): plans every query of a scene in one environment and
// certifies each path.  Prints "tightfit VERSION" and one line per query; exit 0 when all are solved
// and valid.
#include <cstdio>
#include <string>

#include "tightfit/environment.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"
#include "tightfit/version.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s SCENE.json\n", argv[0]);
    return 2;
  }
  std::printf("tightfit %s\n", tightfit::version_string);
  try {
    const tightfit::Scene scene = tightfit::load_scene(argv[1]);
    const tightfit::Environment env(scene, tightfit::options_from_scene(scene));
    int failures = 0;
    for (const tightfit::Query& q : tightfit::scene_queries(scene)) {
      const tightfit::PlanResult r = env.plan(q, tightfit::Termination(60.0));
      tightfit::Scene problem = scene;
      problem.start = q.start;
      problem.goal = q.goal;
      const bool valid = r.status == tightfit::PlanStatus::solved && tightfit::validate_path(problem, r.path).valid;
      std::printf("%s %zu poses %s\n", tightfit::to_string(r.status), r.path.size(), valid ? "valid" : "invalid");
      failures += !valid;
    }
    return failures == 0 ? 0 : 1;
  } catch (const tightfit::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
