// Randomized stress run (issue 3 section 1): random tight scenes, each built around a known feasible
// route (tests/support/random_scene.hpp), planned with the default PlannerOptions (certify on) and a
// per-scene time limit; every solved path is re-validated with tightfit::validate_path and, with
// --oracle, with the independent checker tests/oracle/validate_path.py.
//
//   build/bench/stress [--count N] [--seed S] [--clearance C] [--time-limit T] [--legs L] [--oracle]
//                      [--out DIR] [--verbose] [--write-all]   (--write-all keeps every scene and path, not only failures)
//
// Scene i (0-based) has seed S + i and clearance C, or kClearanceMix[i % 6] (10 % ... 0.5 %) without
// --clearance; `--seed S+i --count 1 --clearance C` replays it alone.  Every scene has a feasible
// route, so no_path is a completeness bug; invalid paths (including a planner that throws
// std::logic_error because its own path failed certification) are soundness bugs.  The scene of
// every no_path, limit, invalid or error case is written to DIR (default /tmp/tightfit-stress) for
// `build/tightfit plan`.  Prints markdown tables; exit status 0 unless a path was invalid.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <vector>

#include "random_scene.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
using tightfit_stress::kClearanceMix;

namespace {

struct Args {
  long count = 1000;
  unsigned long long seed = 1;
  double clearance = 0.0;  // 0: the mix
  int legs = 0;            // 0: 1-3, drawn per seed
  double time_limit = 10.0;
  bool oracle = false;
  bool verbose = false;
  bool write_all = false;
  std::string out = "/tmp/tightfit-stress";
};

[[noreturn]] void usage(const char* msg) {
  std::fprintf(stderr,
               "%s\nusage: stress [--count N=1000] [--seed S=1] [--clearance C (0.005..0.1; default: the mix "
               "10%%,5%%,3%%,2%%,1%%,0.5%%)] [--time-limit T=10] [--legs L (1..3; default: drawn per seed)] [--oracle] [--out DIR=/tmp/tightfit-stress] "
               "[--verbose] [--write-all]\n",
               msg);
  std::exit(2);
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + k).c_str());
      return argv[++i];
    };
    try {
      if (k == "--count") a.count = std::stol(value());
      else if (k == "--seed") a.seed = std::stoull(value());
      else if (k == "--clearance") a.clearance = std::stod(value());
      else if (k == "--time-limit") a.time_limit = std::stod(value());
      else if (k == "--legs") a.legs = std::stoi(value());
      else if (k == "--out") a.out = value();
      else if (k == "--oracle") a.oracle = true;
      else if (k == "--verbose") a.verbose = true;
      else if (k == "--write-all") a.write_all = true;
      else usage(("unknown argument " + k).c_str());
    } catch (const std::logic_error&) {
      usage(("bad value for " + k).c_str());
    }
  }
  if (a.count < 1) usage("--count must be >= 1");
  if (a.legs < 0 || a.legs > 3) usage("--legs must be 1, 2 or 3");
  if (a.clearance != 0.0 && !(a.clearance > 0.0 && a.clearance <= 0.5)) usage("--clearance must be in (0, 0.5]");
  return a;
}

/// The outcome classes of the table.
enum Outcome { kValid, kInvalid, kNoPath, kLimit, kInvalidStart, kInvalidGoal, kError, kOutcomes };
const char* kOutcomeName[] = {"valid", "invalid", "no_path", "limit", "invalid_start", "invalid_goal", "error"};

struct Row {
  long scenes = 0;
  long solved = 0;
  long outcome[kOutcomes] = {};
  long oracle_rejects = 0;
  std::vector<double> times;  // wall clock, what the time limit applies to
  double cpu_s = 0.0;         // process CPU time: less sensitive to other load on the machine
  std::vector<double> opened;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double maximum(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }
double total(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

std::string tag(unsigned long long seed, double clearance) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "stress-seed%llu-c%g", seed, clearance * 100);
  return buf;
}

