// Outputs that never destroy anything (issue 9 items 4 and 5): what `-o`, `--svg` and `--reproducer`
// do to what they name, the refusals made before any work, write failures (exit 4, one line, nothing
// left behind), `plan -`, and running out of memory under `ulimit -v`.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tightfit_test::CliRun;
using tightfit_test::shell_quote;
using tightfit_test::slurp;

class OutputCli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.path(name); }
  std::string write(const std::string& name, const std::string& text) const { return dir_.write(name, text); }
  CliRun run(const std::vector<std::string>& args) const { return dir_.run(args); }

  /// Runs `script` with bash in the test's folder ($T is the CLI), capturing stdout and stderr in files
  /// of the folder that are removed afterwards, so that listing() shows only what tightfit left.
  CliRun shell(const std::string& script) const {
    const std::string cmd = "cd " + shell_quote(path("")) + " && T=" + shell_quote(TIGHTFIT_CLI) + " bash -c " +
                            shell_quote(script) + " >" + shell_quote(path("stdout.txt")) + " 2>" +
                            shell_quote(path("stderr.txt")) + " </dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(path("stdout.txt"));
    r.err = slurp(path("stderr.txt"));
    fs::remove(path("stdout.txt"));
    fs::remove(path("stderr.txt"));
    return r;
  }
  std::set<std::string> listing() const {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(path(""))) names.insert(e.path().filename().string());
    return names;
  }

  tightfit_test::TempDir dir_{std::string("output-") + ::testing::UnitTest::GetInstance()->current_test_info()->name()};
  std::string scene_ = write("easy.json", tightfit_test::easy_scene().dump(2));
};

void expect_one_line(const CliRun& r, const std::string& prefix, const std::string& needle) {
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(lines[0].starts_with(prefix)) << lines[0];
  EXPECT_NE(lines[0].find(needle), std::string::npos) << lines[0] << "\n  does not name " << needle;
}

bool is_symlink(const std::string& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

mode_t mode_of(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? st.st_mode : 0;
}

std::string solved_status(const std::string& path_file_text) {
  return json::parse(path_file_text).at("status").get<std::string>();
}

// ---- what an output does to what it names ------------------------------------------------------

TEST_F(OutputCli, StandardOutputIsStreamedToAndDevStdoutStaysASymlink) {
  const bool was_link = is_symlink("/dev/stdout");
  for (const std::string out : {"-", "/dev/stdout", "/proc/self/fd/1", "/dev/fd/1"}) {
    SCOPED_TRACE(out);
    const CliRun r = run({"plan", scene_, "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(solved_status(r.out), "solved");
    EXPECT_EQ(listing(), std::set<std::string>{"easy.json"});
  }
  EXPECT_EQ(is_symlink("/dev/stdout"), was_link);
  // A file the shell opened for appending is appended to, not replaced.
  const CliRun r = shell("printf 'KEEP\\n' > log.txt && $T plan easy.json -o /dev/stdout >> log.txt");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log = slurp(path("log.txt"));
  ASSERT_TRUE(log.starts_with("KEEP\n{")) << log;
  EXPECT_EQ(solved_status(log.substr(5)), "solved");
}

TEST_F(OutputCli, ADeviceNodeIsWrittenToNotReplaced) {
  const CliRun r = run({"plan", scene_, "-o", "/dev/null", "--svg", "/dev/null"});  // a device may take two
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(S_ISCHR(mode_of("/dev/null")));
  EXPECT_EQ(listing(), std::set<std::string>{"easy.json"});
}

TEST_F(OutputCli, AFifoIsStreamedTo) {
  const std::string fifo = path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });  // opening blocks until tightfit opens it too
  const CliRun r = run({"plan", scene_, "-o", fifo});
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(solved_status(received), "solved");
  EXPECT_TRUE(S_ISFIFO(mode_of(fifo)));
  EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "pipe"}));
}

