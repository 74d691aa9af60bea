// tightfit against the OMPL 1.5 planners a user would pick instead, on every scene of the example
// corpus (examples/scenes/*.json, read from the folder) and on OMPL.app's planar problems (a folder of
// .cfg files, imported with tightfit_import).  Prints one markdown table; every figure is measured on
// this machine by this program.
//
//   ompl_compare [--time-limit S] [--tightfit-time-limit S] [--seeds N] [--scenes DIR]
//                [--omplapp DIR] [NAME...]
//
// --time-limit: seconds per OMPL run (default 2); --tightfit-time-limit: seconds for tightfit's run
// (default: the same); --seeds: OMPL runs per planner, seeds 1..N (default 3); --scenes: the corpus
// folder (default the source tree's examples/scenes); --omplapp: a folder of OMPL.app problems
// (e.g. /work/shared/omplapp/2D; none by default, their licence keeps them out of the repository);
// NAME...: only the scenes with these names (file stems).
//
// OMPL setup (what a user does): SE2StateSpace; bounds = the scene boundary's bounding box, or for an
// OMPL.app problem its volume (the bounds of the reference point, as in OMPL.app).  State validity is
// tightfit's own whole-polygon pose check (PoseChecker::check().collision == false); motions are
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
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <string>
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

#include "tightfit/import_omplapp.hpp"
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
  char status[48] = {};
};

/// tightfit's run (plain data).
struct TightfitRun {
  bool finished = false;
  bool solved = false;
  bool certified = false;  ///< validate_path, again, on the returned path
  double time_s = 0.0;
  long opened = 0, closed = 0, steps = 0;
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

std::shared_ptr<ob::SE2StateSpace> make_space(const Box& b) {
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, b.lo.x);
  bounds.setHigh(0, b.hi.x);
  bounds.setLow(1, b.lo.y);
  bounds.setHigh(1, b.hi.y);
  space->setBounds(bounds);
  return space;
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
RunResult run_ompl(const Problem& p, const std::string& planner, int seed, double seconds) {
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  const Scene& scene = p.scene;
  RunResult r;
  r.resolution = resolution_for(p);
  const auto space = make_space(p.bounds);
  og::SimpleSetup ss(space);
  const auto checker = std::make_shared<PoseChecker>(scene);
  // cap = 0: only the collision verdict is wanted (obstacles beyond the tolerance are skipped).
  ss.setStateValidityChecker([checker](const ob::State* st) {
    const auto* s = st->as<ob::SE2StateSpace::StateType>();
    return !checker->check({s->getX(), s->getY(), s->getYaw()}, 0.0).collision;
  });
  ss.getSpaceInformation()->setStateValidityCheckingResolution(r.resolution);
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
  r.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
  if (!r.solved) return r;
  const std::vector<Pose> poses = to_poses(ss.getSolutionPath(), scene, r.turns);
  Scene target = scene;  // the same physical goal, at the winding the path arrives with
  target.goal.theta = scene.goal.theta + kTwoPi * r.turns;
  r.states = static_cast<long>(poses.size());
  r.certified = validate_path(target, poses).valid;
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
  t.time_s = r.stats.time_s;
  t.opened = r.stats.opened_nodes;
  t.closed = r.stats.closed_nodes;
  t.steps = r.stats.steps;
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
};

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
  std::string tf_time = t.solved ? fmt_time(t.time_s, 0) : std::string(t.status) + " at " + fmt_time(t.time_s, 0);
  if (t.solved && !t.certified) tf_time += " (NOT certified)";
  char per_cell[32] = "–", efficiency[32] = "–", ratio[32] = "–", res[32];
  if (t.closed > 0) std::snprintf(per_cell, sizeof per_cell, "%.3f", 1e3 * t.time_s / static_cast<double>(t.closed));
  if (t.solved && t.steps > 0) std::snprintf(efficiency, sizeof efficiency, "%.1f", static_cast<double>(t.opened) / t.steps);
  if (t.solved && std::isfinite(ref_median)) std::snprintf(ratio, sizeof ratio, "%.3g", t.time_s / ref_median);
  else if (t.solved && std::isinf(ref_median)) std::snprintf(ratio, sizeof ratio, "< %.3g", t.time_s / o.time_limit);
  else if (!t.solved && t.finished && std::isfinite(ref_median)) std::snprintf(ratio, sizeof ratio, "> %.3g", t.time_s / ref_median);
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
                 "[--omplapp DIR] [NAME...]\n");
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
    std::fprintf(stderr, "  %s tightfit: %s %.3f s, %ld closed\n", p.name.c_str(), row.tightfit.status, row.tightfit.time_s,
                 row.tightfit.closed);
    std::vector<std::string> planners = {kReference};
    planners.insert(planners.end(), std::begin(kOthers), std::end(kOthers));
    for (const std::string& planner : planners) {
      for (int seed = 1; seed <= o.seeds; ++seed) {
        RunResult r = forked<RunResult>([&] { return run_ompl(p, planner, seed, o.time_limit); }, o.time_limit, died, why);
        if (died) std::snprintf(r.status, sizeof r.status, "died (%s)", why.c_str());
        if (r.finished) row.resolution = r.resolution;
        std::fprintf(stderr, "  %s %s seed %d: %s %.3f s%s\n", p.name.c_str(), planner.c_str(), seed, r.status, r.time_s,
                     r.solved ? (r.certified ? ", certified" : ", NOT certified") : "");
        row.runs[planner].push_back(r);
      }
    }
    rows.push_back(std::move(row));
  }

  std::printf("## tightfit vs OMPL 1.5: %zu scenes, %.3g s per OMPL run, %.3g s for tightfit, seeds 1..%d\n\n",
              rows.size(), o.time_limit, o.tightfit_time_limit, o.seeds);
  std::printf("tightfit s: PlanStats::time_s (cover, search and certification; one deterministic run). ms/cell: "
              "tightfit s per closed cell. opened/step: opened cells per path step (1 is a search that opens "
              "only the cells it uses). OMPL medians: over all runs, an unsolved run counting as longer than "
              "the limit (\"> limit\" when at least half are unsolved). solved (cert.): exact solutions, and "
              "how many of them tightfit::validate_path certifies for the whole polygon between the states. "
              "best other: of KPIECE1, PRM, EST, LBKPIECE1, the most runs solved, then the smallest median. "
              "resolution: OMPL's state validity checking resolution (0.01: OMPL's default; smaller: tied to "
              "the clearance per side).\n\n");
  std::printf("| scene | source | clearance | resolution | tightfit s | closed cells | ms/cell | opened/step | "
              "RRT-Connect median s | RRT-Connect solved (cert.) | best other | its median s | its solved (cert.) | "
              "tightfit / RRT-Connect |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& row : rows) print_row(row, o);
  std::fprintf(stderr, "ompl_compare: %.0f s in all\n",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return 0;
}
