#pragma once
// The time loop of a run: steps the scene's integrator over the scene's force kernel, hands
// frames to an observer at the scene's fps, and stops at the first numerically wrong step
// (NaN, a grain leaving the drum, an overlap beyond the fault fraction) with a diagnostic.
#include <cstdint>
#include <optional>
#include <string>

#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

struct StepFault {
  std::uint64_t step = 0;  // the step during which the fault appeared (1-based)
  double time = 0;         // s, at the end of that step
  int grain = -1;
  int partner = -1;        // another grain, -1 for the wall or none
  std::string what;        // the diagnostic, with a suggested dt
};

class SimulationObserver {
 public:
  virtual ~SimulationObserver() = default;
  virtual void frame(const Grains& grains, int frame, double time) = 0;
  // Called every few thousand steps; time and steps done so far.
  virtual void progress(double /*time*/, std::uint64_t /*step*/, std::uint64_t /*total*/) {}
};

struct SimulationReport {
  std::string integrator;
  std::string velocity_feeding;
  int force_evaluations_per_step = 0;
  std::uint64_t steps = 0;
  std::uint64_t force_evaluations = 0;
  int frames = 0;
  double wall_seconds = 0;
  double grain_steps_per_second = 0;
  std::optional<StepFault> fault;
};

// Frame k falls on step round(k / (fps dt)); a run has round(duration / dt) steps.
std::uint64_t total_steps(const Scene& scene);
std::uint64_t step_of_frame(const Scene& scene, int frame);
int frame_count(const Scene& scene);

SimulationReport simulate(const Scene& scene, Grains& grains, SimulationObserver& observer);

// The grains a run starts from: initial_grains(scene), then, for a fill with settle > 0, that
// many seconds in the stopped drum without cohesion (same contact law and integrator),
// velocities kept. Throws SceneError if the settling itself faults.
Grains starting_grains(const Scene& scene);

}  // namespace drumdem