TEST_F(OutputCli, ASymlinkIsWrittenThroughAndKept) {
  write("real.json", "OLD");
  fs::create_symlink("real.json", path("link.json"));
  fs::create_symlink("link.json", path("link2.json"));  // a chain
  for (const std::string out : {"link.json", "link2.json"}) {
    SCOPED_TRACE(out);
    write("real.json", "OLD");
    const CliRun r = run({"plan", scene_, "-o", path(out)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(is_symlink(path("link.json")));
    EXPECT_TRUE(is_symlink(path("link2.json")));
    EXPECT_EQ(fs::read_symlink(path("link.json")), "real.json");
    EXPECT_EQ(solved_status(slurp(path("real.json"))), "solved");
    EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "link.json", "link2.json", "real.json"}));
  }
  // A link to a missing file is refused, not turned into a file, before any work.
  fs::create_symlink("missing.json", path("dangling.json"));
  const CliRun r = run({"plan", scene_, "-o", path("dangling.json")});
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: -o ", "a symlink whose target does not exist");
  EXPECT_TRUE(is_symlink(path("dangling.json")));
  EXPECT_FALSE(fs::exists(path("missing.json")));
}

TEST_F(OutputCli, AReplacedFileKeepsItsPermissions) {
  write("out.json", "OLD");
  fs::permissions(path("out.json"), fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  ASSERT_EQ(run({"plan", scene_, "-o", path("out.json")}).exit_code, 0);
  EXPECT_EQ(mode_of(path("out.json")) & 0777, 0640u);
}

// ---- refused before any work (exit 2) ---------------------------------------------------------

TEST_F(OutputCli, AnOutputNamingAnInputIsRefusedBeforeAnyWork) {
  const std::string original = slurp(scene_);
  fs::create_symlink("easy.json", path("alias.json"));
  fs::create_hard_link(scene_, path("hard.json"));
  fs::create_directories(path("sub"));
  const std::vector<std::vector<std::string>> cases = {
      {"plan", scene_, "-o", scene_},
      {"plan", scene_, "-o", path("sub/../easy.json")},
      {"plan", scene_, "-o", path("alias.json")},  // written through, it would replace the scene
      {"plan", path("alias.json"), "-o", scene_},
      {"plan", scene_, "-o", path("hard.json")},  // the same file by st_dev and st_ino
      {"plan", scene_, "-o", path("out.json"), "--svg", scene_},
      {"plan", scene_, "-o", path("out.json"), "--reproducer", path("alias.json")},
  };
  for (const auto& args : cases) {
    SCOPED_TRACE(args[1] + " -> " + args.back());
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2);
    expect_one_line(r, "tightfit: error: ", "(refused: writing it would destroy the input)");
    EXPECT_EQ(slurp(scene_), original);
    EXPECT_EQ(listing(), (std::set<std::string>{"alias.json", "easy.json", "hard.json", "sub"}));
  }
  // Standard input that is the output file.
  const CliRun r = shell("$T plan - -o easy.json < easy.json");
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: -o easy.json: is the scene -", "refused");
  EXPECT_EQ(slurp(scene_), original);
  // import's output naming its config.
  const std::string cfg = write("problem.cfg", "[problem]\nrobot = r.dae\n");
  const CliRun ri = run({"import", "omplapp", cfg, "-o", cfg});
  EXPECT_EQ(ri.exit_code, 2);
  expect_one_line(ri, "tightfit: error: -o ", "is the config");
  EXPECT_EQ(slurp(cfg), "[problem]\nrobot = r.dae\n");
}

