// `tightfit batch`: see batch.hpp for the contract.  The parts: reading the list, reading what an
// earlier run finished (and cutting a torn last line), planning the rest on N threads, and appending
// one complete, fsync'ed line per scene under a mutex.
#include "batch.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tightfit/output.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/termination.hpp"

namespace tightfit::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Entry {
  long line = 0;      ///< 1-based line number in LIST
  std::string text;   ///< the line, trimmed
  bool inline_scene = false;
  std::string scene;  ///< the results' "scene": the file as written, or "LIST:N"
};

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::vector<Entry> read_list(const std::string& list) {
  std::ifstream in(list, std::ios::binary);
  if (!in) throw UsageError(list + ": cannot read: " + std::strerror(errno));
  std::vector<Entry> entries;
  std::string raw;
  for (long n = 1; std::getline(in, raw); ++n) {
    Entry e;
    e.line = n;
    e.text = trimmed(raw);
    if (e.text.empty() || e.text[0] == '#') continue;
    e.inline_scene = e.text[0] == '{';
    e.scene = e.inline_scene ? list + ":" + std::to_string(n) : e.text;
    entries.push_back(std::move(e));
  }
  if (in.bad()) throw UsageError(list + ": cannot read: " + std::strerror(errno));
  return entries;
}

/// The entries an earlier run finished, by line number, from the complete lines of RESULTS; a torn
/// last line (no newline: the run was killed while appending it) is cut off so that the next line
/// starts clean.  A line that is not a result, before the last, is refused (the file is not ours).
std::map<long, std::string> read_finished(const std::string& results) {
  std::map<long, std::string> done;
  std::ifstream in(results, std::ios::binary);
  if (!in) return done;  // no results yet
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::size_t complete = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  std::istringstream lines(text.substr(0, complete));
  std::string l;
  for (long n = 1; std::getline(lines, l); ++n) {
    if (trimmed(l).empty()) continue;
    json j = json::parse(l, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("line") || !j["line"].is_number_integer() ||
        !j.contains("scene") || !j["scene"].is_string())
      throw UsageError(results + ":" + std::to_string(n) + ": not a result line of tightfit batch");
    done[j["line"].get<long>()] = j["scene"].get<std::string>();
  }
  // Only once the file is known to be ours: cut the torn line, so that the next line starts clean.
  if (complete < text.size() && ::truncate(results.c_str(), static_cast<off_t>(complete)) != 0)
    throw OutputError("cannot write " + results + ": cutting its torn last line: " + std::strerror(errno));
  return done;
}

/// A file-name-safe version of a scene name, at most 48 characters.
std::string file_stem(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (out.size() >= 48) break;
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                    c == '_' || c == '.';
    out += ok ? c : '_';
  }
  return out.empty() ? "scene" : out;
}

struct BatchSettings {
  std::string paths_dir;
  bool time_given = false, nodes_given = false;
  double time_limit = 0.0;
  long max_nodes = 0;
};

