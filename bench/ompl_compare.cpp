// tightfit against the OMPL 1.5 planners a user would pick instead, on every scene of the example
// corpus (examples/scenes/*.json, read from the folder) and on OMPL.app's planar problems (a folder of
// .cfg files, imported with tightfit_import).  Prints one markdown table; every figure is measured on
// this machine by this program.
//
//   ompl_compare [--time-limit S] [--tightfit-time-limit S] [--seeds N] [--scenes DIR]
//                [--omplapp DIR] [--ompl-log FILE] [NAME...]
//
// --time-limit: seconds per OMPL run (default 2); --tightfit-time-limit: seconds for tightfit's run
// (default: the same); --seeds: OMPL runs per planner, seeds 1..N (default 3); --scenes: the corpus
// folder (default the source tree's examples/scenes); --omplapp: a folder of OMPL.app problems
// (e.g. /work/shared/omplapp/2D; none by default, their licence keeps them out of the repository);
// --ompl-log FILE: also write the runs in OMPL's benchmark log format (Benchmark::saveResultsToStream's
// grammar, read by OMPL's ompl_benchmark_statistics into Planner Arena's SQLite database): one
// experiment per scene, in FILE when one scene is planned, else in FILE's stem + "." + scene + its
// extension; planners geometric_tightfit, geometric_NAME (OMPL's discrete motion check) and, for
// OMPL.app problems, geometric_NAME_certified (the certified motion validator);
// NAME...: only the scenes with these names (file stems).
//
// Times: OMPL's is SimpleSetup::solve (after setup), without simplification; tightfit's headline time
// is the time to its first certified path, PlanStats::time_s - shorten_time_s (cover, search and the
// certification of the path found), without the certified shortening that follows it by default.
// The ratio column divides those two.  The path-length table puts each side's path improvement time
// beside the other's: tightfit's shortening (PlanStats::shorten_time_s) and the median time of
// OMPL's PathSimplifier::simplify per planner.
//
// Path quality: every solved OMPL path is simplified (PathSimplifier::simplify, for at most the run's
// time limit, under the run's own motion validator) and certified again.  Lengths are in (x, y, R theta),
// R the robot radius (Scene::robot_radius): the sum over segments of sqrt(dx^2 + dy^2 + (R dtheta)^2).
// The second table puts tightfit's path length beside the shortest certified simplified OMPL path of
// each planner and of all.
//
// OMPL.app problems both ways: each OMPL planner also runs with tightfit_ompl::CertifiedMotionValidator
// (every motion certified continuously for the whole polygon) in place of the DiscreteMotionValidator;
// the third table gives both.
//
// OMPL setup (what a user does): SE2StateSpace; bounds = the scene boundary's bounding box, or for an
// OMPL.app problem its volume (the bounds of the reference point, as in OMPL.app).  State validity is
// tightfit's own whole-polygon pose check (tightfit_ompl::StateValidityChecker); motions are
// checked by OMPL's DiscreteMotionValidator at the resolution below; the goal threshold is
// 1e-9 * robot diameter; only an exact solution counts as solved.  Planners: RRTConnect, and KPIECE1,
// PRM, EST, LBKPIECE1 of which the best is shown (most runs solved, then the smallest median).
//
// Resolution: OMPL's default, setStateValidityCheckingResolution(0.01), for OMPL.app's problems and
// scenes whose clearance is unknown.  For a corpus scene of clearance c (the scene's "corpus" key, or
// examples/scenes/README.md's table) it is tied to the clearance: the largest resolution (at most
// 0.01) at which no robot point moves more than the clearance per side, c D / 2, between two checked
// states (a point moves at most |dp| + R |dtheta| along a segment; found by halving until OMPL's
// validSegmentCount on a pure translation, a pure rotation and a combined move all keep within it).
//
// Every solved OMPL path is converted to tightfit poses (theta unwrapped along the shortest arcs, as
// OMPL's SO2 interpolation moves; ends set exactly to start and goal, the goal at goal.theta + 2 pi k
// when the path arrives k whole turns away) and certified with tightfit::validate_path, the
// continuous check of the whole polygon along every segment.
//
// Seeds: each OMPL run is a forked child that calls ompl::RNG::setSeed(seed) before any OMPL random
// number generator exists (OMPL allows the seed to be set only once per process), so run k really is
// seed k and reproducible alone.  tightfit runs once (it is deterministic), also in a forked child,
// so that every run starts from a fresh heap as the CLI does.
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/est/EST.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <ompl/config.h>
#include <ompl/geometric/PathSimplifier.h>

