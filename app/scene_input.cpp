#include "app/scene_input.hpp"

#include <utility>

#include "scene/toml_text.hpp"

namespace drumdem {

std::string read_scene_text(const std::filesystem::path& file) {
  auto text = read_toml_file(file, scene_toml_limits.max_bytes);  // a larger file is refused by its size
  if (!text) throw SceneError("cannot open scene file '" + file.string() + "'");
  return std::move(*text);
}

}  // namespace drumdem
