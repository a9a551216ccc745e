#pragma once
// The settling stage that a generated fill goes through before t = 0 (fill.settle).
#include <stdexcept>

#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

// The grains a run starts from: initial_grains(scene), then, for a fill with settle > 0, that
// many seconds in the stopped drum without cohesion, rolling resistance or static friction (the
// slip-only Coulomb law at the scene's mu, so every friction model starts from one pile; position leapfrog at
// t_c / settle_steps_per_collision, independent of the run's scheme and dt), velocities kept.
// Throws SceneError if the settling itself faults, and SettlingInterrupted when a stop was
// requested (request_stop) before it finished: a half-settled pile is never handed back.
inline constexpr double settle_steps_per_collision = 64.0;
Grains starting_grains(const Scene& scene);
// The settling stage alone, on the scene's initial grains (a no-op without fill.settle).
Grains settled(const Scene& scene, Grains initial);

struct SettlingInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace drumdem
