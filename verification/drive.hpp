#pragma once
// Steps a scene's grains with the scene's integrator and force kernel (the production ones),
// calling after_step(step, grains) after each step; it returns false to stop early. With
// lead_fraction > 0, one step of lead_fraction * dt comes first (shifting the step grid
// against the events of the trajectory), then the `steps` full steps. at_end(kernel), if given,
// is called after the last step (to read the contact state the kernel holds).
#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"

namespace drumdem {

struct NothingAtEnd {
  template <class Kernel>
  void operator()(const Kernel&) const {}
};

template <class AfterStep, class AtEnd = NothingAtEnd>
void drive(const Scene& scene, Grains& grains, long steps, AfterStep&& after_step, double lead_fraction = 0.0,
           AtEnd&& at_end = {}) {
  AnyIntegrator integrator = make_integrator(scene.integrator.scheme);
  std::visit(
      [&](auto& scheme) {
        with_force_kernel(scene, [&](auto& kernel) {
          const double dt = scene.integrator.dt;
          const double lead = lead_fraction * dt;
          scheme.start(grains, kernel, 0.0);
          if (lead > 0) scheme.step(grains, kernel, 0.0, lead);
          for (long step = 1; step <= steps; ++step) {
            scheme.step(grains, kernel, lead + static_cast<double>(step - 1) * dt, dt);
            if (!after_step(step, grains)) break;
          }
          at_end(kernel);
          return 0;
        });
      },
      integrator);
}

}  // namespace drumdem
