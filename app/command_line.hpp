// The CLI's argument handling, apart from running the commands: the flags of each subcommand (CLI11)
// and the checks made on the files named before any work is done.  main.cpp runs what this parses;
// fuzz/fuzz_cli.cpp feeds it arbitrary argument vectors.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tightfit/termination.hpp"

namespace tightfit::cli {

/// Bad input detected by the front end itself (flags, output locations): exit 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PlanArgs {
  std::string scene_file, output, svg, reproducer;
  std::string format = "json";  ///< the path file's format: "json" (the contract) or "ompl"
  bool svg_cover = false, no_certify = false;
  bool raw_path = false;  ///< --raw-path: keep the search's cell steps (PlannerOptions::shorten off)
  double time_limit = 0.0, alpha_max = 0.0, heuristic_weight = 1.0, max_memory_mb = 0.0;
  long max_nodes = 0;
  int robot_points = 0;
  CLI::Option *o_time = nullptr, *o_nodes = nullptr, *o_points = nullptr, *o_alpha = nullptr,
              *o_weight = nullptr, *o_memory = nullptr;
  // Queries (docs/library.md): --start / --goal replace the scene's queries by one; `output` and
  // `svg` may hold the pattern {i}, the query's index.
  std::string start, goal;
  // Pictures, the motion player and what is printed (docs/pictures.md).
  std::string png, html, layers;
  int copies = 0;
  bool quiet = false, json = false;
  CLI::Option* o_copies = nullptr;
};

/// The pattern {i} of -o and --svg: one file per query.
inline constexpr const char* kQueryPattern = "{i}";
/// `pattern` with every {i} replaced by `index`.  O(pattern length).
std::string expand_query_pattern(const std::string& pattern, std::size_t index);
/// Whether `file` holds the pattern {i}.
bool has_query_pattern(const std::string& file);

struct ValidateArgs {
  std::string scene_file, path_file;
  double tol = 0.0;
};

struct ImportArgs {
  std::string cfg, output;
  /// The mesh files the config names (omplapp_input_files), filled by the caller after parsing and
  /// before check_command_outputs, which refuses an output naming one of them.
  std::vector<std::string> meshes;
};

/// `tightfit batch LIST -o RESULTS.jsonl` (app/batch.hpp runs it).
struct BatchArgs {
  std::string list, output, paths_dir;
  int jobs = 1;
  double time_limit = 0.0;
  long max_nodes = 0;
  CLI::Option *o_time = nullptr, *o_nodes = nullptr;
};

/// The parser and the variables it fills.  CLI11 keeps references to the variables and pointers to
/// its options, so a CommandLine stays where make_command_line() put it.
struct CommandLine {
  CLI::App app{"tightfit: motion planning for a polygonal robot in tight spaces", "tightfit"};
  PlanArgs plan_args;
  ValidateArgs validate_args;
  ImportArgs import_args;
  BatchArgs batch_args;
  CLI::App* batch = nullptr;
  CLI::App* plan = nullptr;
  CLI::App* validate = nullptr;
  CLI::App* omplapp = nullptr;
};

/// The parser of tightfit's subcommands and flags, not yet run: call `app.parse(argc, argv)`, which
/// throws CLI::ParseError for a bad command line and for --help and --version.
std::unique_ptr<CommandLine> make_command_line(const std::string& version);

/// Refuses, before any work is done, outputs that cannot be written or that would destroy something:
///  * UsageError (exit 2): an output that is not a file name, a folder, in a folder that does not
///    exist, a symlink whose target is missing; an output that names an input (by name, or as the
///    same file: st_dev and st_ino, after symlinks; "-" as input is standard input's file); two
///    outputs that name one file (a character device such as /dev/null may take several);
///  * tightfit::OutputError (exit 4): an output in a folder that cannot be written to, or whose
///    name is longer than the folder's file system allows.
/// `outputs` are (flag, file) pairs; `inputs` are (what, file) pairs.  Only stats files and folders.
void check_outputs(const std::vector<std::pair<std::string, std::string>>& inputs,
                   const std::vector<std::pair<std::string, std::string>>& outputs);

/// check_outputs for the subcommand `cl` parsed.
void check_command_outputs(const CommandLine& cl);

/// While it lives, SIGINT and SIGTERM request a stop of `termination` (which must outlive it); the
/// handler is reset by the first signal, so a second one ends the process the default way.  One per
/// process at a time: `plan` and `batch` each hold one for their run.
class StopOnSignals {
 public:
  explicit StopOnSignals(const Termination& termination);
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;
};

}  // namespace tightfit::cli