#include "tightfit/import_omplapp.hpp"
#include "tightfit/ompl/motion_validator.hpp"
#include "tightfit/ompl/se2.hpp"
#include "tightfit/ompl/state_validity.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fs = std::filesystem;

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kDefaultResolution = 0.01;  // OMPL's default
const char* const kReference = "RRTConnect";
const char* const kOthers[] = {"KPIECE1", "PRM", "EST", "LBKPIECE1"};

// Clearances (fractions of D) of the scenes without a "corpus" key, from examples/scenes/README.md
// (infeasible's slot is 2 % narrower than the peg: no tie).
const std::map<std::string, double> kReadmeClearance = {
    {"wrench", 0.05},     {"feeder", 0.03},      {"rail", 0.03},       {"rail_6", 0.06},    {"rail_2", 0.02},
    {"fish", 0.05},       {"peg_slot_10", 0.10}, {"peg_slot_5", 0.05}, {"peg_slot_3", 0.03}, {"peg_slot_2", 0.02},
    {"peg_slot_1", 0.01}, {"peg_slot_0.5", 0.005}, {"bend_10", 0.10},  {"bend_5", 0.05},     {"bend_3", 0.03},
    {"bend_2", 0.02},     {"bend_1", 0.01},      {"bend_0.5", 0.005},   {"infeasible", -0.02},
};

struct Problem {
  std::string name;
  bool omplapp = false;
  Scene scene;
  Box bounds;                ///< of the reference point, for OMPL
  double clearance = NAN;    ///< fraction of D; NaN: unknown
  double gap = NAN;          ///< clearance per side, c D / 2; NaN: untied (default resolution)
};

/// One OMPL run (plain data: it crosses a pipe).
struct RunResult {
  bool finished = false;  ///< the child reported back
  bool solved = false;    ///< exact solution
  bool certified = false; ///< validate_path certifies the raw path
  int turns = 0;          ///< the path arrives at goal.theta + 2 pi turns
  double time_s = 0.0;    ///< wall time of SimpleSetup::solve (after setup)
  double resolution = 0.0;
  long states = 0;
  int status_code = 0;    ///< ompl::base::PlannerStatus::StatusType
  double length = NAN;    ///< of the raw path, in (x, y, R theta)
  double simplified_length = NAN;
  bool simplified_certified = false;
  double simplify_s = 0.0;
  char status[48] = {};
};

/// tightfit's run (plain data).
struct TightfitRun {
  bool finished = false;
  bool solved = false;
  bool certified = false;  ///< validate_path, again, on the returned path
  double time_s = 0.0;     ///< to the first certified path: PlanStats::time_s - shorten_time_s
  double shorten_s = 0.0;  ///< PlanStats::shorten_time_s, the certified shortening after it
  double total_s = 0.0;    ///< PlanStats::time_s
  long opened = 0, closed = 0, steps = 0;
  double length = NAN;  ///< in (x, y, R theta)
  char status[32] = {};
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
  turns = static_cast<int>(std::lround((poses.back().theta - scene.goal.theta) / kTwoPi));
  poses.back() = {scene.goal.x, scene.goal.y, scene.goal.theta + kTwoPi * turns};
  return poses;
}

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "RRTConnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "KPIECE1") return std::make_shared<og::KPIECE1>(si);
  if (name == "PRM") return std::make_shared<og::PRM>(si);
  if (name == "EST") return std::make_shared<og::EST>(si);
  return std::make_shared<og::LBKPIECE1>(si);
}

using tightfit_ompl::make_space;

/// Path length in (x, y, R theta): the sum over segments of sqrt(dx^2 + dy^2 + (R dtheta)^2).
double path_length(const std::vector<Pose>& path, double radius) {
  double l = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i)
    l += std::sqrt(std::pow(path[i].x - path[i - 1].x, 2) + std::pow(path[i].y - path[i - 1].y, 2) +
                   std::pow(radius * (path[i].theta - path[i - 1].theta), 2));
  return l;
}

/// The largest robot-point travel between two checked states at `resolution`, over a pure
/// translation, a pure rotation and a move that does both (validSegmentCount decides the spacing).
double point_travel_per_check(const Box& b, double radius, double resolution) {
  const auto space = make_space(b);
  space->setLongestValidSegmentFraction(resolution);
  space->setup();
  ob::ScopedState<ob::SE2StateSpace> a(space), c(space);
  a->setXY(0.5 * (b.lo.x + b.hi.x), 0.5 * (b.lo.y + b.hi.y));
  a->setYaw(0.0);
  double worst = 0.0;
  for (const auto& [dx, dth] : {std::pair{1.0, 0.0}, std::pair{0.0, 1.0}, std::pair{1.0, 1.0 / std::max(radius, 1e-9)}}) {
    c = a;
    c->setX(a->getX() + dx);
    c->setYaw(dth);
    const unsigned n = std::max(1u, space->validSegmentCount(a.get(), c.get()));
    worst = std::max(worst, (dx + radius * dth) / n);
  }
  return worst;
}

