// libFuzzer target: the scene loader followed by the planner with tiny limits (50 nodes, 0.5 s).
// SceneError (bad scene or bad "tightfit" settings) is accepted; every planning outcome is a value
// (PlanStatus), so any exception from setup()/solve() -- e.g. the planner's logic_error with its
// reproducer -- a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  tightfit::Scene scene;
  try {
    scene = tightfit::parse_scene_text(text);
    (void)tightfit::options_from_scene(scene);  // exercise the settings parser; its result is not used
  } catch (const tightfit::SceneError&) {
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_plan: finding: loader threw something other than SceneError: %s\n", e.what());
    std::abort();
  }
  try {
    tightfit::PlannerOptions options;
    options.max_nodes = 50;
    options.time_limit_s = 0.5;
    tightfit::CellPlanner planner(scene, options);
    const tightfit::PlanResult result = planner.solve();
    (void)result;
  } catch (const tightfit::SceneError&) {
    // accepted: the scene is unusable for planning
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_plan: finding: planner threw: %s\n", e.what());
    std::abort();
  }
  return 0;
}
