// What `tightfit plan` prints: the progress line on a terminal only (a pseudo-terminal here), nothing
// extra off one or with --quiet, and --json's one object on standard output; exit codes and the path
// file as without these flags.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace tightfit_test;
using nlohmann::json;

/// A search that runs past its 1.5 s limit: the infeasible scene with tiny cells and plain A*.
std::vector<std::string> slow_plan(const TempDir& dir) {
  return {"plan", std::string(TIGHTFIT_SCENES_DIR) + "/infeasible.json", "-o", dir.path("slow.json"),
          "--heuristic-weight", "1", "--alpha-max", "0.01", "--time-limit", "1.5"};
}

/// The CLI with its standard error on a pseudo-terminal (standard output to a file, standard input
/// /dev/null): what the terminal showed, and the exit code.
CliRun run_on_terminal(const TempDir& dir, const std::vector<std::string>& args) {
  int master = -1, slave = -1;
  CliRun r;
  if (::openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) {
    ADD_FAILURE() << "openpty failed";
    return r;
  }
  const std::string out = dir.path("tty-stdout.txt");
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(master);
    const int in = ::open("/dev/null", O_RDONLY);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(slave, 2);
    std::vector<char*> argv{const_cast<char*>(TIGHTFIT_CLI)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(TIGHTFIT_CLI, argv.data());
    ::_exit(127);
  }
  ::close(slave);
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n > 0) r.err.append(buf, static_cast<std::size_t>(n));
    else if (n < 0 && errno == EINTR) continue;
    else break;  // EIO once the child closed the terminal
  }
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  return r;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(ProgressCli, ATerminalShowsOneLineUpdatedInPlace) {
  TempDir dir("progress");
  const CliRun r = run_on_terminal(dir, slow_plan(dir));
  EXPECT_EQ(r.exit_code, 1);  // limit, as without a terminal
  EXPECT_GE(count(r.err, "\rtightfit: searching  closed "), 1u) << r.err;
  EXPECT_NE(r.err.find(" cells  opened "), std::string::npos);
  EXPECT_NE(r.err.find("  best remaining "), std::string::npos);
  EXPECT_NE(r.err.find("  elapsed "), std::string::npos);
  // Rewritten in place, never scrolled: the only line ends are the summary line's (the terminal turns
  // "\n" into "\r\n").
  EXPECT_EQ(count(r.err, "\n"), 1u) << r.err;
  EXPECT_NE(r.err.find("\r\x1b[Ktightfit: limit  "), std::string::npos) << "the progress line is erased before the summary";
  // The first report comes once half a second has passed: its elapsed time is at least 0.5 s.
  const std::size_t e = r.err.find("  elapsed ");
  EXPECT_GE(std::stod(r.err.substr(e + 10)), 0.5);
  EXPECT_TRUE(r.out.empty());
}

TEST(ProgressCli, QuietOnATerminalShowsNothing) {
  TempDir dir("progress-quiet");
  std::vector<std::string> args = slow_plan(dir);
  args.push_back("--quiet");
  const CliRun r = run_on_terminal(dir, args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(json::parse(slurp(dir.path("slow.json")))["status"], "limit");
}

TEST(ProgressCli, OffATerminalOnlyTheSummaryLine) {
  TempDir dir("progress-pipe");
  const CliRun r = dir.run(slow_plan(dir));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.find("searching"), std::string::npos);
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0].rfind("tightfit: limit  ", 0), 0u);
}

