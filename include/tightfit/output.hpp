// Writing an output file so that it never destroys anything: a regular file is replaced atomically,
// a symlink is written through (its target replaced, the link kept), and anything else that already
// exists -- a terminal, /dev/null, a FIFO, "-" for standard output -- is streamed to, never replaced
// by a regular file.  A write that fails leaves nothing behind (no temporary file, the old content of
// a regular file intact) and throws OutputError.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace tightfit {

/// An output could not be written: no space left, the file size limit (RLIMIT_FSIZE: the caller must
/// ignore SIGXFSZ for this to be an error rather than the end of the process), a name too long, no
/// permission, an I/O error.  The message is one line: "cannot write FILE: what: strerror".
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// How `file` would be written now (no side effects).
enum class OutputKind {
  inherited,        ///< "-", /dev/stdout, /dev/fd/N...: a descriptor the process holds (inherited_descriptor)
  stream,           ///< an existing non-regular file (device, FIFO): opened and written in place
  replace,          ///< a regular file or no file: a temporary file in the same folder, renamed over it
};

/// The file descriptor that `file` names and that the process already holds: 1 for "-" and
/// /dev/stdout, 2 for /dev/stderr, N for /dev/fd/N and /proc/self/fd/N; -1 for any other name.  Such
/// an output is written to that descriptor where it stands (a pipe, a terminal, or a file the shell
/// opened, perhaps for appending), never reopened or replaced.
int inherited_descriptor(const std::string& file);

/// Classifies `file` as write_output() would write it, after following symlinks.
/// Throws OutputError when `file` is a symlink whose target does not exist or cannot be resolved.
/// Complexity: a few system calls.
OutputKind output_kind(const std::string& file);

/// The file an output location finally names: `file` itself, or for a symlink (or a chain of them)
/// the canonical path of its target.  "-" stays "-".  Throws OutputError for a dangling symlink.
std::string resolve_output(const std::string& file);

/// One output, written in two steps so that several outputs of one command appear together.
/// The constructor writes `text` where it goes: a stream is written at once; a file that is to be
/// replaced gets a complete, flushed temporary file next to its target (named ".tightfit-PID-N.tmp"
/// in the same folder, so that the rename is atomic), which commit() renames over the target.  A
/// PendingOutput destroyed without commit() removes its temporary file.
/// Throws OutputError on any failure, after removing what it created.
class PendingOutput {
 public:
  PendingOutput(const std::string& file, std::string_view text);
  ~PendingOutput();
  PendingOutput(const PendingOutput&) = delete;
  PendingOutput& operator=(const PendingOutput&) = delete;
  PendingOutput(PendingOutput&& other) noexcept;
  PendingOutput& operator=(PendingOutput&&) = delete;

  /// Makes the output visible (renames the temporary file; nothing for a stream).  Idempotent.
  /// Throws OutputError if the rename fails (the temporary file is then removed).
  void commit();

 private:
  std::string file_;    ///< as the user named it (for messages)
  std::string target_;  ///< the file replaced (a symlink's target), empty for a stream
  std::string dir_;     ///< target_'s folder (empty: the current one), fsync'ed after the rename
  std::string tmp_;     ///< the temporary file, empty once renamed or removed
};

/// Writes `text` to `file` as PendingOutput does, then commits it.  Throws OutputError.
void write_output(const std::string& file, std::string_view text);

}  // namespace tightfit
