// The path file: the planner's answer as JSON (a fixed contract, extended only compatibly).
//   { "status": "solved" | "no_path" | "limit" | "invalid_start" | "invalid_goal",
//     "reason": "...", "path": [[x, y, theta], ...],
//     "stats": { "opened_nodes": N, "closed_nodes": N, "steps": N, "cells": N, "lps": N, "time_s": T, ... } }
#pragma once

#include <nlohmann/json.hpp>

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

/// Writes `text` to `file` with write_output() (output.hpp): a regular file is replaced atomically (a
/// temporary file in the same folder, flushed, then renamed over the target, so that a reader never
/// sees half a file), a symlink's target is replaced and the link kept, a device or FIFO is streamed
/// to.  Throws OutputError (a std::runtime_error) on failure, leaving nothing behind.
void write_file_atomically(const std::string& file, const std::string& text);

}  // namespace tightfit
