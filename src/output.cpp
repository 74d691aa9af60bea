// Output files that never destroy anything (see output.hpp).
#include "tightfit/output.hpp"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace tightfit {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& file, const char* what, int err) {
  std::string m = "cannot write " + file;
  if (what != nullptr && *what != '\0') m += std::string(": ") + what;
  throw OutputError(m + ": " + std::strerror(err));
}

void write_all(int fd, std::string_view text, const std::string& file, const std::string& tmp) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      if (!tmp.empty()) {
        ::close(fd);
        ::unlink(tmp.c_str());
      }
      fail(file, "write", err);
    }
    done += static_cast<std::size_t>(n);
  }
}

std::string temporary_name(const std::string& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = fs::path(target).parent_path();
  // Short and fixed-length, so that a target name near NAME_MAX still gets a temporary file.
  const std::string name = ".tightfit-" + std::to_string(static_cast<long>(::getpid())) + "-" +
                           std::to_string(counter.fetch_add(1)) + ".tmp";
  return dir.empty() ? name : (dir / name).string();
}

}  // namespace

int inherited_descriptor(const std::string& file) {
  if (file == "-" || file == "/dev/stdout") return 1;
  if (file == "/dev/stderr") return 2;
  for (const std::string_view prefix : {std::string_view("/dev/fd/"), std::string_view("/proc/self/fd/")}) {
    if (!std::string_view(file).starts_with(prefix)) continue;
    const std::string_view digits = std::string_view(file).substr(prefix.size());
    int fd = -1;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), fd);
    if (ec == std::errc() && end == digits.data() + digits.size() && !digits.empty() && fd >= 0) return fd;
  }
  return -1;
}

std::string resolve_output(const std::string& file) {
  if (inherited_descriptor(file) >= 0) return file;
  struct stat st {};
  if (::lstat(file.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return file;
  std::error_code ec;
  const fs::path target = fs::canonical(file, ec);
  if (ec) throw OutputError("cannot write " + file + ": a symlink whose target cannot be resolved: " + ec.message());
  return target.string();
}

OutputKind output_kind(const std::string& file) {
  if (inherited_descriptor(file) >= 0) return OutputKind::inherited;
  struct stat st {};
  if (::stat(resolve_output(file).c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return OutputKind::stream;
  return OutputKind::replace;
}

PendingOutput::PendingOutput(const std::string& file, std::string_view text) : file_(file) {
  if (const int fd = inherited_descriptor(file); fd >= 0) {
    write_all(fd, text, file == "-" ? "standard output" : file, "");
    return;
  }
  std::string target = resolve_output(file);
  struct stat st {};
  const bool exists = ::stat(target.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode)) fail(file, "", EISDIR);
  if (exists && !S_ISREG(st.st_mode)) {
    // A device or a FIFO: written in place.  No O_CREAT (it exists) and no O_TRUNC (a device has
    // nothing to truncate; a FIFO waits here for its reader, as any writer would).
    const int fd = ::open(target.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) fail(file, "open", errno);
    try {
      write_all(fd, text, file, "");
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) fail(file, "close", errno);
    return;
  }
  // Everything that allocates comes before the temporary file exists or after it is gone, so that
  // running out of memory cannot leave it behind.
  std::string tmp = temporary_name(target);
  std::string dir = fs::path(target).parent_path().string();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(file, "", errno);
  // A replaced file keeps its permission bits; a new one gets 0666 less the umask, as any file.
  if (exists) (void)::fchmod(fd, st.st_mode & 07777);
  write_all(fd, text, file, tmp);
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(file, "fsync", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(file, "close", err);
  }
  target_ = std::move(target);  // moves: nothing allocated
  dir_ = std::move(dir);
  tmp_ = std::move(tmp);
}

PendingOutput::PendingOutput(PendingOutput&& other) noexcept
    : file_(std::move(other.file_)), target_(std::move(other.target_)), dir_(std::move(other.dir_)),
      tmp_(std::move(other.tmp_)) {
  other.tmp_.clear();
}

PendingOutput::~PendingOutput() {
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void PendingOutput::commit() {
  if (tmp_.empty()) return;
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    tmp_.clear();
    fail(file_, "rename", err);
  }
  tmp_.clear();
  // Make the rename durable too (best effort: not every file system lets a folder be fsync'ed).
  const int dfd = ::open(dir_.empty() ? "." : dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

void write_output(const std::string& file, std::string_view text) {
  PendingOutput out(file, text);
  out.commit();
}

}  // namespace tightfit
