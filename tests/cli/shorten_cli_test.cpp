// `tightfit plan` shortens by default and `--raw-path` writes the search's cell steps: both path
// files pass `tightfit validate`, the default one reports the raw path's measures beside its own, and
// the summary line says both lengths.
#include <gtest/gtest.h>

#include "cli_support.hpp"

namespace {

using tightfit_test::TempDir;

nlohmann::json read_json(const std::string& file) { return nlohmann::json::parse(tightfit_test::slurp(file)); }

TEST(ShortenCli, DefaultShortensAndRawPathKeepsTheCellSteps) {
  TempDir tmp("shorten-cli");
  const std::string scene = std::string(TIGHTFIT_SCENES_DIR) + "/wrench.json";
  const auto a = tmp.run({"plan", scene, "-o", tmp.path("short.json")});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = tmp.run({"plan", scene, "-o", tmp.path("raw.json"), "--raw-path"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const nlohmann::json s = read_json(tmp.path("short.json")), r = read_json(tmp.path("raw.json"));
  const nlohmann::json& ss = s.at("stats");
  const nlohmann::json& rs = r.at("stats");
  // The raw file is the search's path: its measures are its own and its raw ones.
  EXPECT_EQ(rs.at("poses"), r.at("path").size());
  EXPECT_EQ(rs.at("raw_poses"), rs.at("poses"));
  EXPECT_EQ(rs.at("length"), rs.at("raw_length"));
  EXPECT_EQ(rs.at("shorten_time_s"), 0.0);
  // The default file was shortened from that same path.
  EXPECT_EQ(ss.at("raw_poses"), rs.at("poses"));
  EXPECT_EQ(ss.at("raw_length"), rs.at("length"));
  EXPECT_EQ(ss.at("raw_rotation"), rs.at("rotation"));
  EXPECT_EQ(ss.at("poses"), s.at("path").size());
  EXPECT_LT(ss.at("length").get<double>(), rs.at("length").get<double>());
  EXPECT_LT(ss.at("poses").get<long>(), rs.at("poses").get<long>());
  EXPECT_EQ(s.at("path").front(), r.at("path").front());
  EXPECT_EQ(s.at("path").back(), r.at("path").back());
  EXPECT_NE(a.err.find("  length "), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("(raw "), std::string::npos) << a.err;
  for (const char* f : {"short.json", "raw.json"}) {
    const auto v = tmp.run({"validate", scene, tmp.path(f)});
    EXPECT_EQ(v.exit_code, 0) << f << ": " << v.out;
  }
}

}  // namespace
