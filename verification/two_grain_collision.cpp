#include "verification/two_grain_collision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "integrators/scene_stepper.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"

namespace drumdem {

CollisionOutcome collide(const CollisionSetup& s) {
  const LinearContact contact = linear_contact(s.stiffness, s.restitution, s.mass / 2.0);
  CollisionOutcome out;
  out.dt = s.dt > 0 ? s.dt : contact.collision_time() / s.steps_per_collision;
  const double dt = out.dt;
  out.expected_restitution = s.clip_attractive ? contact.clipped_restitution() : contact.restitution();
  out.expected_duration = contact.collision_time();
  const double peak = -contact.gap(contact.time_of_peak_overlap(), s.approach_speed);
  out.expected_peak_overlap = peak;

  // Full collision: on the exact trajectory contact begins a fraction onset_phase into the
  // second step. In-contact: the grains start touching, overlapping by 1e-12 of a radius (a
  // gap that survives rounding of the positions, so the contact is on from the first
  // evaluation; it shifts the analytic answer by ~1e-12 relative), and contact began at t = 0.
  const double onset_time = s.in_contact_only ? 0.0 : (1.0 + s.onset_phase) * dt;
  const double start_gap = s.in_contact_only ? -1e-12 * s.radius : s.approach_speed * onset_time;
  const double half = s.radius + start_gap / 2.0;

  Scene scene;
  scene.name = "two-grain collision";
  scene.gravity = 0.0;
  scene.contact.stiffness = s.stiffness;
  scene.contact.restitution = s.restitution;
  scene.contact.clip_attractive = s.clip_attractive;
  scene.integrator.scheme = s.scheme;
  scene.integrator.dt = dt;
  scene.grains = {{-half, 0, s.approach_speed / 2.0, 0, 0, s.radius, s.mass, 0.5},
                  {half, 0, -s.approach_speed / 2.0, 0, 0, s.radius, s.mass, 0.5}};
  Grains g = initial_grains(scene);
  auto gap_of = [&] { return (g.x[1] - g.x[0]) - 2.0 * s.radius; };

  const std::unique_ptr<SceneStepper> stepper = make_scene_stepper(scene);
  const GrainBounds finite_only;  // the run's check without its bounds; its count is not read
  stepper->start(g, 0.0);
  const int end_step = s.in_contact_only ? static_cast<int>(std::lround(0.5 * contact.collision_time() / dt))
                                         : static_cast<int>(20 * contact.collision_time() / dt) + 100;
  double previous_gap = gap_of();
  double t_on = -1, t_off = -1;
  // Step ends around the deepest overlap, for the parabolic peak estimate.
  double best = 0, before_best = 0, after_best = 0;
  int best_step = -1;
  double previous_overlap = std::max(0.0, -previous_gap);
  if (s.in_contact_only) t_on = 0.0;
  for (int step = 1; step <= end_step; ++step) {
    stepper->step(g, (step - 1) * dt, dt, finite_only);
    const double t = step * dt;
    const double gap = gap_of();
    if (s.record_trace) {
      out.trace_time.push_back(t - onset_time);
      out.trace_gap.push_back(gap);
    }
    if (gap < 0 && previous_gap >= 0 && t_on < 0) t_on = t - dt + dt * previous_gap / (previous_gap - gap);
    if (gap < 0) {
      const double exact = contact.gap(t - onset_time, s.approach_speed);
      out.gap_error_linf = std::max(out.gap_error_linf, std::abs(gap - exact) / peak);
      if (-gap > best) {
        before_best = previous_overlap;
        best = -gap;
        best_step = step;
      } else if (step == best_step + 1) {
        after_best = -gap;
      }
    }
    if (gap >= 0 && previous_gap < 0 && !s.in_contact_only) {
      t_off = t - dt + dt * (-previous_gap) / (gap - previous_gap);
      out.steps = step;
      break;
    }
    previous_overlap = std::max(0.0, -gap);
    previous_gap = gap;
    out.steps = step;
  }
  if (s.in_contact_only) {
    const double t = out.steps * dt;
    out.gap_error_end = std::abs(gap_of() - contact.gap(t, s.approach_speed)) / peak;
    const double rate = g.vx[1] - g.vx[0];
    out.velocity_error_end = std::abs(rate - contact.gap_rate(t, s.approach_speed)) / s.approach_speed;
  } else {
    if (t_on < 0 || t_off < 0) throw std::runtime_error("collision did not complete");
    out.contact_duration = t_off - t_on;
    out.restitution = (g.vx[1] - g.vx[0]) / s.approach_speed;
    // Vertex of the parabola through the three step ends around the deepest one.
    const double denominator = before_best - 2.0 * best + after_best;
    out.peak_overlap =
        denominator < 0 ? best - 0.125 * (after_best - before_best) * (after_best - before_best) / denominator : best;
  }
  return out;
}

}  // namespace drumdem
