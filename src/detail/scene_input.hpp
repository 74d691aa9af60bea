// Input checks shared by every reader of a user's file (scene.cpp defines them; path.cpp and the
// OMPL.app importer use them), so that every bad input gets the same one-line message naming the
// file, the JSON path or the value at fault.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace tightfit::detail {

class StopPoll;  // detail/stop_poll.hpp

/// One line describing a JSON value for an error message ("a string", "an array of 2", ...).
std::string describe(const nlohmann::json& v);
/// The number at `path`; SceneError naming `path` when it is not a finite number.
double get_number(const nlohmann::json& v, const std::string& path);
/// The checks of parse_json_checked without building a DOM (a reader streams the text afterwards):
/// syntax, nesting, a NUL byte or text after the JSON value (with its offset); ticks `poll` (may be
/// null) once per value, so that a Termination bounds it.
void check_json_text(std::string_view text, const std::string& root, StopPoll* poll);
/// Parses `text` as JSON; SceneError "<root>: ..." with the line and column on a syntax error, or naming
/// the offset of a NUL byte or of text after the JSON value.  Out of memory, the partial document is
/// dismantled and std::bad_alloc rethrown.
nlohmann::json parse_json_checked(std::string_view text, const std::string& root);
/// Empties `j` from the leaves up, allocating nothing, so that destroying it cannot throw
/// std::bad_alloc through nlohmann's destructor (which allocates to flatten a non-empty container).
/// Recursive: depth = the nesting of `j` (parse_json_checked bounds it at 64).
void dismantle(nlohmann::json& j) noexcept;
/// dismantle() on scope exit, normal or by an exception.
struct DismantleOnExit {
  nlohmann::json& j;
  ~DismantleOnExit() { dismantle(j); }
};
/// Checks that `file` names a readable, non-directory file within SceneLimits::max_file_bytes;
/// SceneError "<file>: ..." otherwise.
void check_input_file(const std::string& file);
/// Reads a whole file after check_input_file; SceneError "<file>: ..." when it cannot be read, is too
/// big or is empty.  Asks `poll` (may be null) every 64 KiB: throws Stopped.
std::string read_text_file(const std::string& file, StopPoll* poll = nullptr);
/// The shortest decimal form of v that reads back as v.
std::string format_number(double v);

}  // namespace tightfit::detail
