// tightfit: the command-line front end.
//
//   tightfit plan SCENE.json -o PATH.json [--svg PICTURE.svg] [--svg-cover] [--time-limit SECONDS]
//                 [--max-nodes N] [--robot-points N] [--alpha-max RAD] [--heuristic-weight W]
//                 [--no-certify]
//   tightfit validate SCENE.json PATH.json [--tol T]
//
// Exit status: 0 solved / valid, 1 any other planning outcome / invalid path, 2 bad input (flags,
// scene or path file; nothing is written and an existing output file is left untouched),
// 3 internal error.  Errors are one line on stderr: "tightfit: error: ..." or
// "tightfit: internal error: ...".  SIGINT/SIGTERM stop the search; the path file (status "limit"
// or whatever the planner reports) is still written.
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/render.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

#ifndef TIGHTFIT_VERSION
#define TIGHTFIT_VERSION "0.1.0"
#endif

namespace {

using nlohmann::json;
using namespace tightfit;

constexpr int exit_solved = 0;
constexpr int exit_not_solved = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_internal = 3;

/// Bad input detected by the front end itself (flags, output locations).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::atomic<Termination*> g_termination{nullptr};

extern "C" void on_signal(int) {
  if (Termination* t = g_termination.load()) t->request_stop();
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal ends the process the default way
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

/// The path file: keys in contract order, each pose on its own line.  Numbers as nlohmann dumps
/// them (shortest representation that reads back bit-exactly).
std::string format_path_file(const json& j) {
  auto indent = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      out += c;
      if (c == '\n') out += "  ";
    }
    return out;
  };
  std::vector<std::string> keys = {"status", "reason", "path", "stats"};
  for (const auto& item : j.items())
    if (item.key() != "status" && item.key() != "reason" && item.key() != "path" && item.key() != "stats")
      keys.push_back(item.key());
  std::string out = "{";
  bool first = true;
  for (const std::string& k : keys) {
    if (!j.contains(k)) continue;
    out += first ? "\n  " : ",\n  ";
    first = false;
    out += json(k).dump() + ": ";
    const json& v = j.at(k);
    if (k == "path" && v.is_array() && !v.empty()) {
      out += "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ",\n    " : "\n    ") + v[i].dump();
      out += "\n  ]";
    } else {
      out += indent(v.dump(2));
    }
  }
  out += "\n}\n";
  return out;
}

/// Refuses, before any work is done, an output location that cannot be written.
void check_output_location(const std::string& file, const char* what) {
  namespace fs = std::filesystem;
  const fs::path p(file);
  if (p.filename().empty()) throw UsageError(std::string(what) + " " + file + ": not a file name");
  std::error_code ec;
  if (fs::is_directory(p, ec)) throw UsageError(std::string(what) + " " + file + ": is a directory");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw UsageError(std::string(what) + " " + file + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw UsageError(std::string(what) + " " + file + ": cannot write to folder " + dir.string() + ": " +
                     std::strerror(errno));
}

void require_finite(double v, const char* flag, double lo, const char* range) {
  if (!std::isfinite(v) || v < lo)
    throw UsageError(std::string(flag) + ": " + std::to_string(v) + " is not " + range);
}

struct PlanArgs {
  std::string scene_file, output, svg;
  bool svg_cover = false, no_certify = false;
  double time_limit = 0.0, alpha_max = 0.0, heuristic_weight = 1.0;
  long max_nodes = 0;
  int robot_points = 0;
  CLI::Option *o_time = nullptr, *o_nodes = nullptr, *o_points = nullptr, *o_alpha = nullptr,
              *o_weight = nullptr;
};

struct ValidateArgs {
  std::string scene_file, path_file;
  double tol = 0.0;
};

int run_plan(const PlanArgs& a) {
  // Flags first (cheap), then the output locations, then the scene: bad input writes nothing.
  if (*a.o_time) require_finite(a.time_limit, "--time-limit", -INFINITY, "a finite number of seconds");
  if (*a.o_nodes && a.max_nodes < 1) throw UsageError("--max-nodes: must be at least 1");
  if (*a.o_points && a.robot_points < 0) throw UsageError("--robot-points: must be at least 0");
  if (*a.o_alpha) require_finite(a.alpha_max, "--alpha-max", 0.0, "a finite angle >= 0");
  if (*a.o_weight) {
    require_finite(a.heuristic_weight, "--heuristic-weight", 0.0, "a finite weight > 0");
    if (!(a.heuristic_weight > 0.0)) throw UsageError("--heuristic-weight: must be > 0");
  }
  check_output_location(a.output, "-o");
  if (!a.svg.empty()) check_output_location(a.svg, "--svg");

  const Scene scene = load_scene(a.scene_file);
  PlannerOptions opts = options_from_scene(scene, PlannerOptions{});
  if (*a.o_time) opts.time_limit_s = a.time_limit;
  if (*a.o_nodes) opts.max_nodes = a.max_nodes;
  if (*a.o_points) opts.robot_points = a.robot_points;
  if (*a.o_alpha) opts.alpha_max = a.alpha_max;
  if (*a.o_weight) opts.heuristic_weight = a.heuristic_weight;
  if (a.no_certify) opts.certify = false;

  CellPlanner planner(scene, opts);  // throws SceneError for bad options
  Termination term(opts.time_limit_s);
  g_termination.store(&term);
  install_signal_handlers();
  PlanResult result = planner.solve(term);
  g_termination.store(nullptr);

  write_file_atomically(a.output, format_path_file(path_to_json(result)));
  if (!a.svg.empty()) {
    if (a.svg_cover && planner.cover() == nullptr) planner.setup();
    RenderOptions ro;
    ro.show_cover = a.svg_cover;
    std::string name = scene.name;
    if (name.empty()) name = std::filesystem::path(a.scene_file).stem().string();
    ro.title = name + ": " + to_string(result.status);
    write_file_atomically(a.svg, render_svg(scene, a.svg_cover ? planner.cover() : nullptr, result.path, ro));
  }

  const PlanStats& s = result.stats;
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "tightfit: %s  opened %ld  closed %ld  steps %ld  cells %ld  lps %ld  time %.3f s",
                to_string(result.status), s.opened_nodes, s.closed_nodes, s.steps, s.cells, s.lps, s.time_s);
  std::string line = summary;
  if (result.status != PlanStatus::solved && !result.reason.empty()) line += "  (" + one_line(result.reason) + ")";
  std::cerr << line << '\n';
  return result.status == PlanStatus::solved ? exit_solved : exit_not_solved;
}

