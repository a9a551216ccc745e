#pragma once
// The resolved scene as JSON (every value after overrides, with stiffness and dt resolved),
// for run manifests. Explicit grains are summarised by their count.
#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace drumdem {

nlohmann::ordered_json scene_to_json(const Scene& scene);

}  // namespace drumdem
