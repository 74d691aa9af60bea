// End to end: every feasible corpus scene (examples/scenes) planned with shortening off and then
// shortened.  The shortened path is certified by validate_path; it runs from exactly the start
// to exactly the goal and is never longer than the raw path (the search's path, planned with
// shortening off); the planner's default path is shorten_path of that raw path, with its measures.
// The independent checker (tests/oracle) certifies those same default paths of every corpus scene in
// tests/e2e/examples_test.cpp (Example.SolvedAndCertified), so it is not run twice here.
#include <gtest/gtest.h>

#include <string>

#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/shorten.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;

namespace {

const char* const kScenes[] = {
    "wrench",       "feeder",       "rail",          "rail_6",          "rail_2",          "fish",
    "peg_slot_10",  "peg_slot_5",   "peg_slot_3",    "peg_slot_2",      "peg_slot_1",      "peg_slot_0.5",
    "bend_10",      "bend_5",       "bend_3",        "bend_2",          "bend_1",          "bend_0.5",
    "curved_rail_10", "curved_rail_5", "curved_rail_2", "curved_rail_1", "curved_rail_0.5", "keyhole_10",
    "keyhole_5",    "keyhole_2",    "keyhole_1",     "keyhole_0.5",     "maze",            "open_room"};

PlanResult plan(const Scene& scene, bool shorten) {
  PlannerOptions o = options_from_scene(scene);
  o.shorten = shorten;
  CellPlanner planner(scene, o);
  return planner.solve(Termination(120.0));
}

TEST(ShortenCorpus, ShortenedPathsAreCertifiedAndNeverLonger) {
  double raw_total = 0.0, total = 0.0;
  for (const char* name : kScenes) {
    const std::string file = std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json";
    const Scene scene = load_scene(file);
    // Planned once, raw; the planner's default is shorten_path on that path (checked below on three
    // scenes), so the corpus is shortened here directly instead of planned twice.
    const PlanResult raw = plan(scene, false);
    ASSERT_EQ(raw.status, PlanStatus::solved) << name << ": " << raw.reason;
    const ShortenResult sr = shorten_path(scene, raw.path, ShortenOptions{}, Termination());
    PlanResult r = raw;
    r.path = sr.path;
    r.stats.length = sr.after.length;
    r.stats.rotation = sr.after.rotation;
    r.stats.poses = static_cast<long>(sr.after.poses);
    r.stats.shorten_time_s = sr.time_s;
    r.stats.time_s += sr.time_s;
    const std::string n(name);
    if (n == "wrench" || n == "fish" || n == "peg_slot_0.5") {
      const PlanResult planned = plan(scene, true);
      ASSERT_EQ(planned.status, PlanStatus::solved) << name << ": " << planned.reason;
      EXPECT_EQ(planned.path, r.path) << name << ": the planner's path is shorten_path of its raw path";
      EXPECT_EQ(planned.stats.raw_length, raw.stats.length) << name;
      EXPECT_EQ(planned.stats.raw_poses, static_cast<long>(raw.path.size())) << name;
      EXPECT_EQ(planned.stats.length, r.stats.length) << name;
      EXPECT_GT(planned.stats.shorten_time_s, 0.0) << name;
      EXPECT_LE(planned.stats.shorten_time_s, planned.stats.time_s) << name;
    }
    EXPECT_EQ(r.path.front(), scene.start) << name;
    EXPECT_EQ(r.path.back(), scene.goal) << name;
    const Validation v = validate_path(scene, r.path);
    EXPECT_TRUE(v.valid) << name << ": " << v.reason;
    // The stats say what the paths are.
    const PathMeasure m = measure_path(scene, r.path), mr = measure_path(scene, raw.path);
    EXPECT_DOUBLE_EQ(sr.after.length, m.length) << name;
    EXPECT_DOUBLE_EQ(sr.after.rotation, m.rotation) << name;
    EXPECT_DOUBLE_EQ(sr.before.length, mr.length) << name;
    // The raw run's stats say what its path is: the raw and the returned measures agree.
    EXPECT_EQ(raw.stats.raw_poses, static_cast<long>(raw.path.size())) << name;
    EXPECT_EQ(raw.stats.poses, raw.stats.raw_poses) << name;
    EXPECT_DOUBLE_EQ(raw.stats.raw_length, mr.length) << name;
    EXPECT_DOUBLE_EQ(raw.stats.raw_rotation, mr.rotation) << name;
    EXPECT_EQ(raw.stats.length, raw.stats.raw_length) << name;
    EXPECT_EQ(raw.stats.shorten_time_s, 0.0) << name;
    EXPECT_LE(m.length, mr.length) << name;
    raw_total += mr.length;
    total += m.length;
  }
  // Over the corpus the cell steps are far from straight: shortening must show (docs/paths.md has
  // the figures per scene).
  EXPECT_LT(total, 0.9 * raw_total);
}

}  // namespace