/// The resolution for problem p: OMPL's default, or tied to the clearance (see the file comment).
double resolution_for(const Problem& p) {
  if (std::isnan(p.gap)) return kDefaultResolution;
  double r = kDefaultResolution;
  const double radius = p.scene.robot_radius();
  for (int i = 0; i < 60 && point_travel_per_check(p.bounds, radius, r) > p.gap; ++i) r *= 0.5;
  return r;
}

/// One OMPL run, in this (child) process.  Everything OMPL is created after setSeed.
RunResult run_ompl(const Problem& p, const std::string& planner, int seed, double seconds, bool certified_motions) {
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  const Scene& scene = p.scene;
  RunResult r;
  r.resolution = resolution_for(p);
  const auto space = make_space(p.bounds);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr& si = ss.getSpaceInformation();
  const auto shared = std::make_shared<const Scene>(scene);
  si->setStateValidityChecker(std::make_shared<tightfit_ompl::StateValidityChecker>(si, shared));
  si->setStateValidityCheckingResolution(r.resolution);
  if (certified_motions) si->setMotionValidator(std::make_shared<tightfit_ompl::CertifiedMotionValidator>(si, shared));
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(scene.start.x, scene.start.y);
  start->setYaw(wrap_pi(scene.start.theta));
  goal->setXY(scene.goal.x, scene.goal.y);
  goal->setYaw(wrap_pi(scene.goal.theta));
  ss.setStartAndGoalStates(start, goal, 1e-9 * scene.robot_diameter());
  ss.setPlanner(make_planner(planner, ss.getSpaceInformation()));
  ss.setup();

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = ss.solve(seconds);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::snprintf(r.status, sizeof r.status, "%s", status.asString().c_str());
  r.status_code = static_cast<int>(ob::PlannerStatus::StatusType(status));
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!r.solved) return r;
  const double radius = scene.robot_radius();
  const auto certify = [&](const og::PathGeometric& path, double& length) {
    int turns = 0;
    const std::vector<Pose> poses = to_poses(path, scene, turns);
    Scene target = scene;  // the same physical goal, at the winding the path arrives with
    target.goal.theta = scene.goal.theta + kTwoPi * turns;
    length = path_length(poses, radius);
    return std::pair{validate_path(target, poses).valid, static_cast<long>(poses.size())};
  };
  std::tie(r.certified, r.states) = certify(ss.getSolutionPath(), r.length);
  // What an OMPL user does next: simplify (shortcutting and smoothing, under the same motion check).
  const auto s0 = std::chrono::steady_clock::now();
  og::PathGeometric simplified(ss.getSolutionPath());
  og::PathSimplifier(si).simplify(simplified, seconds);
  r.simplify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  r.simplified_certified = certify(simplified, r.simplified_length).first;
  return r;
}

TightfitRun run_tightfit(const Problem& p, double seconds) {
  TightfitRun t;
  PlannerOptions o = options_from_scene(p.scene);
  o.time_limit_s = seconds;
  CellPlanner planner(p.scene, o);
  const PlanResult r = planner.solve();
  t.solved = r.status == PlanStatus::solved;
  t.certified = t.solved && validate_path(p.scene, r.path).valid;
  if (t.solved) t.length = path_length(r.path, p.scene.robot_radius());
  t.time_s = r.stats.time_s - r.stats.shorten_time_s;
  t.shorten_s = r.stats.shorten_time_s;
  t.total_s = r.stats.time_s;
  t.opened = r.stats.opened_nodes;
  t.closed = r.stats.closed_nodes;
  t.steps = r.stats.raw_poses - 1;  // the search's own steps: shortening merges them
  std::snprintf(t.status, sizeof t.status, "%s", to_string(r.status));
  return t;
}

