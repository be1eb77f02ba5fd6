// libFuzzer target for the scene parser: parse_scene on arbitrary bytes must either
// return a Scene or throw InputError — any other exception, a crash or a sanitizer report is a bug.
// A scene that parses must also survive its own round trip: resolved_yaml(scene) parses again to the
// same resolved text (the promise `peribeam run` makes for scene.resolved.yaml).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/kernel.hpp"
#include "core/scene.hpp"
#include "plugins/builtin.hpp"

namespace {

const peribeam::Registry& registry() {
  static const peribeam::Kernel kernel = [] {
    peribeam::Kernel k;
    peribeam::register_builtin_plugins(k.registry());
    return k;
  }();
  return kernel.registry();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  peribeam::Scene scene;
  try {
    scene = peribeam::parse_scene(text, "fuzz.yaml", {}, registry());
  } catch (const peribeam::InputError&) {
    return 0;  // rejected with a located message: the expected outcome for most inputs
  }
  const std::string resolved = peribeam::resolved_yaml(scene);
  try {
    const peribeam::Scene again = peribeam::parse_scene(resolved, "resolved.yaml", {}, registry());
    if (peribeam::resolved_yaml(again) != resolved) {
      std::fprintf(stderr, "resolved scene does not round-trip:\n%s\n", resolved.c_str());
      std::abort();
    }
  } catch (const peribeam::InputError& e) {
    std::fprintf(stderr, "resolved scene rejected: %s\n%s\n", e.what(), resolved.c_str());
    std::abort();
  }
  return 0;
}
