// The cost of certifying a path per segment (tightfit::validate_path, as `tightfit validate` runs it),
// on the Table I scenes' planned paths written and read back in OMPL's path format, and on OMPL.app's
// shipped solution paths, beside the same segments certified by conservative advancement alone
// (check_motion_by_advancement: bisection without the closed-form motion test; one run, its pose
// checks including each segment's two end poses); the cost of one state validity check (what an
// OMPL planner asks of every state) on OMPL.app's problems; and the cost of check_motion (what
// tightfit_ompl::CertifiedMotionValidator asks) on a sampling planner's motions there.  Prints
// markdown tables; every figure is measured on this machine.
//
//   validate_cost [--scenes DIR] [--omplapp DIR] [--time-limit S] [--motions-only]
//
// --scenes: the corpus folder (default examples/scenes); --omplapp: a folder of OMPL.app problems with
// their NAME.path solutions (e.g. /work/shared/omplapp/2D; none by default, their licence keeps them out
// of the repository); --time-limit: seconds for planning each corpus scene (default 120).  Each path is
// validated at least 5 times and until 0.5 s has been spent; the median is reported.
//
// State checks: 100,000 states uniform in the problem's volume box (theta uniform), seed 1, and 2,000
// contact states (bisected between a free and a colliding random state to adjacent doubles, so within
// rounding of contact).  Each way of asking is timed over all of them 5 times; the fastest pass is
// reported, in ns per state: the exact predicates alone (interiors_overlap and leaves_closed_polygon on
// every obstacle whose box meets the robot's), PoseChecker::check(q, 0) (the full check with the
// clearance machinery), and PoseChecker::collides (tightfit_ompl::StateValidityChecker::isValid).
//
// Motion checks (--omplapp; --motions-only prints this table alone, e.g. to count its instructions with
// valgrind --tool=callgrind): 1,000 motions per problem and kind from a free state uniform in the
// volume box, 0.2 x the box's diagonal in a uniform direction, to a uniform orientation the short way
// round; "any": the end anywhere (RRT-Connect's start tree does not check it first), "free": the end
// free too (the costly kind: both ends free, the middle colliding).  Each way is timed over all of them
// 3 times, the fastest pass reported: check_motion (checkMotion(s1, s2)), check_motion with need_t_free
// (checkMotion(s1, s2, lastValid)) and check_motion_by_advancement (the certification without the
// pre-pass and the closed-form test), with their pose evaluations per motion.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tightfit/import_omplapp.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
namespace fs = std::filesystem;