int run_validate(const ValidateArgs& a) {
  if (!std::isfinite(a.tol) || a.tol < 0) throw UsageError("--tol: must be a finite number >= 0");
  const Scene scene = load_scene(a.scene_file);
  const std::vector<Pose> path = load_path(a.path_file);
  Validation v;
  if (path.empty()) {
    v.valid = false;
    v.reason = "empty path";
  } else {
    ValidationOptions vo;
    vo.tolerance = a.tol;
    v = validate_path(scene, path, vo);
  }
  std::cout << v.to_json().dump() << '\n' << std::flush;
  return v.valid ? exit_solved : exit_not_solved;
}

int run(int argc, char** argv) {
  CLI::App app{"tightfit: motion planning for a polygonal robot in tight spaces", "tightfit"};
  app.set_version_flag("--version", std::string("tightfit ") + TIGHTFIT_VERSION);
  app.require_subcommand(1);

  PlanArgs pa;
  CLI::App* plan = app.add_subcommand("plan", "Plan a path for the scene's robot from start to goal");
  plan->add_option("scene", pa.scene_file, "Scene file (JSON)")->required();
  plan->add_option("-o,--output", pa.output, "Path file to write (JSON; written whatever the outcome)")->required();
  plan->add_option("--svg", pa.svg, "Also write a picture of the scene and the path");
  plan->add_flag("--svg-cover", pa.svg_cover, "Draw the free-space cover in the picture");
  pa.o_time = plan->add_option("--time-limit", pa.time_limit, "Wall-clock limit in seconds (<= 0: none)");
  pa.o_nodes = plan->add_option("--max-nodes", pa.max_nodes, "Limit on opened search nodes");
  pa.o_points = plan->add_option("--robot-points", pa.robot_points, "Robot points (0: the robot's vertices)");
  pa.o_alpha = plan->add_option("--alpha-max", pa.alpha_max, "Largest rotation of one step, radians (0: automatic)");
  pa.o_weight = plan->add_option("--heuristic-weight", pa.heuristic_weight, "Heuristic weight w in f = g + w h");
  plan->add_flag("--no-certify", pa.no_certify, "Do not certify the path with the validator");

  ValidateArgs va;
  CLI::App* validate = app.add_subcommand("validate", "Check a path file against a scene (certified)");
  validate->add_option("scene", va.scene_file, "Scene file (JSON)")->required();
  validate->add_option("path", va.path_file, "Path file (JSON)")->required();
  validate->add_option("--tol", va.tol, "Allowed penetration (0: 1e-9 * robot diameter)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "tightfit: error: " << one_line(e.what()) << " (see tightfit --help)\n";
    return exit_bad_input;
  }
  if (plan->parsed()) return run_plan(pa);
  return run_validate(va);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const SceneError& e) {
    std::cerr << "tightfit: error: " << one_line(e.what()) << '\n';
    return exit_bad_input;
  } catch (const UsageError& e) {
    std::cerr << "tightfit: error: " << one_line(e.what()) << '\n';
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "tightfit: internal error: " << one_line(e.what()) << '\n';
    return exit_internal;
  } catch (...) {
    std::cerr << "tightfit: internal error: unknown exception\n";
    return exit_internal;
  }
}
