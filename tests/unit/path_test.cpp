// The path file: bit-exact round trip of poses, the contract's keys, errors naming the entry, and
// atomic writes.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <unistd.h>

#include "tightfit/path.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

std::uint64_t bits(double d) { return std::bit_cast<std::uint64_t>(d); }

PlanResult awkward_result() {
  PlanResult r;
  r.status = PlanStatus::solved;
  r.reason = "found \"it\"\nin two lines";
  const double tiny = std::numeric_limits<double>::denorm_min();
  r.path = {
      {0.1, 0.2, 0.30000000000000004},
      {1.0 / 3.0, -2.0 / 3.0, M_PI},
      {std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0), -0.0},
      {tiny, -tiny, 1e-300},
      {123456.78901234567, -999999.99999999988, 1e3},
      {5e-324, 2.2250738585072014e-308, 6.283185307179586},
  };
  r.stats.opened_nodes = 123;
  r.stats.closed_nodes = 80;
  r.stats.steps = 5;
  r.stats.cells = 130;
  r.stats.lps = 900;
  r.stats.robot_points = 16;
  r.stats.cover_regions = 42;
  r.stats.alpha_max = 0.05;
  r.stats.time_s = 0.123;
  r.stats.cover_time_s = 0.01;
  r.stats.validate_time_s = 0.02;
  r.stats.raw_length = 9.5;
  r.stats.raw_rotation = 2.25;
  r.stats.raw_poses = 11;
  r.stats.length = 7.5;
  r.stats.rotation = 0.5;
  r.stats.poses = 6;
  r.stats.shorten_time_s = 0.003;
  return r;
}

void expect_bit_equal(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(bits(a[i].x), bits(b[i].x)) << "pose " << i << " x";
    EXPECT_EQ(bits(a[i].y), bits(b[i].y)) << "pose " << i << " y";
    EXPECT_EQ(bits(a[i].theta), bits(b[i].theta)) << "pose " << i << " theta";
  }
}

#define EXPECT_PREFIX(msg, prefix)                                                     \
  do {                                                                                 \
    const std::string m_ = (msg);                                                      \
    EXPECT_TRUE(m_.starts_with(prefix)) << m_ << "\n  does not start with " << (prefix); \
    EXPECT_EQ(m_.find('\n'), std::string::npos) << "not one line: " << m_;             \
  } while (0)