namespace {

struct Timing {
  Validation v;
  double median_s = 0.0;
  int runs = 0;
};

Timing time_validation(const Scene& scene, const std::vector<Pose>& path, int digits) {
  Timing t;
  std::vector<double> times;
  double total = 0.0;
  ValidationOptions vo;
  vo.endpoint_digits = digits;
  while (times.size() < 5 || (total < 0.5 && times.size() < 1000)) {
    const auto t0 = std::chrono::steady_clock::now();
    t.v = validate_path(scene, path, vo);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(s);
    total += s;
  }
  std::sort(times.begin(), times.end());
  t.median_s = times[times.size() / 2];
  t.runs = static_cast<int>(times.size());
  return t;
}

/// The same segments by conservative advancement alone (check_motion_by_advancement, without the
/// closed-form motion test): pose checks and time, one run.
std::pair<long, double> by_advancement(const Scene& scene, const std::vector<Pose>& path) {
  const auto t0 = std::chrono::steady_clock::now();
  const PoseChecker checker(scene);
  long checks = 0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) checks += check_motion_by_advancement(checker, path[i], path[i + 1]).checks;
  return {checks, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

void row(const std::string& name, const std::string& source, const Scene& scene, const std::vector<Pose>& path, int digits) {
  const Timing t = time_validation(scene, path, digits);
  const double segments = std::max(1.0, static_cast<double>(t.v.segments));
  const double per_segment = t.median_s / segments;
  const auto [adv_checks, adv_s] = by_advancement(scene, path);
  std::printf("| %s | %s | %zu | %ld | %s | %.3f | %.2f | %.3f | %ld | %.2f |\n", name.c_str(), source.c_str(),
              t.v.segments, t.v.checks, t.v.valid ? "valid" : "INVALID", 1e3 * t.median_s, 1e6 * per_segment,
              1e3 * per_segment * 99.0, adv_checks, 1e6 * adv_s / segments);
}

/// The contact policy by the exact predicates alone (the reference the filter of collides avoids).
bool exact_collision(const Scene& scene, const std::vector<Box>& boxes, const Pose& q) {
  const Polygon a = place(q, scene.robot);
  if (!scene.boundary.empty() && !leaves_closed_polygon(a, scene.boundary, "robot").empty()) return true;
  const Box box = bounding_box(a);
  for (std::size_t k = 0; k < scene.obstacles.size(); ++k) {
    const Box& b = boxes[k];
    if (b.lo.x > box.hi.x || box.lo.x > b.hi.x || b.lo.y > box.hi.y || box.lo.y > b.hi.y) continue;
    if (!interiors_overlap(a, scene.obstacles[k], "robot", "obstacle").empty()) return true;
  }
  return false;
}

/// Fastest of 5 passes over `states`, in ns per state; `colliding` gets the count of collisions.
template <class Ask>
double ns_per_state(const std::vector<Pose>& states, Ask&& ask, long& colliding) {
  double best = INFINITY;
  for (int pass = 0; pass < 5; ++pass) {
    long c = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Pose& q : states) c += ask(q) ? 1 : 0;
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    colliding = c;
  }
  return 1e9 * best / static_cast<double>(states.size());
}

void state_rows(const std::string& name, const OmplappProblem& p) {
  const Scene& scene = p.scene;
  const PoseChecker checker(scene);
  std::vector<Box> boxes;
  for (const Polygon& o : scene.obstacles) boxes.push_back(bounding_box(o));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(p.volume.lo.x, p.volume.hi.x), uy(p.volume.lo.y, p.volume.hi.y),
      ut(-std::numbers::pi, std::numbers::pi);
  std::vector<Pose> uniform(100000), free_states, hit_states, contact;
  for (Pose& q : uniform) {
    q = {ux(rng), uy(rng), ut(rng)};
    (checker.collides(q) ? hit_states : free_states).push_back(q);
  }
  if (!free_states.empty() && !hit_states.empty()) {
    std::uniform_int_distribution<std::size_t> pf(0, free_states.size() - 1), ph(0, hit_states.size() - 1);
    while (contact.size() < 2000) {
      const Pose a = free_states[pf(rng)], b = hit_states[ph(rng)];
      double lo = 0.0, hi = 1.0;
      while (std::nextafter(lo, 1.0) < hi) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (exact_collision(scene, boxes, interpolate(a, b, mid)) ? hi : lo) = mid;
      }
      contact.push_back(interpolate(a, b, lo));
      contact.push_back(interpolate(a, b, hi));
    }
  }
  for (const auto& [kind, states] : {std::pair{"uniform", &uniform}, std::pair{"contact", &contact}}) {
    if (states->empty()) continue;
    long c_exact = 0, c_check = 0, c_collides = 0;
    const double t_exact = ns_per_state(*states, [&](const Pose& q) { return exact_collision(scene, boxes, q); }, c_exact);
    const double t_check = ns_per_state(*states, [&](const Pose& q) { return checker.check(q, 0.0).collision; }, c_check);
    const double t_collides = ns_per_state(*states, [&](const Pose& q) { return checker.collides(q); }, c_collides);
    const bool same = c_exact == c_check && c_check == c_collides;
    std::printf("| %s | %s | %zu | %.3f | %.0f | %.0f | %.0f | %s |\n", name.c_str(), kind, states->size(),
                1.0 - static_cast<double>(c_collides) / static_cast<double>(states->size()), t_exact, t_check,
                t_collides, same ? "yes" : "NO");
  }
}

/// check_motion on a sampling planner's motions: from a free state uniform in the problem's volume
/// box, 0.2 x the box's diagonal in a uniform direction, to a uniform orientation the short way round
/// (what RRT-Connect's start tree asks: the end is not checked first).  `free_ends` keeps the motions
/// whose end is free too (the goal tree's, and the costly kind: both ends free, the middle colliding).
std::vector<std::pair<Pose, Pose>> planner_motions(const OmplappProblem& p, const PoseChecker& checker, bool free_ends,
                                                   std::size_t count) {
  std::mt19937_64 rng(free_ends ? 3 : 2);
  std::uniform_real_distribution<double> ux(p.volume.lo.x, p.volume.hi.x), uy(p.volume.lo.y, p.volume.hi.y),
      ut(-std::numbers::pi, std::numbers::pi);
  const double reach = 0.2 * std::hypot(p.volume.hi.x - p.volume.lo.x, p.volume.hi.y - p.volume.lo.y);
  std::vector<std::pair<Pose, Pose>> motions;
  while (motions.size() < count) {
    const Pose a{ux(rng), uy(rng), ut(rng)};
    if (checker.collides(a)) continue;
    const double direction = ut(rng);
    double turn = ut(rng) - a.theta;
    turn -= 2.0 * std::numbers::pi * std::round(turn / (2.0 * std::numbers::pi));
    const Pose b{a.x + reach * std::cos(direction), a.y + reach * std::sin(direction), a.theta + turn};
    if (free_ends && checker.collides(b)) continue;
    motions.push_back({a, b});
  }
  return motions;
}

