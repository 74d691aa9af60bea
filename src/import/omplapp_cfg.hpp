// The [problem] section of an OMPL.app problem config (an INI file: "[section]" lines, "key = value"
// lines, "#" or ";" comments), with the line of every key for the messages.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace tightfit::import_detail {

struct CfgEntry {
  std::string value;  ///< trimmed
  int line = 0;       ///< 1-based line in the file
};

class ProblemCfg {
 public:
  ProblemCfg(std::string file, std::map<std::string, CfgEntry> keys) : file_(std::move(file)), keys_(std::move(keys)) {}

  const std::string& file() const { return file_; }
  bool has(const std::string& key) const { return keys_.count(key) != 0; }
  /// The value of `key`, or `fallback` when it is absent or empty.
  std::string value_or(const std::string& key, const std::string& fallback) const;
  /// The line of `key`, 0 when absent.
  int line_of(const std::string& key) const;
  /// The value of `key`; SceneError "FILE: [problem]: missing key \"KEY\"" when absent or empty.
  const std::string& text(const std::string& key) const;
  /// The value of `key` as a finite number; SceneError "FILE:LINE: [problem] KEY: ..." otherwise.
  double number(const std::string& key) const;
  /// "FILE:LINE: [problem] KEY: " -- the prefix of a message about the value of `key`.
  std::string where(const std::string& key) const;

 private:
  std::string file_;
  std::map<std::string, CfgEntry> keys_;
};

/// Reads `cfg` and returns its [problem] section.  Throws SceneError (one line, naming the file and
/// the line) when the file cannot be read, exceeds SceneLimits::max_file_bytes, has a line that is
/// neither a section, a comment nor "key = value", has no [problem] section, or repeats a key of
/// [problem] (the other sections -- [benchmark], [planner] -- are OMPL.app's and may repeat keys).
/// O(size of the file).
ProblemCfg read_problem_cfg(const std::filesystem::path& cfg);

}  // namespace tightfit::import_detail
