// The CLI's argument handling (see command_line.hpp).
#include "command_line.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

#include "tightfit/output.hpp"

namespace tightfit::cli {

namespace {

namespace fs = std::filesystem;

std::atomic<const Termination*> g_stop_on_signal{nullptr};

extern "C" void on_stop_signal(int) {
  if (const Termination* t = g_stop_on_signal.load()) t->request_stop();
}

/// A file as the checks compare it: its normalized name and, when it exists, its identity.
struct FileId {
  std::string name;
  bool exists = false;
  struct stat st {};
};

std::string normal_name(const std::string& file) {
  std::error_code ec;
  fs::path p = fs::absolute(file, ec);
  if (ec) return file;
  const fs::path c = fs::weakly_canonical(p, ec);  // follows symlinks where the path exists
  return (ec ? p.lexically_normal() : c).string();
}

/// An output: "-" and /dev/stdout are descriptor 1, and so on (inherited_descriptor).
FileId output_id(const std::string& file) {
  FileId id;
  if (const int fd = inherited_descriptor(file); fd >= 0) {
    id.name = "descriptor " + std::to_string(fd);
    id.exists = ::fstat(fd, &id.st) == 0;
  } else {
    id.name = normal_name(file);
    id.exists = ::stat(file.c_str(), &id.st) == 0;
  }
  return id;
}

/// An input: "-" is standard input.
FileId input_id(const std::string& file) {
  if (file == "-") {
    FileId id;
    id.name = "descriptor 0";
    id.exists = ::fstat(0, &id.st) == 0;
    return id;
  }
  FileId id = output_id(file);
  if (file == "/dev/stdin") id.name = "descriptor 0";
  return id;
}

/// Whether writing `a` could destroy `b` or mix with it.  A character device (a terminal, /dev/null)
/// keeps nothing, so it may be named twice.
bool same_file(const FileId& a, const FileId& b) {
  const bool same_inode = a.exists && b.exists && a.st.st_dev == b.st.st_dev && a.st.st_ino == b.st.st_ino;
  if (!(same_inode || a.name == b.name)) return false;
  return !((a.exists && S_ISCHR(a.st.st_mode)) || (b.exists && S_ISCHR(b.st.st_mode)));
}

/// The checks on one output's location (check_outputs).
void check_location(const std::string& flag, const std::string& file) {
  if (inherited_descriptor(file) >= 0) return;  // a stream the process holds
  const std::string what = flag + " " + file;
  if (fs::path(file).filename().empty()) throw UsageError(what + ": not a file name");
  std::string target;
  try {
    target = resolve_output(file);
  } catch (const OutputError&) {
    throw UsageError(what + ": a symlink whose target does not exist (a symlink is written through, not replaced)");
  }
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw UsageError(what + ": is a directory");
    if (!S_ISREG(st.st_mode)) return;  // a device or a FIFO: streamed to
  }
  const fs::path p(target);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw UsageError(what + ": folder " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw OutputError("cannot write " + file + ": folder " + dir.string() + ": " + std::strerror(errno));
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (name_max > 0 && p.filename().string().size() > static_cast<std::size_t>(name_max))
    throw OutputError("cannot write " + file + ": " + std::strerror(ENAMETOOLONG) + " (" +
                      std::to_string(p.filename().string().size()) + " bytes; the folder's file system allows " +
                      std::to_string(name_max) + ")");
}

}  // namespace

void check_outputs(const std::vector<std::pair<std::string, std::string>>& inputs,
                   const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (const auto& [flag, file] : outputs) check_location(flag, file);
  std::vector<FileId> in, out;
  for (const auto& f : inputs) in.push_back(input_id(f.second));
  for (const auto& f : outputs) out.push_back(output_id(f.second));
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string what = outputs[i].first + " " + outputs[i].second;
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (same_file(out[i], in[k]))
        throw UsageError(what + ": is the " + inputs[k].first + " " + inputs[k].second +
                         " (refused: writing it would destroy the input)");
    for (std::size_t k = 0; k < i; ++k)
      if (same_file(out[i], out[k]))
        throw UsageError(what + ": is the same file as " + outputs[k].first + " " + outputs[k].second +
                         " (refused: one output would replace the other)");
  }
}

