// `tightfit plan` with several queries: the scene's "queries" key, the --start / --goal overrides and
// the -o pattern {i} (docs/library.md, docs/bad_input.md).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using tightfit_test::CliRun;
using tightfit_test::easy_scene;
using tightfit_test::slurp;
using tightfit_test::TempDir;

nlohmann::json queries_scene() {
  nlohmann::json j = easy_scene();
  j["queries"] = nlohmann::json::parse("[[[2, 5, 0], [8, 5, 0]], [[2, 2, 0], [8, 8, 1.5]], [[8, 2, 0], [2, 8, -1]]]");
  return j;
}

/// The independent checker on a scene with the given start and goal and a path file.
int oracle(const TempDir& tmp, nlohmann::json scene, const nlohmann::json& start, const nlohmann::json& goal,
           const std::string& path_file) {
  scene.erase("queries");
  scene["start"] = start;
  scene["goal"] = goal;
  const std::string file = tmp.write("oracle_scene.json", scene.dump());
  return tmp.run({TIGHTFIT_ORACLE, file, path_file}, TIGHTFIT_PYTHON).exit_code;
}

TEST(QueriesCli, OnePathFilePerQueryEachCertified) {
  TempDir tmp("queries");
  const nlohmann::json scene = queries_scene();
  const std::string file = tmp.write("scene.json", scene.dump());
  const CliRun r = tmp.run({"plan", file, "-o", tmp.path("out_{i}.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = r.err_lines();
  ASSERT_EQ(lines.size(), 3u) << r.err;
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(lines[i].starts_with("tightfit: query " + std::to_string(i) + ": solved")) << lines[i];
    const std::string out = tmp.path("out_" + std::to_string(i) + ".json");
    const nlohmann::json path = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(path["status"], "solved");
    EXPECT_EQ(path["path"].front(), scene["queries"][i][0]);
    EXPECT_EQ(path["path"].back(), scene["queries"][i][1]);
    EXPECT_EQ(oracle(tmp, scene, scene["queries"][i][0], scene["queries"][i][1], out), 0) << "query " << i;
  }
}

TEST(QueriesCli, SeveralQueriesWithoutPatternAreRefusedAndNothingIsWritten) {
  TempDir tmp("queries-nopattern");
  const std::string file = tmp.write("scene.json", queries_scene().dump());
  const std::size_t before = tmp.file_count();
  const CliRun r = tmp.run({"plan", file, "-o", tmp.path("out.json")});
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0], "tightfit: error: -o " + tmp.path("out.json") +
                                  ": the scene has 3 queries: give a pattern with {i}, the query's index, e.g. -o out_{i}.json");
  EXPECT_EQ(tmp.file_count(), before);
  // The same for the picture.
  const CliRun svg = tmp.run({"plan", file, "-o", tmp.path("out_{i}.json"), "--svg", tmp.path("p.svg")});
  EXPECT_EQ(svg.exit_code, 2);
  EXPECT_NE(svg.err.find("--svg " + tmp.path("p.svg") + ": the scene has 3 queries"), std::string::npos) << svg.err;
  EXPECT_EQ(tmp.file_count(), before);
}

TEST(QueriesCli, StartAndGoalFlagsReplaceTheQueries) {
  TempDir tmp("queries-flags");
  const nlohmann::json scene = queries_scene();
  const std::string file = tmp.write("scene.json", scene.dump());
  // --start alone: the scene's goal; one query, so a plain -o.
  const CliRun r = tmp.run({"plan", file, "-o", tmp.path("out.json"), "--start", "2,2,0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json path = nlohmann::json::parse(slurp(tmp.path("out.json")));
  EXPECT_EQ(path["path"].front(), nlohmann::json::parse("[2, 2, 0.5]"));
  EXPECT_EQ(path["path"].back(), scene["goal"]);
  EXPECT_EQ(oracle(tmp, scene, path["path"].front(), scene["goal"], tmp.path("out.json")), 0);
  // Both, with a pattern: {i} is 0.
  const CliRun both = tmp.run({"plan", file, "-o", tmp.path("q{i}.json"), "--start", "8,8,0", "--goal", "2,2,-0.25"});
  ASSERT_EQ(both.exit_code, 0) << both.err;
  const nlohmann::json p0 = nlohmann::json::parse(slurp(tmp.path("q0.json")));
  EXPECT_EQ(p0["path"].front(), nlohmann::json::parse("[8, 8, 0]"));
  EXPECT_EQ(p0["path"].back(), nlohmann::json::parse("[2, 2, -0.25]"));
  EXPECT_EQ(oracle(tmp, scene, p0["path"].front(), p0["path"].back(), tmp.path("q0.json")), 0);
  // A start in collision is an outcome (exit 1, status invalid_start), not bad input.
  const CliRun inside = tmp.run({"plan", file, "-o", tmp.path("in.json"), "--start", "5,5,0"});
  EXPECT_EQ(inside.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(slurp(tmp.path("in.json")))["status"], "invalid_start");
}

TEST(QueriesCli, BadPoseFlagsAreOneLineExitTwoNothingWritten) {
  TempDir tmp("queries-bad");
  const std::string file = tmp.write("scene.json", easy_scene().dump());
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{"--start", "1,2"}, "tightfit: error: --start: expected x,y,theta (three numbers separated by commas), got \"1,2\""},
      {{"--goal", "1,2,3,4"}, "tightfit: error: --goal: expected x,y,theta (three numbers separated by commas), got \"1,2,3,4\""},
      {{"--start", "1,x,0"}, "tightfit: error: --start: expected x,y,theta (three numbers separated by commas), got \"1,x,0\""},
      {{"--start", "1,,0"}, "tightfit: error: --start: expected x,y,theta (three numbers separated by commas), got \"1,,0\""},
      {{"--goal", "nan,1,0"}, "tightfit: error: --goal: expected x,y,theta (three numbers separated by commas), got \"nan,1,0\""},
      {{"--goal", "1, 2,0"}, "tightfit: error: --goal: expected x,y,theta (three numbers separated by commas), got \"1, 2,0\""},
      {{"--start", "2e6,1,0"}, "tightfit: error: --start: x = 2000000 exceeds the coordinate limit 1e+06"},
      {{"--goal", "1,1,5000"}, "tightfit: error: --goal: theta = 5000 exceeds the theta limit 1000"},
  };
  const std::size_t before = tmp.file_count();
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> args = {"plan", file, "-o", tmp.path("out.json")};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliRun r = tmp.run(args);
    EXPECT_EQ(r.exit_code, 2) << message;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_EQ(r.err_lines()[0], message);
    EXPECT_EQ(tmp.file_count(), before) << message;
  }
}

TEST(QueriesCli, BadQueriesKeyIsBadInput) {
  TempDir tmp("queries-key");
  nlohmann::json j = easy_scene();
  j["queries"] = nlohmann::json::parse("[[[2, 5, 0]]]");
  const std::string file = tmp.write("scene.json", j.dump());
  const CliRun r = tmp.run({"plan", file, "-o", tmp.path("out_{i}.json")});
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_EQ(r.err_lines()[0], "tightfit: error: " + file +
                                  ": scene.queries[0]: expected [[x, y, theta], [x, y, theta]] (start, goal), got an array of 1");
  EXPECT_FALSE(std::filesystem::exists(tmp.path("out_0.json")));
}

}  // namespace
