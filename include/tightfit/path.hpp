// The path file: the planner's answer as JSON (a fixed contract, extended only compatibly).
//   { "status": "solved" | "no_path" | "limit" | "invalid_start" | "invalid_goal",
//     "reason": "...", "path": [[x, y, theta], ...],
//     "stats": { "opened_nodes": N, "closed_nodes": N, "steps": N, "cells": N, "lps": N, "time_s": T, ... } }
#pragma once

#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tightfit/output.hpp"
#include "tightfit/planner.hpp"

namespace tightfit {

nlohmann::json path_to_json(const PlanResult& result);
/// Reads the "path" array of a path file; throws SceneError naming the entry at fault.
std::vector<Pose> parse_path(const nlohmann::json& j);
/// Reads path-file text with the checks every input file gets (size, UTF-8, nesting, duplicate keys,
/// syntax, no NUL byte or text after the JSON value), then parse_path; throws SceneError ("path...: ...")
/// naming the entry or offset at fault.  Linear in the text's size.
std::vector<Pose> parse_path_text(std::string_view text);
/// parse_path_text on the file's content; SceneError messages start with the file's name.
std::vector<Pose> load_path(const std::string& file);

/// A path as OMPL writes it (ompl::geometric::PathGeometric::printAsMatrix for an SE2 state space):
/// one state "x y theta" per line, numbers separated by blanks, blank lines ignored.  OMPL joins two
/// states with its own interpolation, theta the short way round (SO2StateSpace::interpolate).
struct OmplPath {
  std::vector<Pose> states;  ///< as written (theta as in the file, typically in [-pi, pi])
  /// The most significant digits of any number in the file: the precision it was written with
  /// (OMPL's default stream precision gives 6; `plan --format ompl` writes 17).
  int digits = 0;
};

/// True when `text` is a JSON path file rather than an OMPL path: its first non-blank character is
/// '{' or '['.  O(length of the leading blanks).
bool is_json_text(std::string_view text);
/// Reads OMPL path text; throws SceneError "path line N: ..." for a line that is not three finite
/// numbers, or for text without a state.  Linear in the text's size.
OmplPath parse_ompl_path_text(std::string_view text);
/// OMPL's motion between consecutive states as tightfit's linear interpolation: each theta is moved
/// by a multiple of 2 pi so that every step turns the short way round (|dtheta| <= pi; at exactly pi,
/// as OMPL, the direct difference).  The first state is kept.  Same poses, same motions.  O(n).
std::vector<Pose> short_way_round(std::span<const Pose> states);
/// The path in OMPL's format with `digits` significant digits (17: every double reads back exactly).
/// A step of the path that turns by more than pi is split into equal steps of at most pi, so that
/// OMPL's short-way interpolation follows the same motion.  O(n).
/// Precondition: 1 <= digits <= 17.
std::string format_ompl_path(std::span<const Pose> path, int digits = 17);

/// A path file of either format, told apart by its content (is_json_text).
struct PathFile {
  /// The poses, joined by tightfit's linear interpolation: an OMPL path's thetas are made to turn
  /// the short way round (short_way_round), so that the motions are OMPL's.
  std::vector<Pose> poses;
  bool ompl = false;  ///< the file was in OMPL's format
  int digits = 0;     ///< OMPL: OmplPath::digits; JSON: 0 (numbers round-trip exactly)
};
/// A JSON path (parse_path_text) or an OMPL path (parse_ompl_path_text), told apart by is_json_text.
/// Throws SceneError ("path...: ..." or "path line N: ...").  Linear in the text's size.
PathFile parse_path_file_text(std::string_view text);
/// parse_path_file_text on the content of `file` (a name, not "-": the caller reads standard input
/// itself, as `tightfit validate SCENE -` does).  SceneError messages start with the file's name.
/// Linear in the file's size.
PathFile load_path_file(const std::string& file);

/// Writes `text` to `file` with write_output() (output.hpp): a regular file is replaced atomically (a
/// temporary file in the same folder, flushed, then renamed over the target, so that a reader never
/// sees half a file), a symlink's target is replaced and the link kept, a device or FIFO is streamed
/// to.  Throws OutputError (a std::runtime_error) on failure, leaving nothing behind.
void write_file_atomically(const std::string& file, const std::string& text);

}  // namespace tightfit