/// Fastest of 3 passes, in us per motion; `free` gets the count of free verdicts.
template <class Ask>
double us_per_motion(const std::vector<std::pair<Pose, Pose>>& motions, Ask&& ask, long& free, long& checks) {
  double best = INFINITY;
  for (int pass = 0; pass < 3; ++pass) {
    free = checks = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& [a, b] : motions) {
      const MotionCheck m = ask(a, b);
      free += m.free ? 1 : 0;
      checks += m.checks;
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 1e6 * best / static_cast<double>(motions.size());
}

void motion_rows(const std::string& name, const OmplappProblem& p) {
  const PoseChecker checker(p.scene);
  for (const bool free_ends : {false, true}) {
    const auto motions = planner_motions(p, checker, free_ends, 1000);
    long f1 = 0, f2 = 0, f3 = 0, c1 = 0, c2 = 0, c3 = 0;
    const double t1 = us_per_motion(motions, [&](const Pose& a, const Pose& b) { return check_motion(checker, a, b); }, f1, c1);
    const double t2 = us_per_motion(motions, [&](const Pose& a, const Pose& b) { return check_motion(checker, a, b, true); }, f2, c2);
    const double t3 = us_per_motion(motions, [&](const Pose& a, const Pose& b) { return check_motion_by_advancement(checker, a, b); }, f3, c3);
    const double n = static_cast<double>(motions.size());
    std::printf("| %s | %s | %zu | %.3f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %s |\n", name.c_str(),
                free_ends ? "free" : "any", motions.size(), static_cast<double>(f1) / n, t1, c1 / n, t2, c2 / n, t3,
                c3 / n, f1 == f2 && f2 == f3 ? "yes" : "NO");
  }
}

void print_motion_table(const std::string& omplapp) {
  std::vector<fs::path> cfgs;
  for (const auto& e : fs::directory_iterator(omplapp))
    if (e.path().extension() == ".cfg") cfgs.push_back(e.path());
  std::sort(cfgs.begin(), cfgs.end());
  std::printf("\n## Motion check cost on a sampling planner's motions (us per motion, fastest of 3 passes)\n\n");
  std::printf("| problem | end | motions | free | check_motion | its pose checks | with t_free | its pose checks | "
              "advancement alone | its pose checks | same verdicts |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const fs::path& cfg : cfgs) motion_rows(cfg.stem().string(), import_omplapp_problem(cfg));
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenes = TIGHTFIT_SCENES_DIR, omplapp;
  double limit = 120.0;
  bool motions_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--motions-only") {
      motions_only = true;
    } else if (i + 1 < argc && a == "--scenes") {
      scenes = argv[++i];
    } else if (i + 1 < argc && a == "--omplapp") {
      omplapp = argv[++i];
    } else if (i + 1 < argc && a == "--time-limit") {
      limit = std::stod(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: validate_cost [--scenes DIR] [--omplapp DIR] [--time-limit S] [--motions-only]\n");
      return 2;
    }
  }
  if (motions_only) {
    if (omplapp.empty()) {
      std::fprintf(stderr, "validate_cost: --motions-only needs --omplapp DIR\n");
      return 2;
    }
    print_motion_table(omplapp);
    return 0;
  }
  std::printf("## Path certification cost (validate_path, median of >= 5 runs)\n\n");

  std::printf("| path | source | segments | pose checks | verdict | ms per path | us per segment | ms per 100-state path "
              "| pose checks, advancement alone | us per segment, advancement alone |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const char* name : {"wrench", "feeder", "rail", "fish", "rail_6", "rail_2"}) {
    const std::string file = scenes + "/" + name + ".json";
    if (!fs::exists(file)) continue;
    const Scene scene = load_scene(file);
    PlannerOptions o = options_from_scene(scene);
    o.time_limit_s = limit;
    CellPlanner planner(scene, o);
    const PlanResult r = planner.solve();
    if (r.status != PlanStatus::solved) {
      std::printf("| %s | tightfit plan | – | – | %s | – | – | – |\n", name, to_string(r.status));
      continue;
    }
    // As `tightfit plan --format ompl` writes it and `tightfit validate` reads it back.
    const OmplPath p = parse_ompl_path_text(format_ompl_path(r.path));
    row(name, "tightfit plan, OMPL format", scene, short_way_round(p.states), p.digits);
  }
  std::vector<std::pair<std::string, OmplappProblem>> state_problems;
  if (!omplapp.empty()) {
    std::vector<fs::path> cfgs;
    for (const auto& e : fs::directory_iterator(omplapp))
      if (e.path().extension() == ".cfg") cfgs.push_back(e.path());
    std::sort(cfgs.begin(), cfgs.end());
    for (const fs::path& cfg : cfgs) {
      fs::path solution = cfg;
      solution.replace_extension(".path");
      if (!fs::exists(solution)) continue;
      const Scene scene = import_omplapp(cfg);
      const PathFile f = load_path_file(solution.string());
      row(cfg.stem().string(), "OMPL.app shipped path", scene, f.poses, f.digits);
    }
    for (const fs::path& cfg : cfgs) state_problems.emplace_back(cfg.stem().string(), import_omplapp_problem(cfg));
  }
  if (!state_problems.empty()) {
    std::printf("\n## State validity check cost (ns per state, fastest of 5 passes)\n\n");
    std::printf("| problem | states | count | free | exact predicates alone | PoseChecker::check(q, 0) | "
                "PoseChecker::collides (isValid) | same collision count |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const auto& [name, p] : state_problems) state_rows(name, p);
    print_motion_table(omplapp);
  }
  return 0;
}
