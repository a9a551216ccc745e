#pragma once
// Reading what a run is given: the scene file's text (the --set overrides are parsed by
// parse_overrides, scene/scene.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace drumdem {

// The file's bytes (at most the scene size limit and one more, for the parser to refuse a larger
// file by its size); throws SceneError naming the file when it cannot be opened.
std::string read_scene_text(const std::filesystem::path& file);

}  // namespace drumdem
