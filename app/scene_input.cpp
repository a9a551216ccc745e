#include "app/scene_input.hpp"

#include <fstream>
#include <iterator>

namespace drumdem {

std::string read_scene_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError("cannot open scene file '" + file.string() + "'");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (const auto& o : texts) out.push_back(parse_override(o));
  return out;
}

}  // namespace drumdem
