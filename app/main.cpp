// tightfit: the command-line front end.
//
//   tightfit plan SCENE.json -o PATH.json [--svg PICTURE.svg] [--svg-cover] [--time-limit SECONDS]
//                 [--max-nodes N] [--max-memory-mb MIB] [--robot-points N] [--alpha-max RAD]
//                 [--heuristic-weight W] [--no-certify] [--raw-path] [--reproducer FILE]
//                 [--png PICTURE.png] [--html PLAYER.html] [--layers cover,swept,contacts] [--copies N]
//                 [--quiet] [--json] [--format json|ompl] [--start X,Y,THETA] [--goal X,Y,THETA]
//                 (-o OUT_{i}.json for a scene's "queries")
//   tightfit validate SCENE.json PATH [--tol T]      (PATH: a JSON path file or an OMPL path; either
//                                                     file may be -, standard input, but not both)
//   tightfit import omplapp PROBLEM.cfg -o SCENE.json
//   tightfit batch LIST -o RESULTS.jsonl [--jobs N] [--paths-dir DIR] [--time-limit S] [--max-nodes N]
//     (batch.hpp: its own exit statuses, 0 when every scene has its results line)
//
// Exit status: 0 solved / valid, 1 any other planning outcome / invalid path, 2 bad input (flags,
// scene or path file, an output that names an input or another output; nothing is written and an
// existing output file is left untouched), 3 internal error, 4 an output could not be written or
// memory ran out outside the search (`import`: 0 written, 2 bad input, 3 internal error, 4 the same).
// Errors are one line on stderr: "tightfit: error: ..." or "tightfit: internal error: ...".  Outputs
// follow output.hpp: "-" is standard output, a device or FIFO is streamed to, a symlink is written
// through, a regular file is replaced atomically.  `plan -` reads the scene from standard input, and
// so does `validate - PATH`; `validate SCENE -` reads the path from it.
// SIGINT/SIGTERM stop whatever stage runs (loading included); the path file (status "limit" or
// whatever the planner reports) is still written, exit 1.  --time-limit counts from the start of
// `plan`, so it includes loading the scene, and so does stats.time_s.  On an internal error,
// --reproducer FILE gets a scene file that
// replays it (docs/limits.md).  TIGHTFIT_INJECT_FAULT=certify in the environment makes the planner
// report a certification failure (for the tests of that path only).
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <tuple>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "batch.hpp"
#include "command_line.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/environment.hpp"
#include "tightfit/import_omplapp.hpp"
#include "tightfit/output.hpp"
#include "tightfit/path.hpp"
#include "tightfit/raster.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/render.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"
#include "tightfit/validate.hpp"
#include "tightfit/version.hpp"