std::string error_of(const json& j) {
  try {
    (void)parse_path(j);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(PathJson, HasTheContractKeys) {
  const json j = path_to_json(awkward_result());
  EXPECT_EQ(j.at("status"), "solved");
  EXPECT_EQ(j.at("reason"), "found \"it\"\nin two lines");
  ASSERT_TRUE(j.at("path").is_array());
  EXPECT_EQ(j.at("path").size(), 6u);
  EXPECT_EQ(j.at("path")[0].size(), 3u);
  const json& s = j.at("stats");
  EXPECT_EQ(s.at("opened_nodes"), 123);
  EXPECT_EQ(s.at("closed_nodes"), 80);
  EXPECT_EQ(s.at("steps"), 5);
  EXPECT_EQ(s.at("cells"), 130);
  EXPECT_EQ(s.at("lps"), 900);
  EXPECT_TRUE(s.at("opened_nodes").is_number_integer());
  EXPECT_DOUBLE_EQ(s.at("time_s").get<double>(), 0.123);
  EXPECT_EQ(s.at("robot_points"), 16);
  EXPECT_EQ(s.at("cover_regions"), 42);
  EXPECT_DOUBLE_EQ(s.at("alpha_max").get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(s.at("cover_time_s").get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(s.at("validate_time_s").get<double>(), 0.02);
  // The shortening's measures (added keys: the contract is extended compatibly).
  EXPECT_DOUBLE_EQ(s.at("raw_length").get<double>(), 9.5);
  EXPECT_DOUBLE_EQ(s.at("raw_rotation").get<double>(), 2.25);
  EXPECT_EQ(s.at("raw_poses"), 11);
  EXPECT_DOUBLE_EQ(s.at("length").get<double>(), 7.5);
  EXPECT_DOUBLE_EQ(s.at("rotation").get<double>(), 0.5);
  EXPECT_EQ(s.at("poses"), 6);
  EXPECT_DOUBLE_EQ(s.at("shorten_time_s").get<double>(), 0.003);
}

TEST(PathJson, StatusStrings) {
  PlanResult r;
  const std::pair<PlanStatus, const char*> cases[] = {{PlanStatus::solved, "solved"},
                                                      {PlanStatus::no_path, "no_path"},
                                                      {PlanStatus::limit, "limit"},
                                                      {PlanStatus::invalid_start, "invalid_start"},
                                                      {PlanStatus::invalid_goal, "invalid_goal"}};
  for (const auto& [status, text] : cases) {
    r.status = status;
    EXPECT_EQ(path_to_json(r).at("status"), text);
  }
  r.path.clear();
  EXPECT_TRUE(path_to_json(r).at("path").is_array());
  EXPECT_TRUE(path_to_json(r).at("path").empty());
}

TEST(PathJson, RoundTripIsBitExact) {
  const PlanResult r = awkward_result();
  for (int indent : {-1, 1, 2}) {
    const std::string text = path_to_json(r).dump(indent);
    expect_bit_equal(parse_path(json::parse(text)), r.path);
  }
}

TEST(PathJson, RoundTripOfManyRandomDoubles) {
  PlanResult r;
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (int i = 0; i < 2000; ++i) {
    Pose q;
    for (double* d : {&q.x, &q.y, &q.theta}) {
      do {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        *d = std::bit_cast<double>(state);
      } while (!std::isfinite(*d));
    }
    r.path.push_back(q);
  }
  expect_bit_equal(parse_path(json::parse(path_to_json(r).dump())), r.path);
}

TEST(PathParse, Errors) {
  EXPECT_PREFIX(error_of(json::array()), "path: expected an object");
  EXPECT_EQ(error_of(json::object()), "path: missing key \"path\"");
  EXPECT_PREFIX(error_of({{"path", 3}}), "path.path: expected an array of poses");
  json j = {{"path", {{0, 0, 0}, {1, 1, 1}}}};
  EXPECT_EQ(error_of(j), "");
  for (int i = 0; i < 12; ++i) j["path"].push_back({i, i, 0});
  j["path"][12] = {1, 2};
  EXPECT_PREFIX(error_of(j), "path.path[12]: expected [x, y, theta]");
  j["path"][12] = {1, 2, "x"};
  EXPECT_PREFIX(error_of(j), "path.path[12][2]: expected a number");
  j["path"][12] = {1, NAN, 0};
  EXPECT_EQ(error_of(j), "path.path[12][1]: not a finite number");
}

class PathFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("tightfit-path-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  static std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  std::filesystem::path dir_;
};

TEST_F(PathFile, AtomicWriteCreatesAndReplacesWithoutLeavingTemporaries) {
  const std::string file = (dir_ / "out.json").string();
  write_file_atomically(file, "first");
  EXPECT_EQ(slurp(file), "first");
  EXPECT_EQ(listing(), std::vector<std::string>{"out.json"});
  write_file_atomically(file, std::string(1 << 20, 'x'));
  EXPECT_EQ(slurp(file), std::string(1 << 20, 'x'));
  write_file_atomically(file, "");
  EXPECT_EQ(slurp(file), "");
  EXPECT_EQ(listing(), std::vector<std::string>{"out.json"});
}

TEST_F(PathFile, AtomicWriteFailureThrowsAndLeavesNothing) {
  const std::string file = (dir_ / "no-such-folder" / "out.json").string();
  EXPECT_THROW(write_file_atomically(file, "x"), std::runtime_error);
  EXPECT_TRUE(listing().empty());
  // target is a folder: the rename fails, and the temporary is removed
  std::filesystem::create_directories(dir_ / "taken");
  std::filesystem::create_directories(dir_ / "taken" / "child");
  EXPECT_THROW(write_file_atomically((dir_ / "taken").string(), "x"), std::runtime_error);
  EXPECT_EQ(listing(), std::vector<std::string>{"taken"});
}

TEST_F(PathFile, LoadPathRoundTripsThroughAFile) {
  const PlanResult r = awkward_result();
  const std::string file = (dir_ / "p.json").string();
  write_file_atomically(file, path_to_json(r).dump(2));
  expect_bit_equal(load_path(file), r.path);
}

TEST_F(PathFile, LoadPathErrorsNameTheFile) {
  const std::string file = (dir_ / "bad.json").string();
  write_file_atomically(file, R"({"status": "solved", "path": [[0, 0, 0], [1, 2]]})");
  try {
    (void)load_path(file);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_PREFIX(e.what(), file + ": path.path[1]: expected [x, y, theta]");
  }
  write_file_atomically(file, R"({"path": [[0, 0, 0], [1e400, 2, 0]]})");
  try {
    (void)load_path(file);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_PREFIX(e.what(), file + ": path.path[1][0]: not a finite number");
  }
  write_file_atomically(file, R"({"path": [], "path": []})");
  EXPECT_THROW((void)load_path(file), SceneError);
  EXPECT_THROW((void)load_path((dir_ / "missing.json").string()), SceneError);
}

TEST(PathText, ANulByteOrTextAfterTheJsonValueIsRefusedWithItsOffset) {
  using namespace std::string_literals;
  const std::string text = R"({"path": [[0, 0, 0], [1, 2, 3]]})";
  const std::string n = std::to_string(text.size());
  auto error_of_text = [](const std::string& t) -> std::string {
    try {
      (void)parse_path_text(t);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of_text(text), "");
  EXPECT_EQ(parse_path_text(text).size(), 2u);
  EXPECT_EQ(error_of_text(text + "\0{\"path\": []}"s), "path: a NUL byte at offset " + n + " (JSON text has none)");
  EXPECT_EQ(error_of_text(text + "garbage"), "path: text after the JSON value at offset " + n);
  EXPECT_EQ(error_of_text(text + text), "path: text after the JSON value at offset " + n);
  EXPECT_EQ(error_of_text(text + "\n"), "");
  EXPECT_PREFIX(error_of_text(R"({"path": [[0, None, 0]]})"),
                "path.path[0][1]: not JSON (JSON's null is written null, in lower case): ");
}

TEST_F(PathFile, WriteOutputStreamsToADeviceAndWritesASymlinkThrough) {
  write_output("/dev/null", "x");  // a device is written to, never replaced
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  const std::string target = (dir_ / "target.json").string(), link = (dir_ / "link.json").string();
  std::filesystem::create_symlink("target.json", link);
  EXPECT_THROW(write_output(link, "x"), OutputError);  // its target is missing: refused, not replaced
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  write_output(target, "old");
  write_output(link, "through");
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(slurp(target), "through");
  EXPECT_EQ(output_kind(link), OutputKind::replace);
  EXPECT_EQ(output_kind("/dev/null"), OutputKind::stream);
  EXPECT_EQ(output_kind("-"), OutputKind::inherited);
  EXPECT_EQ(inherited_descriptor("/dev/fd/7"), 7);
  EXPECT_EQ(inherited_descriptor("/dev/fd/"), -1);
  EXPECT_EQ(inherited_descriptor("/dev/fd/7x"), -1);
  EXPECT_EQ(inherited_descriptor("/proc/self/fd/2"), 2);
  EXPECT_EQ(listing(), (std::vector<std::string>{"link.json", "target.json"}));
  // A full device: OutputError (a std::runtime_error), one line naming the file.
  try {
    write_output("/dev/full", "x");
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /dev/full: write: No space left on device");
  }
}

TEST_F(PathFile, PendingOutputsAppearTogetherOrNotAtAll) {
  const std::string a = (dir_ / "a.json").string(), b = (dir_ / "b.svg").string();
  {
    PendingOutput pa(a, "A");
    PendingOutput pb(b, "B");
    EXPECT_FALSE(std::filesystem::exists(a));  // not before commit()
    EXPECT_EQ(listing().size(), 2u);           // the two temporary files
    pa.commit();
    pb.commit();
  }
  EXPECT_EQ(slurp(a), "A");
  EXPECT_EQ(slurp(b), "B");
  {
    PendingOutput pa(a, "A2");
    EXPECT_THROW(PendingOutput("/dev/full", "B2"), OutputError);
  }  // pa is not committed: its temporary is removed, a.json keeps its content
  EXPECT_EQ(slurp(a), "A");
  EXPECT_EQ(listing(), (std::vector<std::string>{"a.json", "b.svg"}));
}

}  // namespace
}  // namespace tightfit
