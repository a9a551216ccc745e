#include "verification/drive.hpp"

#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"

namespace drumdem {

void drive(const Scene& scene, Grains& grains, long steps, const AfterStep& after_step, double lead_fraction,
           const AtEnd& at_end) {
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
          if (at_end) at_end(kernel.history());
          return 0;
        });
      },
      integrator);
}

}  // namespace drumdem