/// Runs the independent checker; 0 valid, 1 invalid, 2 bad input, -1 could not run.
int run_oracle(const std::string& scene_file, const std::string& path_file) {
  const std::string cmd = std::string("/usr/bin/python3 ") + TIGHTFIT_ORACLE + " '" + scene_file + "' '" +
                          path_file + "' > '" + path_file + ".oracle.json' 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

void print_row(const char* label, const Row& r, bool oracle) {
  std::printf("| %s | %ld | %ld |", label, r.scenes, r.solved);
  for (int o = 0; o < kOutcomes; ++o) std::printf(" %ld |", r.outcome[o]);
  if (oracle) std::printf(" %ld |", r.oracle_rejects);
  std::printf(" %.1f | %.1f | %.3f | %.3f | %.0f | %.0f |\n", total(r.times), r.cpu_s, median(r.times), maximum(r.times),
              median(r.opened), maximum(r.opened));
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv);
  std::filesystem::create_directories(args.out);
  std::map<double, Row> rows;
  Row all;
  tightfit_stress::RejectCounts rejected;
  long attempts = 0, generator_failures = 0;
  double generate_s = 0.0;
  std::vector<std::string> failures;
  const auto wall0 = std::chrono::steady_clock::now();

  for (long i = 0; i < args.count; ++i) {
    const unsigned long long seed = args.seed + static_cast<unsigned long long>(i);
    tightfit_stress::RandomSceneOptions gen;
    gen.clearance = args.clearance != 0.0 ? args.clearance : kClearanceMix[i % 6];
    if (args.legs != 0) gen.min_legs = gen.max_legs = args.legs;
    const std::string name = tag(seed, gen.clearance);
    const auto g0 = std::chrono::steady_clock::now();
    tightfit_stress::RandomScene rs;
    try {
      rs = tightfit_stress::make_random_scene(seed, gen);
    } catch (const std::exception& e) {
      std::printf("%s: generator failed: %s\n", name.c_str(), e.what());
      ++generator_failures;
      continue;
    }
    generate_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    attempts += rs.attempts;
    rejected.self_approach += rs.rejected.self_approach;
    rejected.degenerate += rs.rejected.degenerate;
    rejected.short_corridor += rs.rejected.short_corridor;
    rejected.intrusion += rs.rejected.intrusion;
    rejected.scene_error += rs.rejected.scene_error;
    rejected.route_invalid += rs.rejected.route_invalid;

    PlannerOptions opts;
    opts.time_limit_s = args.time_limit;
    Outcome outcome = kError;
    PlanResult result;
    std::string detail;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    try {
      CellPlanner planner(rs.scene, opts);
      result = planner.solve(Termination(args.time_limit));
      switch (result.status) {
        case PlanStatus::solved: outcome = kValid; break;
        case PlanStatus::no_path: outcome = kNoPath; break;
        case PlanStatus::limit: outcome = kLimit; break;
        case PlanStatus::invalid_start: outcome = kInvalidStart; break;
        case PlanStatus::invalid_goal: outcome = kInvalidGoal; break;
      }
      detail = result.reason;
    } catch (const std::logic_error& e) {
      outcome = kInvalid;  // the planner's own certification rejected its path: a bug
      detail = std::string("logic_error: ") + e.what();
    } catch (const std::exception& e) {
      outcome = kError;
      detail = std::string("exception: ") + e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

    Row& row = rows[gen.clearance];
    const std::string scene_file = args.out + "/" + name + ".json";
    bool keep = outcome != kValid;
    if (result.status == PlanStatus::solved && outcome == kValid) {
      ++row.solved;
      ++all.solved;
      const Validation v = validate_path(rs.scene, result.path);
      if (!v.valid) {
        outcome = kInvalid;
        detail = "validate_path: " + v.reason;
        keep = true;
      }
      if (args.oracle) {
        write_file_atomically(scene_file, rs.json.dump(1));
        const std::string path_file = args.out + "/" + name + ".path.json";
        write_file_atomically(path_file, path_to_json(result).dump());
        const int rc = run_oracle(scene_file, path_file);
        if (rc != 0) {
          ++row.oracle_rejects;
          ++all.oracle_rejects;
          detail += " oracle exit " + std::to_string(rc);
          keep = true;
        } else if (!keep) {
          std::filesystem::remove(path_file);
          std::filesystem::remove(path_file + ".oracle.json");
          std::filesystem::remove(scene_file);
        }
      }
    }
    for (Row* r : {&row, &all}) {
      ++r->scenes;
      ++r->outcome[outcome];
      r->times.push_back(seconds);
      r->cpu_s += cpu;
      r->opened.push_back(static_cast<double>(result.stats.opened_nodes));
    }
    if (keep) {
      write_file_atomically(scene_file, rs.json.dump(1));
      if (!result.path.empty()) write_file_atomically(args.out + "/" + name + ".path.json", path_to_json(result).dump());
      char line[512];
      std::snprintf(line, sizeof line, "%s  %s  legs %d  opened %ld  closed %ld  %.2f s  %s", scene_file.c_str(),
                    kOutcomeName[outcome], rs.legs, result.stats.opened_nodes, result.stats.closed_nodes, seconds,
                    detail.substr(0, 200).c_str());
      failures.push_back(line);
      std::fprintf(stderr, "%s\n", line);
    } else if (args.write_all) {
      write_file_atomically(scene_file, rs.json.dump(1));
      write_file_atomically(args.out + "/" + name + ".path.json", path_to_json(result).dump());
    }
    if (!keep && args.verbose) {
      std::fprintf(stderr, "%s  %s  legs %d  opened %ld  %.2f s\n", name.c_str(), kOutcomeName[outcome], rs.legs,
                   result.stats.opened_nodes, seconds);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::printf("## Stress: %ld scenes, seeds %llu..%llu, time limit %g s per scene\n\n", args.count, args.seed,
              args.seed + static_cast<unsigned long long>(args.count) - 1, args.time_limit);
  std::printf("| clearance %% | scenes | solved |");
  for (int o = 0; o < kOutcomes; ++o) std::printf(" %s |", kOutcomeName[o]);
  if (args.oracle) std::printf(" oracle rejects |");
  std::printf(" total s | cpu s | median s | max s | median opened | max opened |\n|---|---|---|");
  for (int o = 0; o < kOutcomes; ++o) std::printf("---|");
  if (args.oracle) std::printf("---|");
  std::printf("---|---|---|---|---|---|\n");
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    char label[32];
    std::snprintf(label, sizeof label, "%g", it->first * 100);
    print_row(label, it->second, args.oracle);
  }
  print_row("**all**", all, args.oracle);
  std::printf("\nGenerator: %ld candidates for %ld scenes (%ld failed), %.1f s; rejected: self_approach %d, "
              "degenerate %d, short_corridor %d, intrusion %d, scene_error %d, route_invalid %d.  Wall time %.1f s.\n",
              attempts, args.count - generator_failures, generator_failures, generate_s, rejected.self_approach,
              rejected.degenerate, rejected.short_corridor, rejected.intrusion, rejected.scene_error, rejected.route_invalid, wall);
  if (!failures.empty()) {
    std::printf("\nScenes kept in %s (replay: build/tightfit plan FILE -o out.json):\n\n", args.out.c_str());
    for (const std::string& f : failures) std::printf("    %s\n", f.c_str());
  }
  return all.outcome[kInvalid] + all.oracle_rejects > 0 ? 1 : 0;
}