std::string expand_query_pattern(const std::string& pattern, std::size_t index) {
  std::string out;
  const std::string key = kQueryPattern, number = std::to_string(index);
  for (std::size_t at = 0;;) {
    const std::size_t next = pattern.find(key, at);
    if (next == std::string::npos) return out + pattern.substr(at);
    out += pattern.substr(at, next - at) + number;
    at = next + key.size();
  }
}

bool has_query_pattern(const std::string& file) { return file.find(kQueryPattern) != std::string::npos; }

void check_command_outputs(const CommandLine& cl) {
  if (cl.plan->parsed()) {
    const PlanArgs& a = cl.plan_args;
    // A pattern is checked as the first query's file here, and every query's once the scene is read.
    std::vector<std::pair<std::string, std::string>> outputs = {{"-o", expand_query_pattern(a.output, 0)}};
    if (!a.svg.empty()) outputs.emplace_back("--svg", expand_query_pattern(a.svg, 0));
    if (!a.reproducer.empty()) outputs.emplace_back("--reproducer", a.reproducer);
    if (!a.png.empty()) outputs.emplace_back("--png", expand_query_pattern(a.png, 0));
    if (!a.html.empty()) outputs.emplace_back("--html", expand_query_pattern(a.html, 0));
    check_outputs({{"scene", a.scene_file}}, outputs);
  } else if (cl.omplapp->parsed()) {
    std::vector<std::pair<std::string, std::string>> inputs = {{"config", cl.import_args.cfg}};
    for (const std::string& m : cl.import_args.meshes) inputs.emplace_back("mesh", m);
    check_outputs(inputs, {{"-o", cl.import_args.output}});
  } else if (cl.batch->parsed()) {
    check_outputs({{"list", cl.batch_args.list}}, {{"-o", cl.batch_args.output}});
  }
}

