// tightfit against the OMPL 1.5 planners a user would pick instead (RRTConnect, PRM, KPIECE1), on the
// example scenes.  Run: build/bench/ompl_compare [SECONDS] [SCENE_NAMES...]   (default 10 s per run)
// Prints markdown tables; every figure is measured on this machine by this program.
//
// OMPL setup (what a user does): SE2StateSpace with bounds = the scene boundary's bounding box; the
// state validity checker is tightfit's own whole-polygon pose check (PoseChecker::check().collision
// == false); motions are checked by OMPL's default DiscreteMotionValidator with
// setStateValidityCheckingResolution(0.01), i.e. samples 1% of the space extent apart.  Start and goal
// come from the scene, the goal with threshold 1e-9 * robot diameter.  An exact solution counts as
// solved (approximate solutions do not).
//
// Every solved path -- raw, and after PathSimplifier::simplifyMax with the same checker -- is converted
// to tightfit poses (theta unwrapped by accumulating the shortest signed difference between
// consecutive states, which is what OMPL's SO2 interpolation does; first pose = scene.start, last pose
// = scene.goal exactly) and certified with tightfit::validate_path, the continuous check of the whole
// polygon along every segment.  Where the unwrapped path arrives at the goal orientation plus 2 pi k
// (the same physical pose), it is certified against the scene with goal.theta + 2 pi k, and the
// count of such paths is reported.
//
// Seeds: each OMPL run is a forked child that calls ompl::RNG::setSeed(seed) before any OMPL random
// number generator exists (OMPL allows the seed to be set only once per process), so runs 1, 2, 3
// really are seeds 1, 2, 3 and are reproducible one by one.
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kSeeds[] = {1, 2, 3};
const char* const kPlanners[] = {"RRTConnect", "PRM", "KPIECE1"};
const char* const kDefaultScenes[] = {"peg_slot_10", "peg_slot_2", "peg_slot_0.5", "bend_10",
                                      "bend_2",      "bend_0.5",   "rail",         "feeder"};

// Clearances from examples/scenes/README.md.
const std::map<std::string, std::string> kClearance = {
    {"wrench", "5%"},      {"feeder", "3%"},      {"rail", "3%"},         {"rail_6", "6%"},
    {"rail_2", "2%"},      {"fish", "5%"},        {"peg_slot_10", "10%"}, {"peg_slot_5", "5%"},
    {"peg_slot_3", "3%"},  {"peg_slot_2", "2%"},  {"peg_slot_1", "1%"},   {"peg_slot_0.5", "0.5%"},
    {"bend_10", "10%"},    {"bend_5", "5%"},      {"bend_3", "3%"},       {"bend_2", "2%"},
    {"bend_1", "1%"},      {"bend_0.5", "0.5%"},  {"infeasible", "-2%"},
};

std::string clearance_of(const std::string& name) {
  const auto it = kClearance.find(name);
  return it == kClearance.end() ? "?" : it->second;
}

/// The verdict of validate_path on one converted path (plain data: it crosses a pipe).
struct Verdict {
  bool valid = false;
  long states = 0;
  long segments = 0;
  long collisions = 0;   ///< segments that leave the free space between their end states
  long unresolved = 0;
  int turns = 0;         ///< k: the path ends at goal.theta + 2 pi k
  bool deep3 = false;    ///< still colliding when 1e-3 D of penetration is allowed
  bool deep2 = false;    ///< still colliding when 1e-2 D of penetration is allowed
  double first_t = 0.0;  ///< first collision: segment index + parameter
  long first_segment = -1;
  double time_s = 0.0;
};

/// One OMPL run (plain data).
struct RunResult {
  bool finished = false;  ///< the child reported back
  bool solved = false;    ///< exact solution
  bool approximate = false;
  double time_s = 0.0;     ///< wall time of SimpleSetup::solve (after SimpleSetup::setup)
  double simplify_s = 0.0;
  double extent = 0.0;       ///< SE2 maximum extent
  double trans_step = 0.0;   ///< translation between checked states along a pure translation of 1
  double rot_step = 0.0;     ///< rotation (rad) between checked states along a pure rotation of pi/2
  Verdict raw;
  Verdict simplified;
  char status[48] = {};   ///< OMPL's PlannerStatus string
};