/// One entry planned: its results line (without the newline), or an empty string when `stop` ended it
/// (it is then left for the next run).
std::string run_entry(const Entry& e, const std::string& list, const BatchSettings& s, const Termination& stop) {
  const auto started = std::chrono::steady_clock::now();
  nlohmann::ordered_json line = {{"line", e.line}, {"scene", e.scene}};  // keys in the documented order
  try {
    Scene scene;
    try {
      scene = e.inline_scene ? parse_scene_text(e.text, stop) : load_scene(e.text, stop);
    } catch (const SceneError& err) {
      throw SceneError(e.inline_scene ? list + ":" + std::to_string(e.line) + ": " + err.what() : err.what());
    }
    line["name"] = scene.name;
    PlannerOptions o;
    try {
      o = options_from_scene(scene);
      if (s.time_given) o.time_limit_s = s.time_limit;
      if (s.nodes_given) o.max_nodes = s.max_nodes;
    } catch (const SceneError& err) {
      throw SceneError(e.scene + ": " + err.what());
    }
    CellPlanner planner(scene, o);
    const Termination term = o.time_limit_s > 0.0 ? (stop || Termination(o.time_limit_s)) : stop;
    PlanResult r = planner.solve(term);
    if (stop.stop_requested()) return "";
    r.stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const json path_json = path_to_json(r);
    const std::string stem = file_stem(scene.name.empty() ? fs::path(e.scene).stem().string() : scene.name);
    const std::string path_file = (fs::path(s.paths_dir) / (std::to_string(e.line) + "-" + stem + ".json")).string();
    write_output(path_file, path_json.dump(2) + "\n");
    line["status"] = to_string(r.status);
    line["reason"] = r.reason;
    line["stats"] = nlohmann::ordered_json(path_json.at("stats"));
    line["path_file"] = path_file;
  } catch (const Stopped&) {
    return "";
  } catch (const OutputError&) {
    throw;  // the machine's problem, not the scene's: the batch stops (exit 4)
  } catch (const SceneError& err) {
    line["status"] = "bad_input";
    line["error"] = one_line(err.what());
  } catch (const std::exception& err) {
    line["status"] = "internal_error";
    line["error"] = one_line(err.what());
  }
  if (!line.contains("path_file")) {
    const std::string error = line["error"].get<std::string>();
    line.erase("error");  // after the others, as the documentation lists them
    line["reason"] = error;
    line["stats"] = {{"time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()}};
    line["path_file"] = nullptr;
    line["error"] = error;
  }
  return line.dump();
}

/// RESULTS opened for appending; append() writes one whole line and fsyncs it.
class ResultsFile {
 public:
  explicit ResultsFile(const std::string& file) : file_(file) {
    fd_ = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0666);
    if (fd_ < 0) throw OutputError("cannot write " + file + ": open: " + std::strerror(errno));
  }
  ~ResultsFile() { ::close(fd_); }
  ResultsFile(const ResultsFile&) = delete;
  ResultsFile& operator=(const ResultsFile&) = delete;

  void append(const std::string& line) {
    const std::string text = line + "\n";
    const std::lock_guard<std::mutex> lock(mutex_);
    std::size_t done = 0;
    while (done < text.size()) {  // O_APPEND: each write lands at the end; a short one is continued
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw OutputError("cannot write " + file_ + ": " + std::strerror(errno));
      done += static_cast<std::size_t>(n);
    }
    if (::fsync(fd_) != 0) throw OutputError("cannot write " + file_ + ": fsync: " + std::strerror(errno));
  }

 private:
  std::string file_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace

int run_batch(const BatchArgs& a) {
  const auto started = std::chrono::steady_clock::now();
  if (a.jobs < 1) throw UsageError("--jobs: must be at least 1");
  BatchSettings s;
  s.time_given = a.o_time->count() > 0;
  s.time_limit = a.time_limit;
  s.nodes_given = a.o_nodes->count() > 0;
  s.max_nodes = a.max_nodes;
  if (s.time_given && !std::isfinite(s.time_limit)) throw UsageError("--time-limit: not a finite number of seconds");
  if (s.nodes_given && s.max_nodes < 1) throw UsageError("--max-nodes: must be at least 1");
  if (inherited_descriptor(a.output) >= 0 || output_kind(a.output) != OutputKind::replace)
    throw UsageError("-o " + a.output + ": must be a regular file (the results are appended to it and read back)");
  s.paths_dir = a.paths_dir.empty() ? (fs::path(a.output).parent_path() / "paths").string() : a.paths_dir;

  const std::vector<Entry> entries = read_list(a.list);
  const std::map<long, std::string> finished = read_finished(a.output);
  std::vector<const Entry*> pending;
  long already = 0;
  for (const Entry& e : entries) {
    const auto it = finished.find(e.line);
    if (it != finished.end() && it->second == e.scene) {
      ++already;
    } else {
      pending.push_back(&e);
    }
  }
  std::error_code ec;
  fs::create_directories(s.paths_dir, ec);
  if (ec) throw OutputError("cannot write " + s.paths_dir + ": create the folder: " + ec.message());
  ResultsFile results(a.output);

  const Termination stop;  // raised by SIGINT / SIGTERM
  const StopOnSignals on_signals(stop);

  std::atomic<std::size_t> next{0};
  std::mutex tally_mutex;
  std::map<std::string, long> tally;
  std::exception_ptr failure;  // the first OutputError: every worker stops
  const auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size() || stop.expired()) return;
      try {
        const std::string line = run_entry(*pending[i], a.list, s, stop);
        if (line.empty()) return;  // stopped: left for the next run
        results.append(line);
        const std::lock_guard<std::mutex> lock(tally_mutex);
        ++tally[json::parse(line).at("status").get<std::string>()];
      } catch (...) {
        const std::lock_guard<std::mutex> lock(tally_mutex);
        if (!failure) failure = std::current_exception();
        stop.request_stop();
        return;
      }
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(a.jobs), std::max<std::size_t>(pending.size(), 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);

  long planned = 0;
  std::string counts;
  for (const auto& [status, n] : tally) {
    planned += n;
    counts += (counts.empty() ? "" : ", ") + std::to_string(n) + " " + status;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const long left = static_cast<long>(pending.size()) - planned;
  std::fprintf(stderr, "tightfit: batch: %zu scenes: %ld planned now (%s), %ld done before, %ld left; %.3f s, %.2f scenes/s, jobs %d\n",
               entries.size(), planned, counts.empty() ? "none" : counts.c_str(), already, left, seconds,
               seconds > 0.0 ? static_cast<double>(planned) / seconds : 0.0, a.jobs);
  return left == 0 ? 0 : 1;
}

}  // namespace tightfit::cli
