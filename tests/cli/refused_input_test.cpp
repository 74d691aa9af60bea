// tests/regression/refused/: reproducers of inputs that must be refused (issue 9 item 7).  Each
// NAME.json is a scene file, or with NAME ending in ".path" a path file; NAME.expect holds the line
// tightfit must print after "tightfit: error: FILE: ".  A scene is refused by `plan` and by `validate`
// with that same line, a path file by `validate`; each exits 2 and writes nothing.  The folder is read
// when the test runs, so a new reproducer needs no rebuild.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using tightfit_test::CliRun;
using tightfit_test::slurp;

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

TEST(RefusedInput, EveryReproducerIsRefusedWithItsLineByPlanAndValidate) {
  const fs::path folder = fs::path(TIGHTFIT_SOURCE_DIR) / "tests" / "regression" / "refused";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GE(files.size(), 10u);
  tightfit_test::TempDir dir("refused");
  const std::string scene = dir.write("easy.json", tightfit_test::easy_scene().dump());
  const std::string path = dir.write("path.json", R"({"path": [[2, 5, 0], [2, 8, 0], [8, 8, 0], [8, 5, 0]]})");
  ASSERT_EQ(dir.run({"validate", scene, path}).exit_code, 0);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const fs::path expect_file = fs::path(file).replace_extension(".expect");
    ASSERT_TRUE(fs::exists(expect_file)) << expect_file;
    const std::string expected = "tightfit: error: " + file.string() + ": " + first_line(slurp(expect_file));
    const bool is_path = file.stem().extension() == ".path";
    std::vector<std::vector<std::string>> commands;
    if (is_path) {
      commands.push_back({"validate", scene, file.string()});
    } else {
      commands.push_back({"plan", file.string(), "-o", dir.path("out.json")});
      commands.push_back({"validate", file.string(), path});
    }
    for (const auto& args : commands) {
      SCOPED_TRACE(args[0]);
      const CliRun r = dir.run(args);
      EXPECT_EQ(r.exit_code, 2);
      EXPECT_EQ(r.err, expected + "\n");
      EXPECT_EQ(r.out, "");
      EXPECT_EQ(dir.file_count(), 2u);  // easy.json and path.json: nothing written
    }
  }
}

}  // namespace
