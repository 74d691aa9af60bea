// The independent path checker (tests/oracle/validate_batch.py, on Debian's python3-shapely) as the
// tests' differential oracle: many (scene file, path file) pairs in one Python process, since
// importing numpy and shapely is most of a single call's cost.  Needs the TIGHTFIT_PYTHON and
// TIGHTFIT_SOURCE_DIR definitions of the test targets (tests/CMakeLists.txt).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <sys/wait.h>
#include <utility>
#include <vector>

namespace tightfit_test {

/// One (exit code, one-line JSON summary) per pair, in order: 0 valid, 1 invalid, 2 bad input, as
/// tests/oracle/validate_path.py exits.  The checker's output goes to `out_file`.
inline std::vector<std::pair<int, std::string>> independent_checker(
    const std::vector<std::pair<std::string, std::string>>& pairs, const std::string& out_file) {
  std::string cmd = std::string(TIGHTFIT_PYTHON) + " " + TIGHTFIT_SOURCE_DIR + "/tests/oracle/validate_batch.py";
  for (const auto& [scene, path] : pairs) cmd += " " + scene + " " + path;
  cmd += " > " + out_file + " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(rc)) << cmd;
  std::vector<std::pair<int, std::string>> verdicts;
  std::ifstream in(out_file);
  for (std::string line; std::getline(in, line);) {
    const std::size_t tab = line.find('\t');
    if (tab == std::string::npos) {
      ADD_FAILURE() << "oracle output: " << line;
      continue;
    }
    verdicts.emplace_back(std::stoi(line.substr(0, tab)), line.substr(tab + 1));
  }
  return verdicts;
}

/// Expects the checker to accept every pair: one verdict per pair, each 0.
inline void expect_independent_checker_accepts(const std::vector<std::pair<std::string, std::string>>& pairs,
                                               const std::string& out_file) {
  const auto verdicts = independent_checker(pairs, out_file);
  ASSERT_EQ(verdicts.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    EXPECT_EQ(verdicts[i].first, 0) << pairs[i].second << ": the independent checker rejects the path: "
                                    << verdicts[i].second;
}

}  // namespace tightfit_test