TEST(ProgressCli, JsonIsOneObjectWithTheSummaryAndChangesNothingElse) {
  TempDir dir("progress-json");
  const std::string scene = dir.write("scene.json", easy_scene().dump());
  const CliRun plain = dir.run({"plan", scene, "-o", dir.path("plain.json")});
  const CliRun with = dir.run({"plan", scene, "-o", dir.path("json.json"), "--json"});
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(with.exit_code, 0);
  ASSERT_EQ(std::count(with.out.begin(), with.out.end(), '\n'), 1) << with.out;
  const json j = json::parse(with.out);
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"status", "reason", "stats", "poses", "path_file", "pictures"}) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"opened_nodes", "closed_nodes", "steps", "cells", "lps", "time_s", "cover_regions"})
    EXPECT_TRUE(j["stats"].contains(key)) << key;
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["path_file"], dir.path("json.json"));
  const json a = json::parse(slurp(dir.path("plain.json"))), b = json::parse(slurp(dir.path("json.json")));
  EXPECT_EQ(a["path"], b["path"]);  // the path file is the same (the planner is deterministic)
  EXPECT_EQ(a["status"], b["status"]);
  EXPECT_EQ(j["poses"], b["path"].size());
  EXPECT_EQ(j["stats"]["closed_nodes"], b["stats"]["closed_nodes"]);
  EXPECT_EQ(with.err_lines().size(), 1u);  // the summary line stays on standard error

  // The other outcomes keep their exit codes: limit 1, bad input 2 (no object then).
  const CliRun limit = dir.run({"plan", std::string(TIGHTFIT_SCENES_DIR) + "/infeasible.json", "-o", dir.path("l.json"),
                                "--json", "--max-nodes", "1"});
  EXPECT_EQ(limit.exit_code, 1);
  EXPECT_EQ(json::parse(limit.out)["status"], "limit");
  const CliRun bad = dir.run({"plan", dir.path("missing.json"), "-o", dir.path("m.json"), "--json"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(bad.out.empty());
  const CliRun clash = dir.run({"plan", scene, "-o", "-", "--json"});
  EXPECT_EQ(clash.exit_code, 2);
  EXPECT_NE(clash.err.find("--json: standard output already carries -o -"), std::string::npos) << clash.err;
  const CliRun quiet = dir.run({"plan", scene, "-o", dir.path("q.json"), "--json", "--quiet"});
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.err, "");
  EXPECT_EQ(json::parse(quiet.out)["status"], "solved");
}

TEST(PicturesCli, PngHtmlLayersAndCopies) {
  TempDir dir("pictures");
  const std::string scene = dir.write("scene.json", easy_scene().dump());
  const CliRun r = dir.run({"plan", scene, "-o", dir.path("p.json"), "--svg", dir.path("p.svg"), "--png", dir.path("p.png"),
                            "--html", dir.path("p.html"), "--layers", "cover,swept,contacts", "--copies", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = slurp(dir.path("p.svg"));
  EXPECT_EQ(count(svg, "class=\"robot\""), 5u);
  EXPECT_GT(count(svg, "class=\"swept\""), 0u);
  EXPECT_GT(count(svg, "class=\"region-"), 0u);
  EXPECT_EQ(slurp(dir.path("p.png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(slurp(dir.path("p.html")).rfind("<!DOCTYPE html>", 0), 0u);
  // --svg-cover still draws the cover.
  ASSERT_EQ(dir.run({"plan", scene, "-o", dir.path("c.json"), "--svg", dir.path("c.svg"), "--svg-cover"}).exit_code, 0);
  EXPECT_GT(count(slurp(dir.path("c.svg")), "class=\"region-"), 0u);
  // Bad values are bad input, and nothing is written.
  const std::size_t files = dir.file_count();
  const CliRun layer = dir.run({"plan", scene, "-o", dir.path("x.json"), "--svg", dir.path("x.svg"), "--layers", "cover,sweep"});
  EXPECT_EQ(layer.exit_code, 2);
  EXPECT_EQ(layer.err, "tightfit: error: --layers: unknown layer \"sweep\" (known: cover, swept, contacts, none)\n");
  const CliRun copies = dir.run({"plan", scene, "-o", dir.path("x.json"), "--copies", "-1"});
  EXPECT_EQ(copies.exit_code, 2);
  EXPECT_NE(copies.err.find("--copies: -1 is not in [0, 10000]"), std::string::npos);
  const CliRun same = dir.run({"plan", scene, "-o", dir.path("x.json"), "--png", dir.path("x.json")});
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_EQ(dir.file_count(), files);
}

}  // namespace