namespace {

using nlohmann::json;
using namespace tightfit;

constexpr int exit_solved = 0;
constexpr int exit_not_solved = 1;
constexpr int exit_bad_input = 2;
constexpr int exit_internal = 3;
constexpr int exit_output = 4;

using cli::ImportArgs;
using cli::PlanArgs;
using cli::UsageError;
using cli::ValidateArgs;

/// What the command is doing, for the out-of-memory line (a literal: printing it allocates nothing).
const char* g_stage = "starting";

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

void require_finite(double v, const char* flag, double lo, const char* range) {
  if (!std::isfinite(v) || v < lo)
    throw UsageError(std::string(flag) + ": " + std::to_string(v) + " is not " + range);
}

/// The reproducer file: the scene as the planner saw it, its effective settings under "tightfit"
/// (so that `tightfit plan FILE -o out.json` replays the failure), and under "reproducer" what failed.
/// Scene numbers read back bit-exactly.
std::string reproducer_text(const Scene& scene, const PlannerOptions& o, const std::exception& e,
                            const std::vector<std::string>& command) {
  const auto* ie = dynamic_cast<const InternalError*>(&e);
  json j = ie != nullptr && ie->scene_json().is_object() ? ie->scene_json() : scene_to_json(scene);
  j["tightfit"] = {{"robot_points", o.robot_points},      {"alpha_max", o.alpha_max},
                   {"step", o.step},                      {"heuristic_weight", o.heuristic_weight},
                   {"time_limit_s", std::max(o.time_limit_s, 0.0)}, {"max_nodes", o.max_nodes},
                   {"max_memory_mb", o.max_memory_mb}};
  json r = ie != nullptr ? ie->reproducer() : json{{"error", e.what()}, {"poses", json::array()}, {"detail", json::object()}};
  r.erase("scene");  // it is the file itself
  r["certify"] = o.certify;
  r["command"] = command;
  r["version"] = TIGHTFIT_VERSION;
  j["reproducer"] = std::move(r);
  std::string out = "{";  // one key a line, each value compact: diffable, and short for big scenes
  for (const auto& item : j.items()) out += (out.size() > 1 ? ",\n  " : "\n  ") + json(item.key()).dump() + ": " + item.value().dump();
  return out + "\n}\n";
}

/// A scene file: the contract's keys in the contract's order, then any others; one key a line and one
/// obstacle a line (an imported world has thousands of vertices: this keeps it readable and diffable);
/// numbers in their shortest round-trip form.
std::string format_scene_file(const json& j) {
  std::vector<std::string> keys = {"name", "robot", "obstacles", "boundary", "start", "goal", "tightfit"};
  for (const auto& item : j.items())
    if (std::find(keys.begin(), keys.end(), item.key()) == keys.end()) keys.push_back(item.key());
  std::string out = "{";
  for (const std::string& k : keys) {
    if (!j.contains(k)) continue;
    const json& v = j.at(k);
    out += (out.size() > 1 ? ",\n  " : "\n  ") + json(k).dump() + ": ";
    if (k == "obstacles" && v.is_array() && !v.empty()) {
      out += "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ",\n    " : "\n    ") + v[i].dump();
      out += "\n  ]";
    } else {
      out += v.dump();
    }
  }
  return out + "\n}\n";
}

int run_import_omplapp(const ImportArgs& a) {
  const auto started = std::chrono::steady_clock::now();
  g_stage = "importing the problem";
  const OmplappProblem problem = import_omplapp_problem(a.cfg);
  g_stage = "writing the scene file";
  write_output(a.output, format_scene_file(problem.to_json()));
  std::size_t vertices = 0;
  for (const Polygon& o : problem.scene.obstacles) vertices += o.size();
  std::fprintf(stderr, "tightfit: imported %s: robot %zu vertices (%zu triangles), %zu obstacles (%zu vertices, "
               "%zu triangles), time %.3f s\n",
               problem.scene.name.c_str(), problem.scene.robot.size(), problem.robot_triangles,
               problem.scene.obstacles.size(), vertices, problem.world_triangles,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return exit_solved;
}

/// Standard input, whole, within the scene file's size limit.  Throws Stopped once `termination`
/// expired (a signal interrupts a blocked read).
std::string read_standard_input(const std::string& name, const Termination& termination) {
  std::string text;
  char buf[1 << 16];
  for (;;) {
    if (termination.expired()) throw Stopped();
    const ssize_t n = ::read(0, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw SceneError(name + ": cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > SceneLimits::max_file_bytes)
      throw SceneError(name + ": more than " + std::to_string(SceneLimits::max_file_bytes) +
                       " bytes exceed the size limit");
  }
  if (text.empty()) throw SceneError(name + ": empty file");
  return text;
}

/// The scene named on the command line ("-": standard input), loaded under `termination` (Stopped
/// once it expired); every error names the file (docs/bad_input.md).
Scene load_scene_argument(const std::string& file, const Termination& termination) {
  g_stage = "loading the scene";
  if (file != "-") return load_scene(file, termination);
  const std::string name = "standard input";
  const std::string text = read_standard_input(name, termination);
  try {
    return parse_scene_text(text, termination);
  } catch (const SceneError& e) {
    throw SceneError(name + ": " + e.what());
  }
}

/// The path named on the command line ("-": standard input); every error names the file.
PathFile load_path_argument(const std::string& file) {
  if (file != "-") return load_path_file(file);
  const std::string name = "standard input";
  const std::string text = read_standard_input(name, Termination());
  try {
    return parse_path_file_text(text);
  } catch (const SceneError& e) {
    throw SceneError(name + ": " + e.what());
  }
}

/// The planner settings under the scene's "tightfit" key, checked; errors name the file.
PlannerOptions scene_options(const std::string& file, const Scene& scene) {
  try {
    return options_from_scene(scene, PlannerOptions{});
  } catch (const SceneError& e) {
    throw SceneError((file == "-" ? std::string("standard input") : file) + ": " + e.what());
  }
}

/// A pose flag's value "x,y,theta": three finite numbers within the scene's limits, else UsageError
/// naming the flag.
Pose parse_pose_flag(const std::string& flag, const std::string& text) {
  const std::string what = flag + ": expected x,y,theta (three numbers separated by commas), got \"" + text + "\"";
  double v[3];
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? text.find(',', at) : text.size();
    if (end == std::string::npos) throw UsageError(what);
    const std::string part = text.substr(at, end - at);
    const char* first = part.c_str();
    char* last = nullptr;
    errno = 0;
    v[k] = std::strtod(first, &last);
    if (part.empty() || std::isspace(static_cast<unsigned char>(part[0])) || last != first + part.size() || errno == ERANGE ||
        !std::isfinite(v[k]))
      throw UsageError(what);
    at = end + 1;
  }
  if (text.find(',', text.rfind(',') + 1) != std::string::npos) throw UsageError(what);
  const char* const names[] = {"x", "y", "theta"};
  for (int k = 0; k < 3; ++k) {
    const double limit = k < 2 ? SceneLimits::max_abs_coordinate : SceneLimits::max_abs_theta;
    if (std::fabs(v[k]) > limit) {
      char line[128];
      std::snprintf(line, sizeof line, ": %s = %.17g exceeds the %s limit %g", names[k], v[k],
                    k < 2 ? "coordinate" : "theta", limit);
      throw UsageError(flag + line);
    }
  }
  return {v[0], v[1], v[2]};
}

/// The queries `plan` runs: --start / --goal (either may be left to the scene's) as the one query,
/// else the scene's (scene_queries).
std::vector<Query> plan_queries(const PlanArgs& a, const Scene& scene) {
  if (a.start.empty() && a.goal.empty()) return scene_queries(scene);
  Query q{scene.start, scene.goal};
  if (!a.start.empty()) q.start = parse_pose_flag("--start", a.start);
  if (!a.goal.empty()) q.goal = parse_pose_flag("--goal", a.goal);
  return {q};
}

/// Several queries need the pattern {i} in -o (and --svg): refused otherwise before anything is
/// planned.  Each query's file is then checked as check_command_outputs checks one.
void check_query_outputs(const PlanArgs& a, std::size_t queries) {
  if (queries > 1) {
    if (!cli::has_query_pattern(a.output))
      throw UsageError("-o " + a.output + ": the scene has " + std::to_string(queries) +
                       " queries: give a pattern with {i}, the query's index, e.g. -o out_{i}.json");
    for (const auto& [flag, file, ext] : {std::tuple<const char*, const std::string&, const char*>{"--svg", a.svg, "svg"},
                                           {"--png", a.png, "png"}, {"--html", a.html, "html"}})
      if (!file.empty() && !cli::has_query_pattern(file))
        throw UsageError(std::string(flag) + " " + file + ": the scene has " + std::to_string(queries) +
                         " queries: give a pattern with {i}, the query's index, e.g. " + flag + " out_{i}." + ext);
  }
  for (std::size_t i = 1; i < queries; ++i) {
    std::vector<std::pair<std::string, std::string>> outputs = {{"-o", cli::expand_query_pattern(a.output, i)}};
    if (!a.svg.empty()) outputs.emplace_back("--svg", cli::expand_query_pattern(a.svg, i));
    if (!a.png.empty()) outputs.emplace_back("--png", cli::expand_query_pattern(a.png, i));
    if (!a.html.empty()) outputs.emplace_back("--html", cli::expand_query_pattern(a.html, i));
    if (!a.reproducer.empty()) outputs.emplace_back("--reproducer", a.reproducer);
    cli::check_outputs({{"scene", a.scene_file}}, outputs);
  }
}

/// The scene with the query's start and goal (for the picture and the reproducer).
Scene query_scene(const Scene& scene, const Query& q) {
  Scene s = scene;
  s.start = q.start;
  s.goal = q.goal;
  s.queries.clear();
  return s;
}

/// The picture flags' values (their files are checked with the other outputs).
void check_picture_flags(const PlanArgs& a) {
  RenderOptions ro;
  if (const std::string e = set_layers(a.layers, ro); !e.empty()) throw UsageError("--layers: " + e);
  if (*a.o_copies && (a.copies < 0 || a.copies > 10000))
    throw UsageError("--copies: " + std::to_string(a.copies) + " is not in [0, 10000]");
  if (a.json)
    for (const auto& [flag, file] : {std::pair<const char*, const std::string&>{"-o", a.output}, {"--svg", a.svg},
                                     {"--png", a.png}, {"--html", a.html}})
      if (!file.empty() && inherited_descriptor(file) == 1)
        throw UsageError(std::string("--json: standard output already carries ") + flag + " " + file);
}

/// `--json`: the summary line of query `query` as one object -- the path file's status, reason and stats, the poses'
/// count, and the files written.
json summary_json(const PlanResult& result, const PlanArgs& a, std::size_t query) {
  json j = path_to_json(result);
  j["poses"] = j["path"].size();
  j.erase("path");
  j["path_file"] = cli::expand_query_pattern(a.output, query);
  json pictures = json::object();
  if (!a.svg.empty()) pictures["svg"] = cli::expand_query_pattern(a.svg, query);
  if (!a.png.empty()) pictures["png"] = cli::expand_query_pattern(a.png, query);
  if (!a.html.empty()) pictures["html"] = cli::expand_query_pattern(a.html, query);
  j["pictures"] = std::move(pictures);
  return j;
}

/// The progress line on a terminal: shown once a run has taken half a second, rewritten in place
/// (carriage return, erase to the end of the line), erased before the summary line.
class ProgressLine {
 public:
  explicit ProgressLine(std::chrono::steady_clock::time_point started) : started_(started) {}
  void show(const PlanProgress& p) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    if (elapsed < 0.5) return;
    char line[256];
    const std::string best = std::isfinite(p.best_remaining) ? detail_number(p.best_remaining) : std::string("-");
    std::snprintf(line, sizeof line, "\rtightfit: searching  closed %ld cells  opened %ld  best remaining %s  elapsed %.1f s\x1b[K",
                  p.closed_nodes, p.opened_nodes, best.c_str(), elapsed);
    std::fputs(line, stderr);
    std::fflush(stderr);
    shown_ = true;
  }
  void erase() {
    if (!shown_) return;
    std::fputs("\r\x1b[K", stderr);
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  static std::string detail_number(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return b;
  }
  std::chrono::steady_clock::time_point started_;
  bool shown_ = false;
};

int run_plan(const PlanArgs& a, const std::vector<std::string>& command) {
  // The time limit counts from here: loading a large scene takes a noticeable part of it.
  const auto started = std::chrono::steady_clock::now();
  // Flags first (cheap), then the output locations, then the scene: bad input writes nothing.
  if (*a.o_time) require_finite(a.time_limit, "--time-limit", -INFINITY, "a finite number of seconds");
  if (*a.o_nodes && a.max_nodes < 1) throw UsageError("--max-nodes: must be at least 1");
  if (*a.o_points && (a.robot_points < 0 || a.robot_points > PlannerOptions::max_robot_points))
    throw UsageError("--robot-points: " + std::to_string(a.robot_points) + " is not in [0, " +
                     std::to_string(PlannerOptions::max_robot_points) + "]");
  // The ranges are the planner's own (CellPlanner's constructor); checked here too so that the message
  // names the flag.
  if (*a.o_alpha) {
    require_finite(a.alpha_max, "--alpha-max", 0.0, "a finite angle in [0, 0.5] radians");
    if (const std::string e = alpha_max_range_error(a.alpha_max); !e.empty())
      throw UsageError("--alpha-max: " + e);
  }
  if (*a.o_weight) require_finite(a.heuristic_weight, "--heuristic-weight", 1.0, "a finite weight >= 1");
  if (*a.o_memory) {
    require_finite(a.max_memory_mb, "--max-memory-mb", 1.0, "a finite number of MiB >= 1");
    if (a.max_memory_mb > 1e9) throw UsageError("--max-memory-mb: must be at most 1e9");
  }
  if (!a.start.empty()) parse_pose_flag("--start", a.start);
  if (!a.goal.empty()) parse_pose_flag("--goal", a.goal);
  check_picture_flags(a);
  bool inject = false;
  if (const char* f = std::getenv("TIGHTFIT_INJECT_FAULT"); f != nullptr && *f != '\0') {
    if (std::string(f) != "certify")
      throw UsageError(std::string("TIGHTFIT_INJECT_FAULT: unknown fault \"") + f + "\" (known: certify)");
    inject = true;
  }
  // The output locations were checked with the command line (check_command_outputs).

  // One termination for every stage from here on: loading, the robot's decomposition, the cover, the
  // search, the certification and the picture's cover.  A limit set in the scene file (time_limit_s)
  // is composed in once the scene is read.
  const auto deadline_in = [&started](double seconds) {
    return Termination(started + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(std::min(seconds, 1e9))));
  };
  const Termination stop;  // raised by SIGINT / SIGTERM
  const cli::StopOnSignals on_signals(stop);
  // Until the scene's own time_limit_s is known, the flag's limit or the default one.
  const double load_limit = *a.o_time ? a.time_limit : PlannerOptions{}.time_limit_s;
  const Termination load_term = load_limit > 0.0 ? (stop || deadline_in(load_limit)) : stop;
  std::optional<Scene> loaded;
  try {
    loaded.emplace(load_scene_argument(a.scene_file, load_term));
  } catch (const Stopped&) {
    PlanResult result;
    result.status = PlanStatus::limit;
    result.reason = std::string(stop.stop_requested() ? "stopped on request" : "time limit reached") +
                    " while loading the scene";
    result.stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    g_stage = "writing the outputs";
    PendingOutput(cli::expand_query_pattern(a.output, 0), a.format == "ompl" ? format_ompl_path(result.path)
                                                                           : format_path_file(path_to_json(result)))
        .commit();
    if (a.json) write_output("-", summary_json(result, a, 0).dump() + "\n");
    if (!a.quiet) std::fprintf(stderr, "tightfit: limit  time %.3f s  (%s)\n", result.stats.time_s, result.reason.c_str());
    return exit_not_solved;
  }
  const Scene& scene = *loaded;
  PlannerOptions opts = scene_options(a.scene_file, scene);
  if (*a.o_time) opts.time_limit_s = a.time_limit;
  if (*a.o_nodes) opts.max_nodes = a.max_nodes;
  if (*a.o_points) opts.robot_points = a.robot_points;
  if (*a.o_alpha) opts.alpha_max = a.alpha_max;
  if (*a.o_weight) opts.heuristic_weight = a.heuristic_weight;
  if (*a.o_memory) opts.max_memory_mb = a.max_memory_mb;
  if (a.no_certify) opts.certify = false;
  if (a.raw_path) opts.shorten = false;
  ProgressLine progress_line(started);
  if (!a.quiet && ::isatty(2) == 1) opts.progress = [&progress_line](const PlanProgress& p) { progress_line.show(p); };

  const std::vector<Query> queries = plan_queries(a, scene);
  check_query_outputs(a, queries.size());

  const Environment env(scene, opts);  // throws SceneError for bad options
  // Each query has a limit of its own: the first counted from the start of `plan` (loading and the
  // environment's setup are part of it), each later one from its own start.
  const auto query_term = [&](std::size_t i) {
    if (opts.time_limit_s <= 0.0) return stop;
    return i == 0 ? (stop || deadline_in(opts.time_limit_s)) : (stop || Termination(opts.time_limit_s));
  };
  std::vector<std::string> path_texts, svg_texts, png_texts, html_texts, summaries;
  std::vector<json> json_summaries;
  int exit_code = exit_solved;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const Termination term = query_term(i);
    const auto query_started = std::chrono::steady_clock::now();
    PlanResult result;
    g_stage = "planning";
    try {
      inject_certification_failure.store(inject);
      result = env.plan(queries[i], term);
      progress_line.erase();
    } catch (const SceneError&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;  // plan() answers `limit` for its own; this one came from around it
    } catch (const std::exception& e) {
      // An internal error: the reproducer first (if asked for), then the one line, exit 3; no path file.
      const auto* ie = dynamic_cast<const InternalError*>(&e);
      std::string line = "tightfit: internal error: ";
      if (queries.size() > 1) line += "query " + std::to_string(i) + ": ";
      if (!a.reproducer.empty()) {
        try {
          write_output(a.reproducer, reproducer_text(query_scene(scene, queries[i]), opts, e, command));
          line += (ie != nullptr ? ie->summary() : std::string(e.what())) + " (reproducer written to " + a.reproducer + ")";
        } catch (const std::exception& w) {
          line += std::string(e.what()) + " (and the reproducer could not be written: " + w.what() + ")";
        }
      } else {
        line += e.what();
      }
      progress_line.erase();
      std::cerr << one_line(line) << '\n';
      return exit_internal;
    }
    // The time the user waited: from the start of `plan` for the first query (loading included),
    // from the query's own start for the others.
    result.stats.time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - (i == 0 ? started : query_started)).count();

    // The pictures, drawn under the same termination: after the limit, no cover and no dense layers.
    if (!a.svg.empty() || !a.png.empty() || !a.html.empty()) {
      g_stage = "drawing the picture";
      RenderOptions ro;
      set_layers(a.layers, ro);  // checked with the flags
      const bool want_cover = a.svg_cover || ro.show_cover;
      const bool cover = want_cover && (env.cover() != nullptr || env.setup(term));
      ro.show_cover = cover;
      ro.robot_copies = *a.o_copies ? a.copies : RenderOptions::auto_copies;
      ro.termination = term;
      std::string name = scene.name;
      if (name.empty()) name = a.scene_file == "-" ? "standard input" : std::filesystem::path(a.scene_file).stem().string();
      if (queries.size() > 1) name += " query " + std::to_string(i);
      ro.title = name + ": " + to_string(result.status);
      if (want_cover && !cover) ro.title += " (cover not drawn: " + std::string(stop.stop_requested() ? "stopped" : "time limit") + ")";
      const Scene drawn = query_scene(scene, queries[i]);
      std::string svg;
      if (!a.svg.empty() || !a.png.empty()) svg = render_svg(drawn, cover ? env.cover() : nullptr, result.path, ro);
      if (!a.png.empty()) {
        g_stage = "rasterizing the picture";
        png_texts.push_back(svg_to_png(svg));
      }
      if (!a.html.empty()) {
        g_stage = "writing the player";
        html_texts.push_back(render_html(drawn, env.cover(), result.path, ro));
      }
      if (!a.svg.empty()) svg_texts.push_back(std::move(svg));
    }
    path_texts.push_back(a.format == "ompl" ? format_ompl_path(result.path) : format_path_file(path_to_json(result)));

    const PlanStats& s = result.stats;
    char summary[512];
    std::snprintf(summary, sizeof summary, "tightfit: %s%s  opened %ld  closed %ld  steps %ld  cells %ld  lps %ld",
                  queries.size() > 1 ? ("query " + std::to_string(i) + ": ").c_str() : "", to_string(result.status),
                  s.opened_nodes, s.closed_nodes, s.steps, s.cells, s.lps);
    std::string line = summary;
    if (result.status == PlanStatus::solved) {
      std::snprintf(summary, sizeof summary, "  length %.4g (raw %.4g)  rotation %.3g rad (raw %.3g)  poses %ld (raw %ld)",
                    s.length, s.raw_length, s.rotation, s.raw_rotation, s.poses, s.raw_poses);
      line += summary;
    }
    std::snprintf(summary, sizeof summary, "  time %.3f s", s.time_s);
    line += summary;
    if (result.status != PlanStatus::solved && !result.reason.empty()) line += "  (" + one_line(result.reason) + ")";
    summaries.push_back(std::move(line));
    if (a.json) json_summaries.push_back(summary_json(result, a, i));
    if (result.status != PlanStatus::solved) exit_code = exit_not_solved;
  }
  // Every output complete before any is renamed into place: a failure leaves none (a stream written
  // before the failure stays written).
  g_stage = "writing the outputs";
  std::vector<PendingOutput> pending;
  pending.reserve(4 * path_texts.size());
  for (std::size_t i = 0; i < path_texts.size(); ++i) {
    pending.emplace_back(cli::expand_query_pattern(a.output, i), path_texts[i]);
    if (!a.svg.empty()) pending.emplace_back(cli::expand_query_pattern(a.svg, i), svg_texts[i]);
    if (!a.png.empty()) pending.emplace_back(cli::expand_query_pattern(a.png, i), png_texts[i]);
    if (!a.html.empty()) pending.emplace_back(cli::expand_query_pattern(a.html, i), html_texts[i]);
  }
  for (PendingOutput& p : pending) p.commit();
  // The summaries once the outputs are written: a failed write is the one line printed.  --json: one
  // object per query, one a line.
  for (const json& j : json_summaries) write_output("-", j.dump() + "\n");
  if (!a.quiet)
    for (const std::string& line : summaries) std::cerr << line << '\n';
  return exit_code;
}