/// Runs `work` in a forked child and reads its plain-data result back; `died` is set when the child
/// did not report (its status says why).
template <class Result, class Work>
Result forked(Work work, double seconds, bool& died, std::string& why) {
  Result r{};
  died = true;
  int fd[2];
  if (pipe(fd) != 0) {
    why = std::strerror(errno);
    return r;
  }
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) {
    why = std::strerror(errno);
    close(fd[0]);
    close(fd[1]);
    return r;
  }
  if (pid == 0) {
    close(fd[0]);
    // Safety net: a run that hangs far past its limit (certification included) is killed.
    alarm(static_cast<unsigned>(std::ceil(seconds)) * 4 + 300);
    Result out{};
    try {
      out = work();
      out.finished = true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ompl_compare: run failed: %s\n", e.what());
    }
    const char* q = reinterpret_cast<const char*>(&out);
    for (std::size_t left = sizeof out; left > 0;) {
      const ssize_t w = write(fd[1], q, left);
      if (w <= 0) break;
      q += w;
      left -= static_cast<std::size_t>(w);
    }
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  char* q = reinterpret_cast<char*>(&r);
  std::size_t got = 0;
  while (got < sizeof r) {
    const ssize_t n = read(fd[0], q + got, sizeof r - got);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  close(fd[0]);
  int wstatus = 0;
  waitpid(pid, &wstatus, 0);
  if (got != sizeof r || !r.finished) {
    r = Result{};
    why = WIFSIGNALED(wstatus) ? strsignal(WTERMSIG(wstatus)) : "no result";
    return r;
  }
  died = false;
  return r;
}

/// The median over all runs, an unsolved run counting as infinitely long: +inf when at least half
/// of the runs are unsolved (the table prints "> limit").
double censored_median(const std::vector<RunResult>& runs) {
  std::vector<double> t;
  for (const RunResult& r : runs) t.push_back(r.solved ? r.time_s : INFINITY);
  if (t.empty()) return NAN;
  std::sort(t.begin(), t.end());
  const std::size_t n = t.size();
  return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

int solved_count(const std::vector<RunResult>& runs) {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const RunResult& r) { return r.solved; }));
}

int certified_count(const std::vector<RunResult>& runs) {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const RunResult& r) { return r.certified; }));
}

std::string fmt_time(double t, double limit) {
  char buf[40];
  if (std::isnan(t)) return "–";
  if (std::isinf(t)) {
    std::snprintf(buf, sizeof buf, "> %.3g", limit);
    return buf;
  }
  std::snprintf(buf, sizeof buf, t < 0.01 ? "%.4f" : t < 10 ? "%.3f" : "%.1f", t);
  return buf;
}

std::string success(const std::vector<RunResult>& runs) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%d/%zu (%d cert.)", solved_count(runs), runs.size(), certified_count(runs));
  return buf;
}

std::string percent(double c) {
  if (std::isnan(c)) return "?";
  char buf[24];
  std::snprintf(buf, sizeof buf, "%g %%", 100.0 * c);
  return buf;
}

struct Options {
  double time_limit = 2.0;
  double tightfit_time_limit = -1.0;  ///< < 0: the same as time_limit
  int seeds = 3;
  std::string scenes = TIGHTFIT_SCENES_DIR;
  std::string omplapp;
  std::string ompl_log;  ///< --ompl-log: OMPL benchmark log(s); empty: none
  std::vector<std::string> names;
};

bool parse_args(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](double lo) -> double {
      if (i + 1 >= argc) return NAN;
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      return *end == '\0' && v >= lo && std::isfinite(v) ? v : NAN;
    };
    if (a == "--time-limit") {
      if (!((o.time_limit = value(0.0)) > 0)) return false;
    } else if (a == "--tightfit-time-limit") {
      if (!((o.tightfit_time_limit = value(0.0)) > 0)) return false;
    } else if (a == "--seeds") {
      const double v = value(1.0);
      if (std::isnan(v) || v != std::floor(v) || v > 100) return false;
      o.seeds = static_cast<int>(v);
    } else if (a == "--scenes" && i + 1 < argc) {
      o.scenes = argv[++i];
    } else if (a == "--omplapp" && i + 1 < argc) {
      o.omplapp = argv[++i];
    } else if (a == "--ompl-log" && i + 1 < argc) {
      o.ompl_log = argv[++i];
    } else if (!a.empty() && a[0] != '-') {
      o.names.push_back(a);
    } else {
      return false;
    }
  }
  if (o.tightfit_time_limit < 0) o.tightfit_time_limit = o.time_limit;
  return true;
}

bool wanted(const Options& o, const std::string& name) {
  return o.names.empty() || std::find(o.names.begin(), o.names.end(), name) != o.names.end();
}