std::unique_ptr<CommandLine> make_command_line(const std::string& version) {
  auto cl = std::make_unique<CommandLine>();
  CLI::App& app = cl->app;
  app.set_version_flag("--version", "tightfit " + version);
  app.require_subcommand(1);

  PlanArgs& pa = cl->plan_args;
  CLI::App* plan = app.add_subcommand("plan", "Plan a path for the scene's robot from start to goal");
  plan->add_option("scene", pa.scene_file, "Scene file (JSON; - reads standard input)")->required();
  plan->add_option("-o,--output", pa.output,
                   "Path file to write (JSON; written whatever the outcome; - writes standard output); with several queries a pattern, {i} the query's index")->required();
  plan->add_option("--svg", pa.svg, "Also write a picture of the scene and the path");
  plan->add_flag("--svg-cover", pa.svg_cover, "Draw the free-space cover's regions in the picture (with --svg)");
  pa.o_time = plan->add_option("--time-limit", pa.time_limit, "Wall-clock limit in seconds (<= 0: none)");
  pa.o_nodes = plan->add_option("--max-nodes", pa.max_nodes, "Limit on opened search nodes");
  pa.o_memory = plan->add_option("--max-memory-mb", pa.max_memory_mb,
                                 "Limit on the search's memory in MiB (default 4096; see docs/limits.md)");
  pa.o_points = plan->add_option("--robot-points", pa.robot_points, "Robot points (0: the robot's vertices)");
  pa.o_alpha = plan->add_option("--alpha-max", pa.alpha_max, "Largest rotation of one cell, radians, at most 0.5 (0: the default, 0.2)");
  pa.o_weight = plan->add_option("--heuristic-weight", pa.heuristic_weight, "Heuristic weight w >= 1 in f = g + w h (default 4)");
  plan->add_flag("--no-certify", pa.no_certify, "Do not certify the path with the validator (faster; a solved path is then unchecked, and its reason says so)");
  plan->add_flag("--raw-path", pa.raw_path,
                 "Write the search's raw cell steps: do not shorten and smooth the path (see docs/paths.md)");
  plan->add_option("--reproducer", pa.reproducer,
                   "On an internal error (exit 3), write a scene file that replays it (JSON)");
  plan->add_option("--format", pa.format,
                   "Path file format: json (the default, with status and stats) or ompl (one state \"x y theta\" a line, "
                   "17 significant digits, as OMPL's PathGeometric::printAsMatrix; empty unless solved)")
      ->check(CLI::IsMember({"json", "ompl"}));
  // Queries: one environment, one path file per query (-o out_{i}.json).
  plan->add_option("--start", pa.start,
                   "Start pose x,y,theta (replaces the scene's start, and its \"queries\" by one query)");
  plan->add_option("--goal", pa.goal,
                   "Goal pose x,y,theta (replaces the scene's goal, and its \"queries\" by one query)");
  // Pictures, the motion player and what is printed (docs/pictures.md).
  plan->add_option("--png", pa.png, "Also write the picture as a PNG (the SVG rasterized by librsvg)");
  plan->add_option("--html", pa.html, "Also write a motion player: one self-contained HTML file (no network)");
  plan->add_option("--layers", pa.layers,
                   "Optional layers of the pictures and the player, comma-separated: cover, swept, contacts (default none; --svg-cover adds cover)");
  pa.o_copies = plan->add_option("--copies", pa.copies, "Robot copies drawn along the path (default: about one per robot diameter of motion, at most 60)");
  plan->add_flag("--quiet", pa.quiet, "Print no progress line and no summary line (errors are still printed)");
  plan->add_flag("--json", pa.json, "Print the summary as one JSON object on standard output");
  cl->plan = plan;

  ValidateArgs& va = cl->validate_args;
  CLI::App* validate = app.add_subcommand("validate", "Check a path file against a scene (certified)");
  validate->add_option("scene", va.scene_file, "Scene file (JSON; - reads standard input)")->required();
  validate->add_option("path", va.path_file, "Path file: JSON, or an OMPL path (one state \"x y theta\" a line), told apart by content; - reads standard input")->required();
  validate->add_option("--tol", va.tol, "Allowed penetration (0, the default: none, decided exactly at every checked pose; the motion between them to 1e-9 * robot diameter)");
  cl->validate = validate;

  ImportArgs& ia = cl->import_args;
  CLI::App* import = app.add_subcommand("import", "Convert another tool's problem into a tightfit scene file");
  import->require_subcommand(1);
  CLI::App* omplapp = import->add_subcommand(
      "omplapp", "An OMPL.app planar problem: its .cfg and the meshes it names (read with assimp), mapped as OMPL.app maps them");
  omplapp->add_option("cfg", ia.cfg, "OMPL.app problem config (.cfg)")->required();
  omplapp->add_option("-o,--output", ia.output, "Scene file to write (JSON)")->required();
  cl->omplapp = omplapp;

  BatchArgs& ba = cl->batch_args;
  CLI::App* batch = app.add_subcommand(
      "batch", "Plan every scene of a list, one JSON line of results per scene; resumes an interrupted run");
  batch->add_option("list", ba.list, "One scene file per line, or one scene JSON object per line (JSONL)")->required();
  batch->add_option("-o,--output", ba.output,
                    "Results file (JSON lines), appended to; the scenes it already has are not planned again")->required();
  batch->add_option("--paths-dir", ba.paths_dir, "Folder of the path files (default: paths/ beside the results file)");
  batch->add_option("--jobs", ba.jobs, "Scenes planned at once, one thread each")->check(CLI::Range(1, 256));
  ba.o_time = batch->add_option("--time-limit", ba.time_limit, "Wall-clock limit per scene in seconds (<= 0: none; default: the scene's, else 60)");
  ba.o_nodes = batch->add_option("--max-nodes", ba.max_nodes, "Limit on opened search nodes per scene");
  cl->batch = batch;
  return cl;
}

StopOnSignals::StopOnSignals(const Termination& termination) {
  g_stop_on_signal.store(&termination);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal ends the process the default way
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

StopOnSignals::~StopOnSignals() { g_stop_on_signal.store(nullptr); }

}  // namespace tightfit::cli
