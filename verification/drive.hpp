#pragma once
// Steps a scene's grains with the scene's integrator and force kernel (the production ones),
// calling after_step(step, grains) after each step; it returns false to stop early.
#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"

namespace drumdem {

template <class AfterStep>
void drive(const Scene& scene, Grains& grains, long steps, AfterStep&& after_step) {
  AnyIntegrator integrator = make_integrator(scene.integrator.scheme);
  std::visit(
      [&](auto& scheme) {
        with_force_kernel(scene, [&](auto& kernel) {
          const double dt = scene.integrator.dt;
          scheme.start(grains, kernel, 0.0);
          for (long step = 1; step <= steps; ++step) {
            scheme.step(grains, kernel, static_cast<double>(step - 1) * dt, dt);
            if (!after_step(step, grains)) break;
          }
          return 0;
        });
      },
      integrator);
}

}  // namespace drumdem