int run_validate(const ValidateArgs& a) {
  if (!std::isfinite(a.tol) || a.tol < 0) throw UsageError("--tol: must be a finite number >= 0");
  // The scene's settings are checked as `plan` checks them: a scene plan refuses, validate refuses.
  if (a.scene_file == "-" && a.path_file == "-")
    throw UsageError("the scene and the path cannot both be read from standard input (-)");
  const Scene scene = load_scene_argument(a.scene_file, Termination());
  scene_options(a.scene_file, scene);  // bad settings are bad input here too
  g_stage = "loading the path";
  // A JSON path file or an OMPL path (printAsMatrix), told apart by the content; "-" is standard input.
  const PathFile file = load_path_argument(a.path_file);
  const std::vector<Pose>& path = file.poses;
  g_stage = "validating the path";
  Validation v;
  if (path.empty()) {
    v.valid = false;
    v.reason = "empty path";
  } else {
    ValidationOptions vo;
    vo.tolerance = a.tol;
    vo.endpoint_digits = file.digits;  // an OMPL path's ends: at the precision it was written with
    v = validate_path(scene, path, vo);
  }
  // The verdict is the command's output: a failure to write it (a full disk) is exit 4, not a silent 0.
  g_stage = "writing the verdict";
  json verdict = v.to_json();
  if (file.ompl) {
    verdict["format"] = "ompl";
    verdict["digits"] = file.digits;
  }
  write_output("-", verdict.dump() + "\n");
  return v.valid ? exit_solved : exit_not_solved;
}

