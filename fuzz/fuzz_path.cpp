// libFuzzer target: the path file reader (parse_path_text, what `tightfit validate` reads).  Any input
// may be rejected with SceneError (one line, naming the entry or offset); any other exception, a crash
// or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "tightfit/path.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const std::vector<tightfit::Pose> path = tightfit::parse_path_text(text);
    (void)path;
  } catch (const tightfit::SceneError& e) {
    // rejected input: the documented outcome, one line
    if (std::string(e.what()).find('\n') != std::string::npos) {
      std::fprintf(stderr, "fuzz_path: finding: a message of more than one line: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_path: finding: exception other than SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
