// libFuzzer target: the scene loader.  Any input may be rejected with SceneError (one line, naming the
// field); any other exception, a crash or a sanitizer report is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "tightfit/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tightfit::Scene scene = tightfit::parse_scene_text(text);
    (void)tightfit::scene_to_json(scene);
  } catch (const tightfit::SceneError&) {
    // rejected input: the documented outcome
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_scene: finding: exception other than SceneError: %s\n", e.what());
    std::abort();
  }
  return 0;
}
