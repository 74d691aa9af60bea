// Running the tightfit binary from a test: a temporary folder per test, and the CLI run with its
// stdout and stderr captured.  Shared by the CLI test files.
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace tightfit_test {

namespace fs = std::filesystem;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A unit-square robot in a 10 x 10 box with one square obstacle between start and goal: the CLI
/// tests' easy scene, solved in a few cells.
inline nlohmann::json easy_scene() {
  return nlohmann::json::parse(R"({
    "name": "easy",
    "robot": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "obstacles": [[[4, 4], [6, 4], [6, 6], [4, 6]]],
    "boundary": [[0, 0], [10, 0], [10, 10], [0, 10]],
    "start": [2, 5, 0],
    "goal": [8, 5, 0]
  })");
}

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct CliRun {
  int exit_code = -1;
  std::string out, err;
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
};

class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    dir_ = fs::temp_directory_path() / ("tightfit-" + tag + "-" + std::to_string(::getpid()) + "-" +
                                        std::to_string(counter++));
    fs::create_directories(dir_);
  }
  ~TempDir() { fs::remove_all(dir_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
    return path(name);
  }
  /// Runs the CLI (TIGHTFIT_CLI, or another program) with `args`, stdin from /dev/null.
  CliRun run(const std::vector<std::string>& args, const std::string& program = TIGHTFIT_CLI) const {
    std::string cmd = shell_quote(program);
    for (const std::string& a : args) cmd.append(" ").append(shell_quote(a));
    cmd.append(" >").append(shell_quote(path("stdout.txt")));
    cmd.append(" 2>").append(shell_quote(path("stderr.txt"))).append(" </dev/null");
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(path("stdout.txt"));
    r.err = slurp(path("stderr.txt"));
    fs::remove(path("stdout.txt"));
    fs::remove(path("stderr.txt"));
    return r;
  }
  std::size_t file_count() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }

 private:
  fs::path dir_;
};

}  // namespace tightfit_test
