#include "app/resume.hpp"

#include <map>

#include <nlohmann/json.hpp>

#include "app/scene_input.hpp"
#include "integrators/simulation.hpp"
#include "io/frame_writer.hpp"
#include "scene/scene_json.hpp"

namespace drumdem {

namespace {

// Every scene value as "key" -> text, explicit grains included, for naming what changed.
void flatten(const nlohmann::ordered_json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else {
    out[prefix] = j.dump();
  }
}

std::map<std::string, std::string> scene_values(const Scene& scene) {
  std::map<std::string, std::string> values;
  flatten(scene_to_json(scene), "", values);
  for (std::size_t i = 0; i < scene.grains.size(); ++i) {
    const ExplicitGrain& g = scene.grains[i];
    const std::string key = "grains[" + std::to_string(i) + "].";
    const std::pair<const char*, double> fields[] = {
        {"x", g.x},         {"y", g.y},           {"vx", g.vx},     {"vy", g.vy},
        {"omega", g.omega}, {"radius", g.radius}, {"mass", g.mass}, {"inertia_factor", g.inertia_factor}};
    for (const auto& [name, value] : fields) values[key + name] = exact_text(value);
  }
  return values;
}

// Keys a resume may change: they do not alter the trajectory up to the checkpoint.
bool may_change_on_resume(const std::string& key) {
  return key == "run.duration" || key == "run.checkpoint_every" || key == "run.transient";
}

}  // namespace

std::string scene_changes(const Scene& before, const Scene& now) {
  const auto a = scene_values(before), b = scene_values(now);
  std::string changes;
  auto add = [&](const std::string& key, const std::string& was, const std::string& is) {
    if (may_change_on_resume(key)) return;
    if (!changes.empty()) changes += "; ";
    changes += key + " is " + is + " now, " + was + " in the checkpoint";
  };
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end())
      add(key, value, "absent");
    else if (it->second != value)
      add(key, value, it->second);
  }
  for (const auto& [key, value] : b)
    if (!a.count(key)) add(key, "absent", value);
  return changes;
}

ResumePoint resume_point(const std::filesystem::path& dir, const std::filesystem::path& scene_file,
                         const std::vector<std::string>& overrides) {
  ResumePoint r;
  try {
    r.checkpoint = read_checkpoint(checkpoint_path(dir));
  } catch (const CheckpointError& e) {
    throw SceneError(std::string("--resume: ") + e.what());
  }
  const Checkpoint& checkpoint = r.checkpoint;
  Scene stored =
      load_scene_from_string(checkpoint.scene_toml, parse_overrides(checkpoint.overrides), checkpoint.scene_origin);
  if (checkpoint.format_version < 4) stored.run.sort_every = 0;
  if (scene_file.empty()) {
    r.scene_text = checkpoint.scene_toml;
    r.scene_origin = checkpoint.scene_origin;
    r.overrides = checkpoint.overrides;
    r.overrides.insert(r.overrides.end(), overrides.begin(), overrides.end());
  } else {
    r.scene_text = read_scene_text(scene_file);
    r.scene_origin = scene_file.string();
    r.overrides = overrides;
  }
  r.scene = load_scene_from_string(r.scene_text, parse_overrides(r.overrides), r.scene_origin);
  // A run from before grains were re-sorted (checkpoint format 3 or older) goes on as it began,
  // in fill order.
  if (checkpoint.format_version < 4) r.scene.run.sort_every = 0;
  const std::string changes = scene_changes(stored, r.scene);
  if (!changes.empty())
    throw SceneError("--resume " + dir.string() + ": the scene differs from the checkpoint's: " + changes +
                     "; resume with the scene the run started with (only run.duration, run.transient and "
                     "run.checkpoint_every may change), or start a new run elsewhere");
  if (checkpoint.step > total_steps(r.scene))
    throw SceneError("--resume: run.duration = " + exact_text(r.scene.run.duration) +
                     " s ends before the checkpoint (t = " + exact_text(checkpoint.time) +
                     " s); allowed: >= " + exact_text(checkpoint.time));
  return r;
}

}  // namespace drumdem
