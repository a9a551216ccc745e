#pragma once
// What `drumdem run --resume DIR` continues from: the checkpoint, and the scene it is resumed
// with, reconciled with the checkpoint's own. A resume may only extend a run (run.duration,
// run.transient, run.checkpoint_every); any other difference is refused, naming each key.
#include <filesystem>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "scene/scene.hpp"

namespace drumdem {

struct ResumePoint {
  Checkpoint checkpoint;
  Scene scene;  // the scene the run goes on with
  std::string scene_text, scene_origin;
  std::vector<std::string> overrides;
};

// The checkpoint in dir, with the scene file given (empty: the checkpoint's own scene, plus
// the overrides given). Throws SceneError when the checkpoint is unreadable, the scene differs
// or the new duration ends before the checkpoint.
ResumePoint resume_point(const std::filesystem::path& dir, const std::filesystem::path& scene_file,
                         const std::vector<std::string>& overrides);

// "key is B now, A in the checkpoint; ..." for every key that differs and may not change on a
// resume (empty when none does).
std::string scene_changes(const Scene& before, const Scene& now);

}  // namespace drumdem