int run(int argc, char** argv) {
  const std::unique_ptr<cli::CommandLine> cl = cli::make_command_line(TIGHTFIT_VERSION);
  try {
    cl->app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cl->app.exit(e);  // --help, --version
    std::cerr << "tightfit: error: " << one_line(e.what()) << " (see tightfit --help)\n";
    return exit_bad_input;
  }
  if (cl->omplapp->parsed()) {
    // The meshes the config names are inputs too.  A config that cannot be read leaves only itself:
    // the import then names what is wrong with it.
    try {
      const std::vector<std::filesystem::path> files = omplapp_input_files(cl->import_args.cfg);
      for (std::size_t i = 1; i < files.size(); ++i) cl->import_args.meshes.push_back(files[i].string());
    } catch (const SceneError&) {
    }
  }
  cli::check_command_outputs(*cl);  // before any work: nothing is read or written yet (but a config)
  if (cl->plan->parsed()) return run_plan(cl->plan_args, std::vector<std::string>(argv, argv + argc));
  if (cl->omplapp->parsed()) return run_import_omplapp(cl->import_args);
  if (cl->batch->parsed()) return cli::run_batch(cl->batch_args);
  return run_validate(cl->validate_args);
}

/// The out-of-memory line, printed without allocating.
int out_of_memory() {
  std::fputs("tightfit: error: out of memory (std::bad_alloc) while ", stderr);
  std::fputs(g_stage, stderr);
  std::fputs("\n", stderr);
  return exit_output;
}

}  // namespace

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // glibc gives the top of the heap back to the kernel whenever 128 kB are free there, until a large
  // block has been freed (then it raises that threshold itself).  Every cell builds and frees about
  // 100 kB of rows, so a single plan paid a page fault per page per cell: wrench took 0.20 s in a
  // fresh process against 0.10 s in a process that had planned before (page faults: 9,400; 4,600 once
  // LinearizedCell sized its rows once; 540 with this).
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
  // A write beyond the file size limit (ulimit -f) then fails with EFBIG, and the temporary file is
  // removed, instead of SIGXFSZ ending the process and leaving it; a closed pipe gives EPIPE.
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
  // The outer try: a handler below that runs out of memory itself (it builds its line) ends as one.
  try {
    try {
      return run(argc, argv);
    } catch (const std::bad_alloc&) {
      return out_of_memory();
    } catch (const OutputError& e) {
      std::cerr << "tightfit: error: " << one_line(e.what()) << '\n';
      return exit_output;
    } catch (const RasterError& e) {
      // librsvg could not be loaded (memory, a machine without it) or refused the picture: the PNG
      // cannot be written, and nothing is.
      std::cerr << "tightfit: error: cannot write the PNG: " << one_line(e.what()) << '\n';
      return exit_output;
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
  } catch (const std::bad_alloc&) {
    return out_of_memory();
  } catch (...) {
    std::fputs("tightfit: internal error: unknown exception\n", stderr);
    return exit_internal;
  }
}