double wrap_pi(double a) { return std::remainder(a, kTwoPi); }  // [-pi, pi]

/// OMPL path -> tightfit poses: theta unwrapped along the shortest arcs; the ends made exact.
std::vector<Pose> to_poses(const og::PathGeometric& path, const Scene& scene, int& turns) {
  std::vector<Pose> poses;
  const std::size_t n = path.getStateCount();
  poses.reserve(n);
  double theta = scene.start.theta;
  double prev = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto* s = path.getState(i)->as<ob::SE2StateSpace::StateType>();
    if (i == 0) {
      poses.push_back(scene.start);
    } else {
      theta += wrap_pi(s->getYaw() - prev);
      poses.push_back({s->getX(), s->getY(), theta});
    }
    prev = s->getYaw();
  }
  // The last state is the goal state (within 1e-9 D): make it exactly the goal, keeping the winding.
  turns = static_cast<int>(std::lround((poses.back().theta - scene.goal.theta) / kTwoPi));
  poses.back() = {scene.goal.x, scene.goal.y, scene.goal.theta + kTwoPi * turns};
  return poses;
}

Verdict certify(const og::PathGeometric& path, const Scene& scene) {
  Verdict v;
  const std::vector<Pose> poses = to_poses(path, scene, v.turns);
  Scene target = scene;  // the same physical goal, at the winding the path arrives with
  target.goal.theta = scene.goal.theta + kTwoPi * v.turns;
  const Validation val = validate_path(target, poses);
  v.valid = val.valid;
  v.states = static_cast<long>(poses.size());
  v.segments = static_cast<long>(val.segments);
  v.collisions = static_cast<long>(val.collisions);
  v.unresolved = static_cast<long>(val.unresolved);
  if (val.first_collision) {
    v.first_segment = static_cast<long>(val.first_collision->segment);
    v.first_t = val.first_collision->t;
  }
  v.time_s = val.time_s;
  if (!val.valid) {  // how deep: certify again, allowing 0.1% and 1% of D of penetration
    ValidationOptions loose;
    loose.tolerance = 1e-3 * scene.robot_diameter();
    v.deep3 = validate_path(target, poses, loose).collisions > 0;
    loose.tolerance = 1e-2 * scene.robot_diameter();
    v.deep2 = v.deep3 && validate_path(target, poses, loose).collisions > 0;
  }
  return v;
}

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  return std::make_shared<og::KPIECE1>(si);
}

/// One OMPL run, in this (child) process.  Everything OMPL is created after setSeed.
RunResult run_ompl(const Scene& scene, const std::string& planner, int seed, double seconds) {
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  RunResult r;
  auto space = std::make_shared<ob::SE2StateSpace>();
  Box box;
  for (const Vec2& p : scene.boundary) box.add(p);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, box.lo.x);
  bounds.setHigh(0, box.hi.x);
  bounds.setLow(1, box.lo.y);
  bounds.setHigh(1, box.hi.y);
  space->setBounds(bounds);

  og::SimpleSetup ss(space);
  const auto checker = std::make_shared<PoseChecker>(scene);
  // cap = 0: only the collision verdict is wanted (obstacles beyond the tolerance are skipped).
  ss.setStateValidityChecker([checker](const ob::State* st) {
    const auto* s = st->as<ob::SE2StateSpace::StateType>();
    return !checker->check({s->getX(), s->getY(), s->getYaw()}, 0.0).collision;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.01);

  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(scene.start.x, scene.start.y);
  start->setYaw(wrap_pi(scene.start.theta));
  goal->setXY(scene.goal.x, scene.goal.y);
  goal->setYaw(wrap_pi(scene.goal.theta));
  ss.setStartAndGoalStates(start, goal, 1e-9 * scene.robot_diameter());
  ss.setPlanner(make_planner(planner, ss.getSpaceInformation()));
  ss.setup();
  {  // what the 1% resolution means here: spacing of the checked states
    ob::ScopedState<ob::SE2StateSpace> a(space), b(space);
    a->setXY(0.5 * (box.lo.x + box.hi.x), 0.5 * (box.lo.y + box.hi.y));
    a->setYaw(0.0);
    b = a;
    b->setX(a->getX() + 1.0);
    r.trans_step = 1.0 / space->validSegmentCount(a.get(), b.get());
    b = a;
    b->setYaw(std::numbers::pi / 2);
    r.rot_step = (std::numbers::pi / 2) / space->validSegmentCount(a.get(), b.get());
    r.extent = space->getMaximumExtent();
  }

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = ss.solve(seconds);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::snprintf(r.status, sizeof r.status, "%s", status.asString().c_str());
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  r.approximate = status == ob::PlannerStatus::APPROXIMATE_SOLUTION;
  if (!r.solved) return r;

  const og::PathGeometric raw = ss.getSolutionPath();
  r.raw = certify(raw, scene);
  og::PathGeometric simple = raw;
  og::PathSimplifier simplifier(ss.getSpaceInformation());
  const auto t1 = std::chrono::steady_clock::now();
  simplifier.simplifyMax(simple);
  r.simplify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  r.simplified = certify(simple, scene);
  return r;
}