TEST_F(OutputCli, TwoOutputsNamingOneFileAreRefusedBeforeAnyWork) {
  write("out.json", "KEEP ME");
  fs::create_symlink("out.json", path("alias.json"));
  const std::vector<std::vector<std::string>> cases = {
      {"plan", scene_, "-o", path("out.json"), "--svg", path("out.json")},
      {"plan", scene_, "-o", path("new.json"), "--svg", path("new.json")},  // not there yet: by name
      {"plan", scene_, "-o", path("out.json"), "--svg", path("alias.json")},
      {"plan", scene_, "-o", path("out.json"), "--reproducer", path("out.json")},
      {"plan", scene_, "-o", path("new.svg"), "--svg", path("./new.svg")},
  };
  for (const auto& args : cases) {
    SCOPED_TRACE(args[3] + " / " + args[5]);
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2);
    expect_one_line(r, "tightfit: error: ", "(refused: one output would replace the other)");
    EXPECT_EQ(slurp(path("out.json")), "KEEP ME");
    EXPECT_EQ(listing(), (std::set<std::string>{"alias.json", "easy.json", "out.json"}));
  }
  // Standard output twice, when it is a file (the test captures it in one).
  const CliRun r = run({"plan", scene_, "-o", "-", "--svg", "/dev/stdout"});
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: --svg /dev/stdout: is the same file as -o -", "refused");
  EXPECT_EQ(r.out, "");
}

// ---- write failures: exit 4, one line, nothing left behind -------------------------------------

TEST_F(OutputCli, AFullDeviceExits4WithOneLine) {
  CliRun r = run({"plan", scene_, "-o", "/dev/full"});
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write /dev/full: write: ", "No space left on device");
  // The picture fails: the path file, complete in its temporary, is not renamed into place.
  r = run({"plan", scene_, "-o", path("out.json"), "--svg", "/dev/full"});
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write /dev/full", "No space left on device");
  EXPECT_EQ(listing(), std::set<std::string>{"easy.json"});
  write("out.json", "KEEP ME");
  r = run({"plan", scene_, "-o", path("out.json"), "--svg", "/dev/full", "--svg-cover"});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(slurp(path("out.json")), "KEEP ME");
  EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "out.json"}));
  // validate's verdict is its output: a full standard output is exit 4, not a silent 0.
  ASSERT_EQ(run({"plan", scene_, "-o", path("path.json")}).exit_code, 0);
  r = shell("$T validate easy.json path.json > /dev/full");
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write standard output: write: ", "No space left on device");
  r = shell("$T plan easy.json -o - > /dev/full");
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write standard output", "No space left on device");
}

TEST_F(OutputCli, TheFileSizeLimitExits4AndLeavesNoTemporaryFile) {
  // Without SIGXFSZ ignored, the signal would end the process (exit 153) and leave the temporary file.
  write("out.json", "KEEP ME");
  CliRun r = shell("ulimit -f 1 && $T plan easy.json -o out.json --svg out.svg --svg-cover");  // 1 KiB
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write out.svg: write: ", "File too large");
  EXPECT_EQ(slurp(path("out.json")), "KEEP ME");
  EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "out.json"}));
  // New files: the path file, complete in its temporary, is not renamed into place when the picture
  // fails.  (The limit is 1 KiB, not 0, so that stderr, a file of the test, can take the line.)
  r = shell("ulimit -f 1 && $T plan easy.json -o new.json --svg new.svg");
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write new.svg: write: ", "File too large");
  EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "out.json"}));
  r = shell("ulimit -f 1 && $T import omplapp nope.cfg -o new.json");  // bad input still comes first
  EXPECT_EQ(r.exit_code, 2);
}

TEST_F(OutputCli, AnUnwritableFolderOrATooLongNameExits4BeforeAnyWork) {
  const std::string long_name = path(std::string(300, 'a') + ".json");
  CliRun r = run({"plan", scene_, "-o", long_name});
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write ", "File name too long");
  r = run({"plan", scene_, "-o", path("out.json"), "--svg", long_name});
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(listing(), std::set<std::string>{"easy.json"});
  // A folder no file can be created in, even by root: /proc/self.
  r = run({"plan", scene_, "-o", "/proc/self/out.json"});
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: cannot write /proc/self/out.json", "");
  // A name of 255 bytes, the limit itself, is written (its temporary file has a short name).
  const std::string longest = path(std::string(250, 'b') + ".json");
  r = run({"plan", scene_, "-o", longest});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", std::string(250, 'b') + ".json"}));
}

