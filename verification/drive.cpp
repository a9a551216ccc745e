#include "verification/drive.hpp"

#include "integrators/scene_stepper.hpp"

namespace drumdem {

void drive(const Scene& scene, Grains& grains, long steps, const AfterStep& after_step, double lead_fraction,
           const AtEnd& at_end) {
  const std::unique_ptr<SceneStepper> stepper = make_scene_stepper(scene);
  const GrainBounds finite_only;  // the run's check without its bounds; its count is not read
  const double dt = scene.integrator.dt;
  const double lead = lead_fraction * dt;
  stepper->start(grains, 0.0);
  if (lead > 0) stepper->step(grains, 0.0, lead, finite_only);
  for (long step = 1; step <= steps; ++step) {
    stepper->step(grains, lead + static_cast<double>(step - 1) * dt, dt, finite_only);
    if (!after_step(step, grains)) break;
  }
  if (at_end) at_end(stepper->history());
}

}  // namespace drumdem