/// Runs run_ompl in a forked child (so that each run gets its own seed) and reads its result back.
RunResult run_forked(const Scene& scene, const std::string& planner, int seed, double seconds) {
  RunResult r;
  int fd[2];
  if (pipe(fd) != 0) {
    std::perror("pipe");
    return r;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("fork");
    close(fd[0]);
    close(fd[1]);
    return r;
  }
  if (pid == 0) {
    close(fd[0]);
    // Safety net: a run that hangs past its limit (simplifying / certifying included) is killed.
    alarm(static_cast<unsigned>(std::ceil(seconds)) * 4 + 300);
    RunResult out = run_ompl(scene, planner, seed, seconds);
    out.finished = true;
    const char* p = reinterpret_cast<const char*>(&out);
    std::size_t left = sizeof out;
    while (left > 0) {
      const ssize_t w = write(fd[1], p, left);
      if (w <= 0) break;
      p += w;
      left -= static_cast<std::size_t>(w);
    }
    close(fd[1]);
    std::fflush(stdout);
    _exit(0);
  }
  close(fd[1]);
  char* p = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof r) {
    const ssize_t n = read(fd[0], p + got, sizeof r - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd[0]);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  if (got != sizeof r) {
    r = RunResult{};
    std::snprintf(r.status, sizeof r.status, "child died (%s)",
                  WIFSIGNALED(wstatus) ? strsignal(WTERMSIG(wstatus)) : "no result");
  }
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string fmt_time(double t) {
  if (std::isnan(t)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, t < 0.1 ? "%.4f" : "%.3f", t);
  return buf;
}

std::string frac(int a, int b) {
  if (b == 0) return "–";
  return std::to_string(a) + "/" + std::to_string(b);
}

struct Row {
  std::string scene, clearance, planner;
  std::vector<RunResult> runs;
};

struct TightfitRow {
  std::string scene, clearance;
  PlanResult result;
  Validation validation;
  bool ok = false;
};

bool parse_seconds(const char* s, double& out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !(v > 0.0)) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 10.0;
  std::vector<std::string> names;
  int first = 1;
  if (argc > 1 && parse_seconds(argv[1], seconds)) first = 2;
  for (int i = first; i < argc; ++i) names.emplace_back(argv[i]);
  if (names.empty()) names.assign(std::begin(kDefaultScenes), std::end(kDefaultScenes));
  ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);

  const std::string dir = TIGHTFIT_SCENES_DIR;
  std::vector<Row> rows;
  std::vector<TightfitRow> tf_rows;
  std::fprintf(stderr, "ompl_compare: %.3g s per OMPL run, %zu scene(s), seeds 1 2 3\n", seconds,
               names.size());
  for (const std::string& name : names) {
    const std::string file = dir + "/" + name + ".json";
    Scene scene;
    try {
      scene = load_scene(file);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
      continue;
    }
    for (const char* planner : kPlanners) {
      Row row{name, clearance_of(name), planner, {}};
      for (int seed : kSeeds) {
        row.runs.push_back(run_forked(scene, planner, seed, seconds));
        const RunResult& r = row.runs.back();
        std::fprintf(stderr, "  %s %s seed %d: %s %.3f s%s\n", name.c_str(), planner, seed, r.status,
                     r.time_s,
                     r.solved ? (r.raw.valid ? ", raw certified" : ", raw NOT certified") : "");
      }
      rows.push_back(std::move(row));
    }
    TightfitRow t{name, clearance_of(name), {}, {}, false};
    try {
      CellPlanner planner(scene, options_from_scene(scene));
      t.result = planner.solve();
      if (t.result.status == PlanStatus::solved) t.validation = validate_path(scene, t.result.path);
      t.ok = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: tightfit: %s\n", name.c_str(), e.what());
    }
    std::fprintf(stderr, "  %s tightfit: %s %.3f s\n", name.c_str(), to_string(t.result.status),
                 t.result.stats.time_s);
    tf_rows.push_back(std::move(t));
  }

  // ---- main table ---------------------------------------------------------------------------
  std::printf("## tightfit vs OMPL 1.5 (time limit %.3g s per OMPL run, seeds 1, 2, 3)\n\n", seconds);
  std::printf("Median time is over the solved runs. \"certified valid/solved\": OMPL solutions that "
              "tightfit::validate_path certifies collision-free for the whole polygon, continuously "
              "between the states; raw path and after PathSimplifier::simplifyMax.\n\n");
  std::printf("| scene | clearance | planner | solved/runs | median time s | certified valid/solved "
              "(raw) | certified valid/solved (simplified) | median states raw / simplified |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::size_t ri = 0;
  for (const TightfitRow& t : tf_rows) {
    for (; ri < rows.size() && rows[ri].scene == t.scene; ++ri) {
      const Row& row = rows[ri];
      int solved = 0, raw_ok = 0, simp_ok = 0;
      std::vector<double> times, raw_states, simp_states;
      for (const RunResult& r : row.runs) {
        if (!r.solved) continue;
        ++solved;
        raw_ok += r.raw.valid;
        simp_ok += r.simplified.valid;
        times.push_back(r.time_s);
        raw_states.push_back(static_cast<double>(r.raw.states));
        simp_states.push_back(static_cast<double>(r.simplified.states));
      }
      std::string states = "–";
      if (solved) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.0f / %.0f", median(raw_states), median(simp_states));
        states = buf;
      }
      std::printf("| %s | %s | %s | %s | %s | %s | %s | %s |\n", row.scene.c_str(), row.clearance.c_str(),
                  row.planner.c_str(), frac(solved, static_cast<int>(row.runs.size())).c_str(),
                  fmt_time(median(times)).c_str(), frac(raw_ok, solved).c_str(),
                  frac(simp_ok, solved).c_str(), states.c_str());
    }
    const bool solved = t.ok && t.result.status == PlanStatus::solved;
    std::printf("| %s | %s | **tightfit** | %d/1 (%s) | %s | %s | – | %ld steps |\n", t.scene.c_str(),
                t.clearance.c_str(), solved ? 1 : 0, to_string(t.result.status),
                fmt_time(t.result.stats.time_s).c_str(),
                frac(solved && t.validation.valid ? 1 : 0, solved ? 1 : 0).c_str(), t.result.stats.steps);
  }

  // ---- what the motion resolution means per scene ---------------------------------------------
  std::printf("\n## OMPL motion-check spacing (setStateValidityCheckingResolution(0.01))\n\n");
  std::printf("| scene | SE2 extent | translation between checks | rotation between checks | robot R |"
              " point travel of that rotation (R·Δθ) | clearance per side c·D/2 |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const TightfitRow& t : tf_rows) {
    for (const Row& row : rows) {
      if (row.scene != t.scene || row.runs.empty() || !row.runs.front().finished) continue;
      const RunResult& r = row.runs.front();
      const Scene scene = load_scene(dir + "/" + t.scene + ".json");
      double c = std::strtod(t.clearance.c_str(), nullptr) / 100.0;
      std::printf("| %s | %.3f | %.4f | %.4f rad (%.1f°) | %.3f | %.3f | %.4f |\n", t.scene.c_str(),
                  r.extent, r.trans_step, r.rot_step, r.rot_step * 180.0 / std::numbers::pi,
                  scene.robot_radius(), scene.robot_radius() * r.rot_step,
                  c * scene.robot_diameter() / 2.0);
      break;
    }
  }

  // ---- per-run details ------------------------------------------------------------------------
  std::printf("\n## Per-run details\n\n");
  std::printf("| scene | planner | seed | OMPL status | time s | raw: states, colliding segments "
              "(first at), penetration depth | simplified: the same | simplify s | 2π turns raw / simplified |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  auto verdict = [](const Verdict& v) {
    char buf[128];
    if (v.valid) {
      std::snprintf(buf, sizeof buf, "%ld, certified", v.states);
    } else if (v.first_segment >= 0) {
      std::snprintf(buf, sizeof buf, "%ld, %ld colliding%s (seg %ld, t=%.3f), depth %s", v.states,
                    v.collisions, v.unresolved ? " + unresolved" : "", v.first_segment, v.first_t,
                    v.deep2 ? "> 1% D" : v.deep3 ? "0.1–1% D" : "< 0.1% D");
    } else {
      std::snprintf(buf, sizeof buf, "%ld, invalid (%ld unresolved)", v.states, v.unresolved);
    }
    return std::string(buf);
  };
  for (const Row& row : rows) {
    for (std::size_t k = 0; k < row.runs.size(); ++k) {
      const RunResult& r = row.runs[k];
      std::printf("| %s | %s | %d | %s | %.3f | %s | %s | %s | %s |\n", row.scene.c_str(),
                  row.planner.c_str(), kSeeds[k], r.status, r.time_s,
                  r.solved ? verdict(r.raw).c_str() : "–", r.solved ? verdict(r.simplified).c_str() : "–",
                  r.solved ? fmt_time(r.simplify_s).c_str() : "–",
                  r.solved ? (std::to_string(r.raw.turns) + " / " + std::to_string(r.simplified.turns)).c_str()
                           : "–");
    }
  }

  // ---- summary --------------------------------------------------------------------------------
  std::printf("\n## Summary\n\n");
  for (const char* planner : kPlanners) {
    int runs = 0, solved = 0, raw_ok = 0, simp_ok = 0, wound = 0, raw_deep = 0, simp_deep = 0;
    std::string solved_at, certified_at;
    for (const Row& row : rows) {
      if (row.planner != planner) continue;
      int s = 0, c = 0;
      for (const RunResult& r : row.runs) {
        ++runs;
        if (!r.solved) continue;
        ++solved, ++s;
        raw_ok += r.raw.valid;
        simp_ok += r.simplified.valid;
        c += r.raw.valid;
        wound += (r.raw.turns != 0) + (r.simplified.turns != 0);
        raw_deep += r.raw.deep2;
        simp_deep += r.simplified.deep2;
      }
      if (s) solved_at += (solved_at.empty() ? "" : ", ") + row.scene;
      if (c) certified_at += (certified_at.empty() ? "" : ", ") + row.scene;
    }
    std::printf("- **%s**: solved %d/%d runs; certified valid: raw %d/%d, simplified %d/%d; "
                "uncertified paths penetrating deeper than 1%% D: raw %d, simplified %d; "
                "solved on: %s; raw certified on: %s%s\n",
                planner, solved, runs, raw_ok, solved, simp_ok, solved, raw_deep, simp_deep,
                solved_at.empty() ? "none" : solved_at.c_str(),
                certified_at.empty() ? "none" : certified_at.c_str(),
                wound ? (" (" + std::to_string(wound) + " path(s) arrive at the goal angle + 2πk)").c_str()
                      : "");
  }
  int tf_solved = 0, tf_valid = 0;
  double tf_time = 0.0;
  for (const TightfitRow& t : tf_rows) {
    tf_solved += t.ok && t.result.status == PlanStatus::solved;
    tf_valid += t.ok && t.result.status == PlanStatus::solved && t.validation.valid;
    tf_time += t.result.stats.time_s;
  }
  std::printf("- **tightfit** (CellPlanner, options_from_scene, one deterministic run): solved %d/%zu "
              "scenes, certified %d/%d, total %.3f s\n",
              tf_solved, tf_rows.size(), tf_valid, tf_solved, tf_time);
  return 0;
}
