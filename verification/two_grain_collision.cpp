#include "verification/two_grain_collision.hpp"

#include <cmath>
#include <stdexcept>

#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"

namespace drumdem {

CollisionOutcome collide(const CollisionSetup& s) {
  const LinearContact contact = linear_contact(s.stiffness, s.restitution, s.mass / 2.0);
  const double dt = contact.collision_time() / s.steps_per_collision;
  // Start apart so that, on the exact trajectory, contact begins a fraction onset_phase into
  // the second step.
  const double lead_time = (1.0 + s.onset_phase) * dt;
  const double start_gap = s.approach_speed * lead_time;
  const double half = s.radius + start_gap / 2.0;

  Scene scene;
  scene.name = "two-grain collision";
  scene.gravity = 0.0;
  scene.contact.stiffness = s.stiffness;
  scene.contact.restitution = s.restitution;
  scene.integrator.scheme = s.scheme;
  scene.integrator.dt = dt;
  scene.grains = {{-half, 0, s.approach_speed / 2.0, 0, 0, s.radius, s.mass, 0.5},
                  {half, 0, -s.approach_speed / 2.0, 0, 0, s.radius, s.mass, 0.5}};
  Grains g = initial_grains(scene);

  CollisionOutcome out{};
  out.expected_restitution = contact.restitution();
  out.expected_duration = contact.collision_time();
  out.expected_peak_overlap = -contact.gap(contact.time_of_peak_overlap(), s.approach_speed);

  AnyIntegrator integrator = make_integrator(s.scheme);
  std::visit(
      [&](auto& scheme) {
        with_force_kernel(scene, [&](auto& kernel) {
          scheme.start(g, kernel, 0.0);
          bool touched = false;
          int in_contact = 0;
          const int limit = static_cast<int>(20 * s.steps_per_collision) + 100;
          for (int step = 1; step <= limit; ++step) {
            scheme.step(g, kernel, (step - 1) * dt, dt);
            const double gap = (g.x[1] - g.x[0]) - 2.0 * s.radius;
            if (gap < 0) {
              touched = true;
              ++in_contact;
              out.peak_overlap = std::max(out.peak_overlap, -gap);
            } else if (touched) {
              out.steps = step;
              break;
            }
          }
          if (!touched || out.steps == 0) throw std::runtime_error("collision did not complete");
          out.contact_duration = in_contact * dt;
          return 0;
        });
      },
      integrator);
  out.restitution = (g.vx[1] - g.vx[0]) / s.approach_speed;
  return out;
}

}  // namespace drumdem