std::vector<fs::path> files_with(const std::string& dir, const char* ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// The corpus scenes, and the clearance each states (its "corpus" key, else the README's table).
std::vector<Problem> corpus_problems(const Options& o) {
  std::vector<Problem> out;
  for (const fs::path& f : files_with(o.scenes, ".json")) {
    Problem p;
    p.name = f.stem().string();
    if (!wanted(o, p.name)) continue;
    try {
      p.scene = load_scene(f.string());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ompl_compare: skipping %s: %s\n", f.c_str(), e.what());
      continue;
    }
    for (const Vec2& v : p.scene.boundary) p.bounds.add(v);
    std::ifstream in(f);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("corpus") && j["corpus"].is_object() && j["corpus"].contains("clearance") &&
        j["corpus"]["clearance"].is_number())
      p.clearance = j["corpus"]["clearance"].get<double>();
    else if (const auto it = kReadmeClearance.find(p.name); it != kReadmeClearance.end())
      p.clearance = it->second;
    if (p.clearance > 0) p.gap = 0.5 * p.clearance * p.scene.robot_diameter();
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<Problem> omplapp_problems(const Options& o) {
  std::vector<Problem> out;
  if (o.omplapp.empty()) return out;
  for (const fs::path& f : files_with(o.omplapp, ".cfg")) {
    Problem p;
    p.name = f.stem().string();
    if (!wanted(o, p.name)) continue;
    p.omplapp = true;
    try {
      const OmplappProblem imported = import_omplapp_problem(f);
      p.scene = imported.scene;
      p.bounds = imported.volume;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ompl_compare: skipping %s: %s\n", f.c_str(), e.what());
      continue;
    }
    out.push_back(std::move(p));
  }
  return out;
}

struct Row {
  const Problem* problem = nullptr;
  double resolution = kDefaultResolution;
  TightfitRun tightfit;
  std::map<std::string, std::vector<RunResult>> runs;  ///< by planner
  /// OMPL.app problems: the same planners under the certified motion validator.
  std::map<std::string, std::vector<RunResult>> certified_runs;
  double seconds = 0.0;  ///< wall time spent on the row
};

std::vector<std::string> planner_names() {
  std::vector<std::string> planners = {kReference};
  planners.insert(planners.end(), std::begin(kOthers), std::end(kOthers));
  return planners;
}

std::string fmt_length(double l) {
  if (!std::isfinite(l)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", l);
  return buf;
}

/// The shortest certified simplified path among `runs`; NaN when none.
double shortest_certified(const std::vector<RunResult>& runs) {
  double best = NAN;
  for (const RunResult& r : runs)
    if (r.solved && r.simplified_certified && !(r.simplified_length >= best)) best = r.simplified_length;
  return best;
}

int simplified_certified_count(const std::vector<RunResult>& runs) {
  return static_cast<int>(std::count_if(runs.begin(), runs.end(), [](const RunResult& r) { return r.simplified_certified; }));
}

/// Path quality: tightfit's length beside each planner's shortest certified simplified path.
void print_length_row(const Row& row) {
  const Problem& p = *row.problem;
  std::string line = "| " + p.name + " | " + fmt_length(row.tightfit.length) + " |";
  double best = NAN;
  std::string best_planner = "–";
  for (const std::string& name : planner_names()) {
    const std::vector<RunResult>& runs = row.runs.at(name);
    const double l = shortest_certified(runs);
    char cell[64];
    std::snprintf(cell, sizeof cell, " %s (%d/%zu) |", fmt_length(l).c_str(), simplified_certified_count(runs), runs.size());
    line += cell;
    if (std::isfinite(l) && !(l >= best)) best = l, best_planner = name;
  }
  char tail[96] = " – |";
  if (std::isfinite(best) && std::isfinite(row.tightfit.length)) std::snprintf(tail, sizeof tail, " %.3g |", row.tightfit.length / best);
  // The simplification time of the solved runs (an unsolved run is not simplified).
  std::vector<double> simplify;
  for (const RunResult& r : row.runs.at(kReference))
    if (r.solved) simplify.push_back(r.simplify_s);
  std::sort(simplify.begin(), simplify.end());
  const std::size_t k = simplify.size();
  const double simplify_median = k == 0 ? NAN : k % 2 ? simplify[k / 2] : 0.5 * (simplify[k / 2 - 1] + simplify[k / 2]);
  std::printf("%s %s (%s) |%s %s | %s |\n", line.c_str(), fmt_length(best).c_str(), best_planner.c_str(), tail,
              row.tightfit.solved ? fmt_time(row.tightfit.shorten_s, 0).c_str() : "–", fmt_time(simplify_median, 0).c_str());
}

/// OMPL.app problems both ways: OMPL's discrete motion check beside the certified motion validator.
void print_both_ways_row(const Row& row, const Options& o) {
  for (const std::string& name : planner_names()) {
    const auto& d = row.runs.at(name);
    const auto it = row.certified_runs.find(name);
    if (it == row.certified_runs.end()) return;
    const auto& c = it->second;
    std::printf("| %s | %s | %s | %s | %d/%zu | %s |\n", row.problem->name.c_str(), name.c_str(), success(d).c_str(),
                fmt_time(censored_median(d), o.time_limit).c_str(), solved_count(c), c.size(),
                fmt_time(censored_median(c), o.time_limit).c_str());
  }
}

/// The file the OMPL log of `scene` goes to (--ompl-log; see the file comment).
std::string log_file_for(const Options& o, const std::string& scene, std::size_t scenes) {
  if (scenes == 1) return o.ompl_log;
  const fs::path f(o.ompl_log);
  return (f.parent_path() / (f.stem().string() + "." + scene + f.extension().string())).string();
}

std::string log_number(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/// One run's values, in the order of kLogProperties.
std::string log_run(double time_s, bool solved, int status, double length, double simplified_length, bool certified,
                    bool simplified_certified, double simplify_s, int seed) {
  std::string out;
  for (const std::string& v : {log_number(time_s), std::string(solved ? "1" : "0"), std::to_string(status),
                               log_number(length), log_number(simplified_length), std::string(certified ? "1" : "0"),
                               std::string(simplified_certified ? "1" : "0"), log_number(simplify_s), std::to_string(seed)})
    out += v + "; ";
  return out + "\n";
}

const char* const kLogProperties[] = {"time REAL", "solved BOOLEAN", "status ENUM", "length REAL", "simplified length REAL",
                                      "certified BOOLEAN", "simplified certified BOOLEAN", "simplification time REAL",
                                      "seed INTEGER"};

/// The row's runs as one OMPL benchmark experiment (Benchmark::saveResultsToStream's grammar, as
/// ompl_benchmark_statistics reads it).  Written atomically.
void write_ompl_log(const Row& row, const Options& o, const std::string& file) {
  const Problem& p = *row.problem;
  // config.h's OMPL_VERSION is empty in Debian's build; the numeric parts are not.
  std::string out = "OMPL version " + std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
                    std::to_string(OMPL_PATCH_VERSION) + "\n";
  out += "Experiment " + p.name + "\n";
  char host[256] = "localhost";
  gethostname(host, sizeof host - 1);
  out += std::string("Running on ") + host + "\n";
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", std::gmtime(&now));
  out += std::string("Starting at ") + date + "\n";
  out += "<<<|\nScene " + p.name + (p.omplapp ? " (OMPL.app)" : " (tightfit corpus)") +
         "; tightfit ompl_compare; SE2StateSpace; state validity: tightfit_ompl::StateValidityChecker\n|>>>\n";
  out += "<<<|\n|>>>\n";
  out += "1 is the random seed\n";
  out += log_number(o.time_limit) + " seconds per run\n";
  out += "4096 MB per run\n";
  out += std::to_string(o.seeds) + " runs per planner\n";
  out += log_number(row.seconds) + " seconds spent to collect the data\n";
  out += "1 enum type\nstatus";
  for (int k = 0; k < ob::PlannerStatus::TYPE_COUNT; ++k)
    out += "|" + ob::PlannerStatus(static_cast<ob::PlannerStatus::StatusType>(k)).asString();
  out += "\n";
  std::vector<std::pair<std::string, const std::vector<RunResult>*>> planners;
  for (const std::string& name : planner_names()) planners.emplace_back("geometric_" + name, &row.runs.at(name));
  for (const auto& [name, runs] : row.certified_runs) planners.emplace_back("geometric_" + name + "_certified", &runs);
  out += std::to_string(planners.size() + 1) + " planners\n";
  const auto header = [&](const std::string& name, std::size_t runs) {
    out += name + "\n0 common properties\n" + std::to_string(std::size(kLogProperties)) + " properties for each run\n";
    for (const char* prop : kLogProperties) out += std::string(prop) + "\n";
    out += std::to_string(runs) + " runs\n";
  };
  const TightfitRun& t = row.tightfit;
  header("geometric_tightfit", 1);
  const int t_status = t.solved ? ob::PlannerStatus::EXACT_SOLUTION
                       : std::string(t.status) == "limit" ? ob::PlannerStatus::TIMEOUT
                       : t.finished ? ob::PlannerStatus::ABORT : ob::PlannerStatus::CRASH;
  out += log_run(t.time_s, t.solved, t_status, t.length, t.length, t.certified, t.certified, t.shorten_s, 0);
  out += ".\n";
  for (const auto& [name, runs] : planners) {
    header(name, runs->size());
    int seed = 1;
    for (const RunResult& r : *runs)
      out += log_run(r.time_s, r.solved, r.finished ? r.status_code : static_cast<int>(ob::PlannerStatus::CRASH),
                     r.length, r.simplified_length, r.certified, r.simplified_certified, r.simplify_s, seed++);
    out += ".\n";
  }
  write_file_atomically(file, out);
}

void print_row(const Row& row, const Options& o) {
  const Problem& p = *row.problem;
  const TightfitRun& t = row.tightfit;
  // The best of the others: most runs solved, then the smallest censored median.
  std::string best;
  for (const char* name : kOthers) {
    const auto& r = row.runs.at(name);
    if (best.empty()) {
      best = name;
      continue;
    }
    const auto& b = row.runs.at(best);
    if (solved_count(r) > solved_count(b) || (solved_count(r) == solved_count(b) && censored_median(r) < censored_median(b)))
      best = name;
  }
  const std::vector<RunResult>& ref = row.runs.at(kReference);
  const double ref_median = censored_median(ref);
  std::string tf_time = t.solved ? fmt_time(t.time_s, 0) : std::string(t.status) + " at " + fmt_time(t.total_s, 0);
  if (t.solved && !t.certified) tf_time += " (NOT certified)";
  char per_cell[32] = "–", efficiency[32] = "–", ratio[32] = "–", res[32];
  if (t.closed > 0) std::snprintf(per_cell, sizeof per_cell, "%.3f", 1e3 * t.time_s / static_cast<double>(t.closed));
  if (t.solved && t.steps > 0) std::snprintf(efficiency, sizeof efficiency, "%.1f", static_cast<double>(t.opened) / t.steps);
  if (t.solved && std::isfinite(ref_median)) std::snprintf(ratio, sizeof ratio, "%.3g", t.time_s / ref_median);
  else if (t.solved && std::isinf(ref_median)) std::snprintf(ratio, sizeof ratio, "< %.3g", t.time_s / o.time_limit);
  else if (!t.solved && t.finished && std::isfinite(ref_median)) std::snprintf(ratio, sizeof ratio, "> %.3g", t.total_s / ref_median);
  std::snprintf(res, sizeof res, "%.3g", row.resolution);
  std::printf("| %s | %s | %s | %s | %s | %ld | %s | %s | %s | %s | %s | %s | %s | %s |\n", p.name.c_str(),
              p.omplapp ? "OMPL.app" : "corpus", p.omplapp ? "–" : percent(p.clearance).c_str(), res, tf_time.c_str(), t.closed, per_cell,
              efficiency, fmt_time(ref_median, o.time_limit).c_str(), success(ref).c_str(), best.c_str(),
              fmt_time(censored_median(row.runs.at(best)), o.time_limit).c_str(), success(row.runs.at(best)).c_str(), ratio);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse_args(argc, argv, o)) {
    std::fprintf(stderr,
                 "usage: ompl_compare [--time-limit S] [--tightfit-time-limit S] [--seeds N] [--scenes DIR] "
                 "[--omplapp DIR] [--ompl-log FILE] [NAME...]\n");
    return 2;
  }
#if defined(__GLIBC__)
  mallopt(M_TRIM_THRESHOLD, 64 << 20);  // as the CLI does (app/main.cpp): no page fault per cell
#endif
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const auto started = std::chrono::steady_clock::now();
  std::vector<Problem> problems;
  try {
    problems = corpus_problems(o);
    std::vector<Problem> more = omplapp_problems(o);
    problems.insert(problems.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ompl_compare: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "ompl_compare: %zu scenes, %.3g s per OMPL run, %.3g s for tightfit, seeds 1..%d\n",
               problems.size(), o.time_limit, o.tightfit_time_limit, o.seeds);

  std::vector<Row> rows;
  for (const Problem& p : problems) {
    Row row;
    row.problem = &p;
    bool died = false;
    std::string why;
    row.tightfit = forked<TightfitRun>([&] { return run_tightfit(p, o.tightfit_time_limit); }, o.tightfit_time_limit, died, why);
    if (died) std::snprintf(row.tightfit.status, sizeof row.tightfit.status, "died (%s)", why.c_str());
    std::fprintf(stderr, "  %s tightfit: %s %.3f s to the first path, %.3f s shortening, %ld closed\n", p.name.c_str(),
                 row.tightfit.status, row.tightfit.time_s, row.tightfit.shorten_s, row.tightfit.closed);
    const auto row_started = std::chrono::steady_clock::now();
    for (const bool certified_motions : {false, true}) {
      if (certified_motions && !p.omplapp) break;  // both ways: OMPL.app's problems
      for (const std::string& planner : planner_names()) {
        for (int seed = 1; seed <= o.seeds; ++seed) {
          RunResult r = forked<RunResult>([&] { return run_ompl(p, planner, seed, o.time_limit, certified_motions); },
                                          2.0 * o.time_limit, died, why);
          if (died) std::snprintf(r.status, sizeof r.status, "died (%s)", why.c_str());
          if (r.finished) row.resolution = r.resolution;
          std::fprintf(stderr, "  %s %s%s seed %d: %s %.3f s%s\n", p.name.c_str(), planner.c_str(),
                       certified_motions ? " (certified motions)" : "", seed, r.status, r.time_s,
                       r.solved ? (r.certified ? ", certified" : ", NOT certified") : "");
          (certified_motions ? row.certified_runs : row.runs)[planner].push_back(r);
        }
      }
    }
    row.seconds = row.tightfit.total_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - row_started).count();
    if (!o.ompl_log.empty()) {
      const std::string file = log_file_for(o, p.name, problems.size());
      try {
        write_ompl_log(row, o, file);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "ompl_compare: %s\n", e.what());
        return 1;
      }
      std::fprintf(stderr, "  %s: OMPL benchmark log written to %s\n", p.name.c_str(), file.c_str());
    }
    rows.push_back(std::move(row));
  }

  std::printf("## tightfit vs OMPL 1.5: %zu scenes, %.3g s per OMPL run, %.3g s for tightfit, seeds 1..%d\n\n",
              rows.size(), o.time_limit, o.tightfit_time_limit, o.seeds);
  std::printf("tightfit s to first path: PlanStats::time_s - shorten_time_s (cover, search and certification, "
              "without the certified shortening that follows; one deterministic run), beside OMPL's "
              "SimpleSetup::solve without simplification; the ratio column divides the two (the path-length "
              "table gives both sides' improvement times). ms/cell: tightfit s per closed cell. opened/step: "
              "opened cells per step of the search's raw path, before shortening (1 is a search that opens only the cells it uses). OMPL medians: over all runs, an unsolved run counting as longer than "
              "the limit (\"> limit\" when at least half are unsolved). solved (cert.): exact solutions, and "
              "how many of them tightfit::validate_path certifies for the whole polygon between the states. "
              "best other: of KPIECE1, PRM, EST, LBKPIECE1, the most runs solved, then the smallest median. "
              "resolution: OMPL's state validity checking resolution (0.01: OMPL's default; smaller: tied to "
              "the clearance per side).\n\n");
  std::printf("| scene | source | clearance | resolution | tightfit s to first path | closed cells | ms/cell | opened/step | "
              "RRT-Connect median s | RRT-Connect solved (cert.) | best other | its median s | its solved (cert.) | "
              "tightfit / RRT-Connect |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) print_row(row, o);

  std::printf("\n## Path length in (x, y, R theta), R the robot radius\n\n");
  std::printf("tightfit: its certified (shortened) path. Each OMPL planner: the shortest of its simplified paths "
              "(PathSimplifier::simplify) that tightfit::validate_path certifies, and (certified/runs). "
              "ratio: tightfit / the shortest certified OMPL path. Improvement times: tightfit's certified "
              "shortening (PlanStats::shorten_time_s) and the median PathSimplifier::simplify time of "
              "RRT-Connect's solved runs.\n\n");
  std::string head = "| scene | tightfit |", rule = "|---|---|";
  for (const std::string& name : planner_names()) head += " " + name + " |", rule += "---|";
  std::printf("%s shortest certified OMPL | tightfit / shortest | tightfit shortening s | RRT-Connect simplify median s |\n"
              "%s---|---|---|---|\n", head.c_str(), rule.c_str());
  for (const Row& row : rows) print_length_row(row);

  bool any_omplapp = false;
  for (const Row& row : rows) any_omplapp = any_omplapp || !row.certified_runs.empty();
  if (any_omplapp) {
    std::printf("\n## OMPL.app problems both ways: OMPL's discrete motion check and the certified motion validator\n\n");
    std::printf("discrete: DiscreteMotionValidator at the resolution of the first table; solved (cert.): exact "
                "solutions, and how many validate_path certifies. certified: tightfit_ompl::CertifiedMotionValidator "
                "(every motion certified continuously: every path it returns is certified). Medians as above.\n\n");
    std::printf("| problem | planner | discrete solved (cert.) | discrete median s | certified solved | certified median s |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const Row& row : rows) print_both_ways_row(row, o);
  }
  std::fprintf(stderr, "ompl_compare: %.0f s in all\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return 0;
}
