#include "integrators/settling.hpp"

#include "integrators/simulation.hpp"
#include "scene/derived.hpp"
#include "scene/initial_state.hpp"

namespace drumdem {

Grains starting_grains(const Scene& scene) { return settled(scene, initial_grains(scene)); }

Grains settled(const Scene& scene, Grains grains) {
  if (!scene.fill || scene.fill->settle <= 0) return grains;
  // The settling stage depends only on the fill, the contact law and the seed: it always uses
  // position leapfrog at settle_steps_per_collision steps per collision, whatever the run's own
  // scheme and dt, so that every point of a dt or scheme sweep starts from the same pile.
  // Static friction and rolling resistance are left out too: every friction model of a sweep
  // starts from the same pile (slip-only Coulomb), with its contact springs at zero.
  Scene settling = scene;
  settling.cohesion = {};
  settling.contact.friction_model = FrictionModel::coulomb_slip;
  settling.rolling = {};
  settling.drum->rpm = 0;
  settling.integrator.scheme = "position-leapfrog";
  settling.integrator.dt = derive(scene, grains).grain_grain.collision_time() / settle_steps_per_collision;
  settling.run.duration = scene.fill->settle;
  settling.run.fps = 1.0 / scene.fill->settle;
  settling.run.transient = 0;
  settling.run.checkpoint_every.reset();
  // Nor does it depend on run.sort_every: it never re-sorts (a fill is in spatial order, and a
  // pile settling in a stopped drum barely mixes it).
  settling.run.sort_every = 0;
  struct Discard : SimulationObserver {
    void frame(const Grains&, int, double) override {}
  } discard;
  const SimulationReport report = simulate(settling, grains, discard);
  if (report.fault) throw SceneError("fill.settle: the settling stage failed: " + report.fault->what);
  if (report.interrupted)
    throw SettlingInterrupted("interrupted while settling the fill (step " + std::to_string(report.steps) + " of " +
                              std::to_string(total_steps(settling)) + ")");
  return grains;
}

}  // namespace drumdem
