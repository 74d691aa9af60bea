// libFuzzer target: the CLI's argument handling (app/command_line.cpp): the input, split at newlines,
// is the argument vector after "tightfit"; it is parsed by CLI11 as `tightfit` parses it, and the
// files it names go through the checks made before any work (check_command_outputs).  Accepted
// outcomes: CLI::ParseError (a bad command line, --help, --version), UsageError (exit 2) and
// OutputError (exit 4); anything else, a crash or a sanitizer report is a finding.  No command is run:
// the checks only stat files and folders, and the target works in a fresh temporary folder of its own,
// so that relative names land there; it fails the run if a file ever appears in that folder.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

#include "command_line.hpp"
#include "tightfit/output.hpp"

namespace {

std::filesystem::path g_dir;

bool folder_is_empty() { return std::filesystem::directory_iterator(g_dir) == std::filesystem::directory_iterator(); }

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  char name[] = "/tmp/tightfit-fuzz-cli-XXXXXX";
  if (::mkdtemp(name) == nullptr || ::chdir(name) != 0) {
    std::perror("fuzz_cli: temporary folder");
    std::abort();
  }
  g_dir = name;
  std::atexit([] { ::rmdir(g_dir.c_str()); });  // empty, or a finding was reported
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args{"tightfit"};
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (!rest.empty() && args.size() < 24) {
    const std::size_t nl = rest.find('\n');
    args.emplace_back(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
  }
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    const auto cl = tightfit::cli::make_command_line("fuzz");
    try {
      cl->app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError&) {
      return 0;  // a bad command line (exit 2), or --help / --version (exit 0)
    }
    tightfit::cli::check_command_outputs(*cl);
  } catch (const tightfit::cli::UsageError&) {
  } catch (const tightfit::OutputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_cli: finding: unexpected exception: %s\n", e.what());
    std::abort();
  }
  if (!folder_is_empty()) {
    std::fprintf(stderr, "fuzz_cli: finding: the argument checks created a file\n");
    std::abort();
  }
  return 0;
}
