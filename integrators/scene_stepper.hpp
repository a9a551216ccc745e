#pragma once
// A scene's integrator driving the scene's force kernel, behind one interface that is not a
// template: make_scene_stepper picks both from the scene once, and the run's time loop, the
// verification's drive and the two-grain collision step through it (the reference solvers, the
// benchmark and the kernel's own tests still visit the kernel themselves). The schemes x contact
// laws it composes (6 x 24) are compiled once, one translation unit per scheme
// (integrators/scene_steppers/), instead of again in each of those loops: each had instantiated
// all 144, 4-5 minutes of the build's CPU each (README, Tests: the CI's time). A virtual call per
// step costs nothing beside the step it makes (tens of microseconds for a thousand grains).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

#include "core/grain_order.hpp"
#include "core/grains.hpp"
#include "physics/contact_fault.hpp"
#include "physics/contact_history.hpp"
#include "physics/overlap_record.hpp"
#include "scene/scene.hpp"

namespace drumdem {

// Kinetic energy per unit mass, spin included, J/kg.
inline double specific_kinetic_energy(const Grains& g, std::size_t i) {
  return 0.5 * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.inertia[i] * g.inverse_mass[i] * g.omega[i] * g.omega[i]);
}

// The bounds of the run's check of each grain at the end of a step: the drum's radius squared and
// the runaway kinetic energy. The defaults, infinite, flag a grain whose state is not finite (or
// whose r^2 or energy overflows): a step taken without the run's check (the verification cases),
// whose count is not read.
struct GrainBounds {
  double radius_squared = std::numeric_limits<double>::infinity();  // m^2
  double energy_bound = std::numeric_limits<double>::infinity();    // J/kg
};

// The run's check of a grain at the end of each step: its state is not finite, it left the drum,
// or its kinetic energy passed the runaway bound (a NaN fails both comparisons). The schemes run
// it on each grain in the pass that ends their step (the two predicted leapfrogs in a pass of its
// own, after their last update).
struct LeftOrRanAway {
  const Grains& grains;
  GrainBounds bounds;
  bool operator()(std::size_t i) const {
    const double r2 = grains.x[i] * grains.x[i] + grains.y[i] * grains.y[i];
    return !(r2 < bounds.radius_squared) | !(specific_kinetic_energy(grains, i) < bounds.energy_bound);
  }
};

// What the scheme declares of itself (integrators/*.hpp), for the run's report.
struct SchemeFacts {
  const char* name;
  const char* velocity_feeding;
  int force_evaluations_per_step;
  int force_evaluations_at_start;
};

class SceneStepper {
 public:
  virtual ~SceneStepper() = default;
  virtual const SchemeFacts& scheme() const = 0;

  // The scheme's start (the evaluations before its first step) and one step from t to t + dt,
  // which returns how many of the grains LeftOrRanAway{g, bounds} flagged at its end.
  virtual void start(Grains& g, double t) = 0;
  virtual std::size_t step(Grains& g, double t, double dt, const GrainBounds& bounds) = 0;
  // The accelerations the scheme carries from one step into the next (a checkpoint holds them).
  virtual Accelerations& carried() = 0;

  // The kernel's state that outlives a step, and what it met (physics/force_kernel.hpp).
  virtual std::uint64_t evaluations() const = 0;
  virtual const std::optional<ContactFault>& fault() const = 0;
  virtual double overlap_fault_fraction() const = 0;
  virtual const OverlapRecord& largest_overlap() const = 0;
  virtual void carry_largest_overlap(const OverlapRecord& r) = 0;
  virtual ContactHistory history() const = 0;
  virtual void restore_history(const ContactHistory& h, std::size_t grains, std::uint64_t steps_done) = 0;
  virtual GrainOrder cell_order(const Grains& g) const = 0;
  virtual void grains_reordered(const GrainOrder& order) = 0;
};

// Throws SceneError for an unknown integrator.scheme (make_integrator).
std::unique_ptr<SceneStepper> make_scene_stepper(const Scene& scene);

// The stepper of one scheme over the kernel the scene calls for; defined in
// integrators/scene_stepper_of.hpp and compiled once per scheme in integrators/scene_steppers/.
template <class Scheme>
std::unique_ptr<SceneStepper> scene_stepper_of(const Scene& scene);

}  // namespace drumdem
