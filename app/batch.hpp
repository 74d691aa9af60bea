// `tightfit batch LIST -o RESULTS.jsonl [--jobs N] [--paths-dir DIR] [--time-limit S] [--max-nodes N]`:
// many scenes planned by one process, each with a planner of its own, N at a time.
//
// LIST: one entry a line; blank lines and lines starting with '#' are skipped.  A line starting with
// '{' is a scene (JSONL), any other a scene file's path (relative to the current folder).
// RESULTS: one JSON object a line per entry, in the order the scenes finish:
//   {"line": N, "scene": "FILE" or "LIST:N", "name": "...", "status": "...", "reason": "...",
//    "stats": {...}, "path_file": "DIR/N-NAME.json" or null, "error": "..." (bad_input and
//    internal_error only)}
// status is the path file's (solved, no_path, limit, invalid_start, invalid_goal), or "bad_input"
// (the scene or its settings refused, with the CLI's one-line message in "error"), or
// "internal_error".  Each line is appended whole and fsync'ed before the next, so an interrupted run
// leaves complete lines and at most one torn last line; a rerun of the same command keeps the
// complete lines (their entries are not planned again), drops a torn last line and plans the rest.
// Path files (the `plan -o` contract) are written atomically before their line.
// Exit status: 0 when every entry has its line, whatever the statuses; 1 when a signal (SIGINT,
// SIGTERM) stopped the run early (the scenes it interrupted get no line: a rerun plans them); 2 bad
// input (flags, an unreadable list, a results line that is not JSON in the middle of the file);
// 4 the results or a path file could not be written.  A summary line goes to stderr at the end.
#pragma once

#include "command_line.hpp"

namespace tightfit::cli {

/// Runs the batch; returns the exit status.  Throws UsageError (exit 2) and OutputError (exit 4).
int run_batch(const BatchArgs& args);

}  // namespace tightfit::cli
