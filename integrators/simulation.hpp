#pragma once
// The time loop of a run: steps the scene's integrator over the scene's force kernel, hands
// frames and checkpoints to an observer, and stops at the first numerically wrong step (NaN, a
// grain leaving the drum, an overlap beyond the fault fraction, a grain whose kinetic energy
// outgrows what the scene can give it) with a diagnostic. A run can continue from a checkpoint
// bit for bit, and stops cleanly, with a last checkpoint, when request_stop() is called (from a
// signal handler: it only sets a lock-free atomic flag).
#include <cstdint>
#include <optional>
#include <string>

#include "core/grains.hpp"
#include "physics/contact_history.hpp"
#include "physics/overlap_record.hpp"
#include "scene/scene.hpp"

namespace drumdem {

struct StepFault {
  std::uint64_t step = 0;  // the step during which the fault appeared (1-based)
  double time = 0;         // s, at the end of that step
  int grain = -1;
  int partner = -1;  // another grain, -1 for the wall or none
  std::string what;  // the diagnostic, with a suggested dt
};

// The loop's whole state after a step: what a checkpoint holds besides the scene.
struct LoopState {
  const Grains& grains;
  const Accelerations& carried;  // the integrator's acceleration from the last step
  std::uint64_t step;            // steps completed
  double time;
  int frames_written;
  std::uint64_t force_evaluations;
  double wall_seconds;            // all sessions of this run together
  double energy_bound;            // the runaway bound, fixed by the state at t = 0
  const ContactHistory& history;  // the contacts' springs (empty without static friction)
  const OverlapRecord& largest_overlap;
};

// Where a resumed run picks up (read from a checkpoint; the grains are passed separately).
struct ResumeState {
  std::uint64_t step = 0;
  int frames_written = 0;
  std::uint64_t force_evaluations = 0;
  double wall_seconds = 0;
  double energy_bound = 0;
  Accelerations carried;
  ContactHistory history;
  OverlapRecord largest_overlap;
};

class SimulationObserver {
 public:
  virtual ~SimulationObserver() = default;
  virtual void frame(const Grains& grains, int frame, double time) = 0;
  // Called at step 0, after the frame of each frame step (or every run.checkpoint_every s),
  // every five minutes of wall time, at the last step, and when a stop was requested.
  virtual void checkpoint(const LoopState& /*state*/) {}
  // Called every few thousand steps; time and steps done so far.
  virtual void progress(double /*time*/, std::uint64_t /*step*/, std::uint64_t /*total*/) {}
};

struct SimulationReport {
  std::string integrator;
  std::string velocity_feeding;
  int force_evaluations_per_step = 0;
  std::uint64_t steps = 0;
  // The step this session's time loop went on from: 0 for a fresh run, the checkpoint's when
  // resumed (what proves a resume did not start over).
  std::uint64_t started_at_step = 0;
  std::uint64_t force_evaluations = 0;
  // Re-sorts into cell order that moved grains (run.sort_every), in this session of the time
  // loop (a resumed run counts from its resume).
  std::uint64_t grain_sorts = 0;
  int frames = 0;
  double wall_seconds = 0;
  double grain_steps_per_second = 0;
  bool interrupted = false;       // stopped by request_stop(), after a checkpoint
  OverlapRecord largest_overlap;  // over the whole run, resumed sessions included
  std::optional<StepFault> fault;
};

// Asks every running time loop to stop after its current step. Async-signal-safe.
void request_stop();
bool stop_requested();
void clear_stop_request();

// Frame k falls on step round(k / (fps dt)); a run has round(duration / dt) steps.
std::uint64_t total_steps(const Scene& scene);
std::uint64_t step_of_frame(const Scene& scene, int frame);
int frame_count(const Scene& scene);

// From t = 0, or, with resume, from the checkpointed step (grains then hold its state).
SimulationReport simulate(const Scene& scene, Grains& grains, SimulationObserver& observer,
                          const ResumeState* resume = nullptr);

// Specific kinetic energy (J/kg, translational + rotational) past which a grain is taken to be
// gaining energy from a numerical instability: runaway_energy_factor times the most the scene
// can legitimately give one grain (its starting kinetic and elastic energy, a fall across the
// drum, the wall's speed, six cohesive wells). A grain's energy can reach about twice that sum
// (fall and wall speed add up); the factor leaves a tenfold margin above it. In soft contacts
// the 20% overlap fault usually fires first; in stiff ones energy grows long before overlaps do.
inline constexpr double runaway_energy_factor = 20.0;
double runaway_energy_bound(const Scene& scene, const Grains& grains);

}  // namespace drumdem
