// libFuzzer target: the scene parser and validator (load_scene_from_string), then, for scenes it
// accepts with a modest grain count, the grain placement. Refusals (SceneError) are the expected
// outcome of hostile input; anything else escaping, a crash, a sanitizer report or a timeout is
// a bug. Build and run: scripts/fuzz.sh SECONDS.
#include <cstddef>
#include <cstdint>
#include <string>

#include "scene/initial_state.hpp"
#include "scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const drumdem::Scene scene = drumdem::load_scene_from_string(text, {}, "fuzz.toml");
    const std::size_t count = scene.fill ? static_cast<std::size_t>(scene.fill->count) : scene.grains.size();
    if (count <= 2000) drumdem::initial_grains(scene);
  } catch (const drumdem::SceneError&) {
  }
  return 0;
}
