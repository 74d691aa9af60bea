// `tightfit batch`: a list of good and bad entries, JSONL input, resuming from a partial results file
// (finished lines kept and not planned again, a torn last line redone), --jobs 2 against --jobs 1.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using nlohmann::json;
using tightfit_test::CliRun;
using tightfit_test::easy_scene;
using tightfit_test::slurp;
using tightfit_test::TempDir;

const std::string kScenes = TIGHTFIT_SCENES_DIR;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

/// The results file's lines by their "line" key; fails the test on a repeated key.
std::map<long, json> results_by_line(const std::string& file) {
  std::map<long, json> out;
  for (const std::string& l : lines_of(slurp(file))) {
    const json j = json::parse(l);
    const long n = j.at("line").get<long>();
    EXPECT_EQ(out.count(n), 0u) << "line " << n << " has two results";
    out[n] = j;
  }
  return out;
}

/// A result without what depends on the clock (the *time_s statistics).
json timeless(json j) {
  json stats = json::object();
  for (const auto& item : j.at("stats").items())
    if (item.key().find("time_s") == std::string::npos) stats[item.key()] = item.value();
  j["stats"] = stats;
  return j;
}

/// The one line `tightfit plan` prints for a bad scene, without "tightfit: error: ".
std::string plan_error(const TempDir& dir, const std::string& scene_file) {
  const CliRun r = dir.run({"plan", scene_file, "-o", dir.path("plan_out.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const auto lines = r.err_lines();
  EXPECT_EQ(lines.size(), 1u) << r.err;
  const std::string prefix = "tightfit: error: ";
  return lines.empty() || lines[0].rfind(prefix, 0) != 0 ? std::string() : lines[0].substr(prefix.size());
}

TEST(BatchCli, MixedGoodAndBadEntriesAllGetTheirLine) {
  TempDir dir("batch_mixed");
  json bad_settings = easy_scene();
  bad_settings["tightfit"] = {{"no_such_setting", 1}};
  json two_vertices = easy_scene();
  two_vertices["robot"] = json::array({json::array({0, 0}), json::array({1, 0})});
  const std::string not_json = dir.write("not_json.json", "{\"robot\": [[0, 0], ");
  const std::string settings_file = dir.write("bad_settings.json", bad_settings.dump());
  const std::string missing = dir.path("missing.json");
  const std::string list = dir.write("list.txt", kScenes + "/wrench.json\n" + missing + "\n\n# a comment\n" +
                                                     not_json + "\n" + easy_scene().dump() + "\n" +
                                                     two_vertices.dump() + "\n" + settings_file + "\n");
  const CliRun r = dir.run({"batch", list, "-o", dir.path("results.jsonl"), "--paths-dir", dir.path("paths")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto results = results_by_line(dir.path("results.jsonl"));
  ASSERT_EQ(results.size(), 6u);
  const std::map<long, std::string> expected = {{1, "solved"}, {2, "bad_input"}, {5, "bad_input"},
                                                {6, "solved"}, {7, "bad_input"}, {8, "bad_input"}};
  for (const auto& [line, status] : expected) {
    ASSERT_EQ(results.count(line), 1u) << line;
    const json& j = results.at(line);
    EXPECT_EQ(j.at("status"), status) << j.dump();
    for (const char* key : {"scene", "status", "stats", "path_file"}) EXPECT_TRUE(j.contains(key)) << key << j.dump();
    if (status == "solved") {
      // The path file is the `plan -o` contract: `tightfit validate` certifies it.
      const std::string path_file = j.at("path_file").get<std::string>();
      const CliRun v = dir.run({"validate", line == 1 ? kScenes + "/wrench.json" : dir.write("easy.json", easy_scene().dump()),
                                path_file});
      EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
      EXPECT_EQ(json::parse(slurp(path_file)).at("path").size(), j.at("stats").at("steps").get<std::size_t>() + 1);
    } else {
      EXPECT_TRUE(j.at("path_file").is_null());
      EXPECT_FALSE(j.at("error").get<std::string>().empty());
      EXPECT_EQ(j.at("error").get<std::string>().find('\n'), std::string::npos);
    }
  }
  // Bad scene files carry the line `tightfit plan` prints for them; a JSONL scene names LIST:N.
  EXPECT_EQ(results.at(2).at("error"), plan_error(dir, missing));
  EXPECT_EQ(results.at(5).at("error"), plan_error(dir, not_json));
  EXPECT_EQ(results.at(8).at("error"), plan_error(dir, settings_file));
  EXPECT_EQ(results.at(6).at("scene"), list + ":6");
  const std::string jsonl_error = results.at(7).at("error").get<std::string>();
  EXPECT_EQ(jsonl_error.rfind(list + ":7: scene.robot", 0), 0u) << jsonl_error;
  EXPECT_NE(r.err.find("6 scenes: 6 planned now (4 bad_input, 2 solved)"), std::string::npos) << r.err;
}

TEST(BatchCli, JsonlInput) {
  TempDir dir("batch_jsonl");
  std::string list_text;
  for (int i = 0; i < 3; ++i) {
    json s = easy_scene();
    s["name"] = "easy_" + std::to_string(i);
    s["goal"] = json::array({8.0, 2.0 + 3.0 * i, 0.0});
    list_text += s.dump() + "\n";
  }
  const std::string list = dir.write("scenes.jsonl", list_text);
  const CliRun r = dir.run({"batch", list, "-o", dir.path("results.jsonl"), "--paths-dir", dir.path("paths")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto results = results_by_line(dir.path("results.jsonl"));
  ASSERT_EQ(results.size(), 3u);
  for (long line = 1; line <= 3; ++line) {
    const json& j = results.at(line);
    EXPECT_EQ(j.at("status"), "solved") << j.dump();
    EXPECT_EQ(j.at("name"), "easy_" + std::to_string(line - 1));
    EXPECT_EQ(j.at("scene"), list + ":" + std::to_string(line));
    const json path = json::parse(slurp(j.at("path_file").get<std::string>())).at("path");
    EXPECT_EQ(path.back(), json::array({8.0, 2.0 + 3.0 * static_cast<double>(line - 1), 0.0}));
  }
}

std::string corpus_list(const TempDir& dir, const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += kScenes + "/" + n + ".json\n";
  return dir.write("list.txt", text);
}

TEST(BatchCli, ResumesWithoutRepeatingFinishedLines) {
  TempDir dir("batch_resume");
  const std::string list = corpus_list(dir, {"wrench", "fish", "peg_slot_0.5", "bend_1", "open_room"});
  const std::string full = dir.path("full.jsonl");
  ASSERT_EQ(dir.run({"batch", list, "-o", full, "--paths-dir", dir.path("paths_full")}).exit_code, 0);
  const auto full_lines = lines_of(slurp(full));
  ASSERT_EQ(full_lines.size(), 5u);

  // An interrupted run: two finished lines and a torn third (killed while appending it).
  const std::string partial_text = full_lines[0] + "\n" + full_lines[1] + "\n" + full_lines[2].substr(0, 40);
  const std::string results = dir.write("results.jsonl", partial_text);
  const CliRun r = dir.run({"batch", list, "-o", results, "--paths-dir", dir.path("paths")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("5 scenes: 3 planned now (3 solved), 2 done before, 0 left"), std::string::npos) << r.err;
  const std::string resumed = slurp(results);
  EXPECT_EQ(resumed.rfind(full_lines[0] + "\n" + full_lines[1] + "\n", 0), 0u) << "finished lines rewritten";
  const auto lines = lines_of(resumed);
  ASSERT_EQ(lines.size(), 5u) << resumed;
  const auto by_line = results_by_line(results);  // each line number once
  const auto expected = results_by_line(full);
  ASSERT_EQ(by_line.size(), 5u);
  for (const auto& [n, j] : expected) {
    EXPECT_EQ(timeless(by_line.at(n)).at("stats"), timeless(j).at("stats")) << n;
    EXPECT_EQ(by_line.at(n).at("status"), j.at("status")) << n;
  }
  // A run with nothing left plans nothing and leaves the file as it is.
  const CliRun again = dir.run({"batch", list, "-o", results, "--paths-dir", dir.path("paths")});
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("0 planned now (none), 5 done before, 0 left"), std::string::npos) << again.err;
  EXPECT_EQ(slurp(results), resumed);
}

TEST(BatchCli, TwoJobsGiveTheResultsOfOne) {
  TempDir dir("batch_jobs");
  const std::string list =
      corpus_list(dir, {"wrench", "fish", "maze", "peg_slot_0.5", "bend_1", "open_room", "feeder"});
  std::map<int, std::map<long, json>> runs;
  for (int jobs : {1, 2}) {
    const std::string j = std::to_string(jobs);
    const CliRun r = dir.run({"batch", list, "-o", dir.path("results" + j + ".jsonl"), "--jobs", j,
                              "--paths-dir", dir.path("paths" + j)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("jobs " + j), std::string::npos) << r.err;
    runs[jobs] = results_by_line(dir.path("results" + j + ".jsonl"));
  }
  ASSERT_EQ(runs[1].size(), 7u);
  ASSERT_EQ(runs[2].size(), 7u);
  for (const auto& [n, one] : runs[1]) {
    const json& two = runs[2].at(n);
    EXPECT_EQ(one.at("status"), "solved") << one.dump();
    EXPECT_EQ(timeless(one).at("stats"), timeless(two).at("stats")) << n;
    EXPECT_EQ(json::parse(slurp(one.at("path_file").get<std::string>())).at("path"),
              json::parse(slurp(two.at("path_file").get<std::string>())).at("path"))
        << n;
  }
}

TEST(BatchCli, BadUsageIsExitTwoWithOneLine) {
  TempDir dir("batch_usage");
  const std::string list = corpus_list(dir, {"wrench"});
  const CliRun no_list = dir.run({"batch", dir.path("no_list.txt"), "-o", dir.path("r.jsonl")});
  EXPECT_EQ(no_list.exit_code, 2);
  ASSERT_EQ(no_list.err_lines().size(), 1u) << no_list.err;
  EXPECT_NE(no_list.err.find("no_list.txt: cannot read"), std::string::npos) << no_list.err;
  const std::string foreign = "not a result\n{\"line\": 1}\nno newline at the end";
  const std::string garbage = dir.write("garbage.jsonl", foreign);
  const CliRun bad_results = dir.run({"batch", list, "-o", garbage});
  EXPECT_EQ(bad_results.exit_code, 2);
  EXPECT_NE(bad_results.err.find("garbage.jsonl:1: not a result line"), std::string::npos) << bad_results.err;
  EXPECT_EQ(slurp(garbage), foreign);  // a file that is not ours is left as it was
  EXPECT_EQ(dir.run({"batch", list, "-o", dir.path("r.jsonl"), "--jobs", "0"}).exit_code, 2);
  EXPECT_EQ(dir.run({"batch", list, "-o", "-"}).exit_code, 2);
  EXPECT_EQ(dir.run({"batch", list, "-o", list}).exit_code, 2);
}

}  // namespace