// ---- the picture is well-formed XML whatever the scene's name ---------------------------------------

/// Whether python3's XML parser (expat) accepts the file as well-formed XML.
bool well_formed_xml(const std::string& file) {
  const std::string cmd = shell_quote(TIGHTFIT_PYTHON) +
                          " -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' " + shell_quote(file) +
                          " 2>/dev/null";
  return std::system(cmd.c_str()) == 0;
}

TEST_F(OutputCli, ControlCharactersInTheSceneNameGiveAWellFormedSvg) {
  const std::string regression =
      std::string(TIGHTFIT_SOURCE_DIR) + "/tests/regression/svg_control_characters_in_name.json";
  CliRun r = run({"plan", regression, "-o", path("out.json"), "--svg", path("out.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(well_formed_xml(path("out.svg"))) << slurp(path("out.svg")).substr(0, 600);
  EXPECT_NE(slurp(path("out.svg")).find("ctl:\xEF\xBF\xBD"), std::string::npos);  // U+0001 became U+FFFD
  // The family: control characters alone, and a scene without a name whose file name is not UTF-8
  // (the title is then the file's stem).
  for (const int c : {1, 8, 11, 27, 31}) {  // every one of 0-31 at the unit level: Render.TextHasOnly...
    SCOPED_TRACE(c);
    json j = tightfit_test::easy_scene();
    j["name"] = std::string("a") + static_cast<char>(c) + "b";
    write("named.json", j.dump());
    r = run({"plan", path("named.json"), "-o", path("out.json"), "--svg", path("out.svg")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(well_formed_xml(path("out.svg")));
  }
  json j = tightfit_test::easy_scene();
  j.erase("name");
  const std::string odd = write("odd\xff\x01.json", j.dump());
  r = run({"plan", odd, "-o", path("out.json"), "--svg", path("out.svg")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(well_formed_xml(path("out.svg")));
  EXPECT_NE(slurp(path("out.svg")).find("odd\xEF\xBF\xBD\xEF\xBF\xBD: solved"), std::string::npos);
}

// ---- plan - -------------------------------------------------------------------------------------

TEST_F(OutputCli, PlanDashReadsTheSceneFromStandardInput) {
  CliRun r = shell("$T plan - -o out.json --svg out.svg < easy.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(solved_status(slurp(path("out.json"))), "solved");
  EXPECT_NE(slurp(path("out.svg")).find("easy: solved"), std::string::npos);
  r = shell("cat easy.json | $T plan - -o -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(solved_status(r.out), "solved");
  r = shell("printf '{\"robot\": 1}' | $T plan - -o out2.json");
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: standard input: scene: missing key", "");
  r = shell("$T plan - -o out2.json < /dev/null");
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: standard input: empty file", "");
  EXPECT_FALSE(fs::exists(path("out2.json")));
}

TEST_F(OutputCli, ValidateDashReadsThePathOrTheSceneFromStandardInput) {
  ASSERT_EQ(run({"plan", scene_, "-o", path("path.json")}).exit_code, 0);
  ASSERT_EQ(run({"plan", scene_, "-o", path("path.ompl"), "--format", "ompl"}).exit_code, 0);
  const std::string verdict = run({"validate", scene_, path("path.json")}).out;
  ASSERT_NE(verdict.find("\"valid\":true"), std::string::npos) << verdict;
  // The path from a redirection and from a pipe, in either format; the verdict is the file's.
  CliRun r = shell("$T validate easy.json - < path.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("checks"), json::parse(verdict).at("checks"));
  r = shell("$T plan easy.json -o - --quiet | $T validate easy.json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("valid"), true);
  r = shell("cat path.ompl | $T validate easy.json -");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("format"), "ompl");
  // The scene from standard input.
  r = shell("$T validate - path.json < easy.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out).at("valid"), true);
  // An invalid path from standard input is exit 1, as from a file.
  r = shell("printf '{\"path\": [[2, 5, 0], [8, 5, 0]]}' | $T validate easy.json -");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(json::parse(r.out).at("valid"), false);
  // Bad input names standard input; both from standard input is refused before reading.
  r = shell("printf '{\"path\": 3}' | $T validate easy.json -");
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: standard input: path", "");
  r = shell("$T validate easy.json - < /dev/null");
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: standard input: empty file", "");
  r = shell("$T validate - - < easy.json");
  EXPECT_EQ(r.exit_code, 2);
  expect_one_line(r, "tightfit: error: the scene and the path cannot both be read from standard input", "");
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "path.json", "path.ompl"}));
}

// ---- out of memory --------------------------------------------------------------------------------

/// A scene of n x n unit squares 3 apart (4.4 MB for n = 300): parsing it takes tens of MB.
std::string grid_scene(int n) {
  std::string s = R"({"name": "grid", "robot": [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]], "obstacles": [)";
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const std::string x = std::to_string(3 * i), x1 = std::to_string(3 * i + 1);
      const std::string y = std::to_string(3 * j), y1 = std::to_string(3 * j + 1);
      s += (i || j ? ", [[" : "[[") + x + ", " + y + "], [" + x1 + ", " + y + "], [" + x1 + ", " + y1 + "], [" + x +
           ", " + y1 + "]]";
    }
  return s + R"(], "start": [1.5, 1.5, 0], "goal": [4.5, 4.5, 0]})";
}

TEST_F(OutputCli, OutOfMemoryUnderUlimitVIsOneLineAndAContractExitCode) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "ulimit -v cannot work under AddressSanitizer (it reserves terabytes of address space); "
                  "the release preset runs this test, and tests/alloc covers the same paths under asan";
#endif
  write("grid.json", grid_scene(300));
  ASSERT_EQ(run({"plan", scene_, "-o", path("path.json")}).exit_code, 0);
  // From a limit where loading fails to one where the planner itself runs out (status limit).
  std::set<int> codes;
  for (int mib = 20; mib <= 110; mib += 30) {
    SCOPED_TRACE(std::to_string(mib) + " MiB");
    const CliRun r = shell("ulimit -v " + std::to_string(mib * 1024) +
                           " && $T plan grid.json -o out.json --svg out.svg --time-limit 3");
    codes.insert(r.exit_code);
    ASSERT_TRUE(r.exit_code == 1 || r.exit_code == 4) << r.exit_code << ": " << r.err;
    const auto lines = r.err_lines();
    ASSERT_EQ(lines.size(), 1u) << r.err;
    if (r.exit_code == 4) {
      EXPECT_TRUE(lines[0].starts_with("tightfit: error: out of memory (std::bad_alloc) while ")) << lines[0];
      EXPECT_FALSE(fs::exists(path("out.json")));
    } else {
      EXPECT_TRUE(lines[0].starts_with("tightfit: limit ")) << lines[0];
      EXPECT_EQ(solved_status(slurp(path("out.json"))), "limit");
      fs::remove(path("out.json"));
      fs::remove(path("out.svg"));
    }
    EXPECT_EQ(listing(), (std::set<std::string>{"easy.json", "grid.json", "path.json"}));
  }
  EXPECT_TRUE(codes.count(4)) << "no limit made loading run out of memory";
  // validate loads the same scene.
  const CliRun r = shell("ulimit -v 30720 && $T validate grid.json path.json");
  EXPECT_EQ(r.exit_code, 4);
  expect_one_line(r, "tightfit: error: out of memory (std::bad_alloc) while loading the scene", "");
}

}  // namespace
