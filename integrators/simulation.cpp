#include "integrators/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"
#include "scene/derived.hpp"
#include "scene/initial_state.hpp"

namespace drumdem {

std::uint64_t total_steps(const Scene& scene) {
  return static_cast<std::uint64_t>(std::llround(scene.run.duration / scene.integrator.dt));
}

std::uint64_t step_of_frame(const Scene& scene, int frame) {
  return static_cast<std::uint64_t>(std::llround(frame / (scene.run.fps * scene.integrator.dt)));
}

int frame_count(const Scene& scene) {
  // Frames at t = 0, 1/fps, ... up to the last one not after the end of the run.
  int count = static_cast<int>(std::floor(scene.run.duration * scene.run.fps * (1.0 + 1e-12))) + 1;
  while (count > 1 && step_of_frame(scene, count - 1) > total_steps(scene)) --count;
  return count;
}

namespace {

// Index of the first grain whose state is not finite or that left the drum, or -1.
int first_bad_grain(const Grains& g, double limit2) {
  // Cheap vectorisable pass first; the scan for the culprit runs only on failure.
  int bad = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r2 = g.x[i] * g.x[i] + g.y[i] * g.y[i];
    const double v2 = g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.omega[i] * g.omega[i];
    bad += !(r2 < limit2) | !(v2 < 1e300);
  }
  if (!bad) return -1;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r2 = g.x[i] * g.x[i] + g.y[i] * g.y[i];
    const double v2 = g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.omega[i] * g.omega[i];
    if (!(r2 < limit2) || !(v2 < 1e300)) return static_cast<int>(i);
  }
  return -1;
}

std::string suggestion(const Scene& scene, const Grains& grains, bool overlap) {
  const DerivedValues d = derive(scene, grains);
  const double suggested = std::min(scene.integrator.dt / 2.0, d.grain_grain.collision_time() / 50.0);
  std::ostringstream s;
  s.precision(3);
  s << "; integrator.dt = " << scene.integrator.dt << " s resolves the shortest collision (t_c = "
    << d.grain_grain.collision_time() << " s) in " << d.steps_per_collision
    << " steps: try integrator.dt = " << suggested << " s or smaller";
  if (overlap)
    s << "; if the overlap persists at a smaller dt it is physical (a soft contact under load): "
         "raise contact.stiffness (now "
      << scene.contact.stiffness << " N/m)";
  return s.str();
}

template <class Integrator, class Kernel>
SimulationReport time_loop(const Scene& scene, Grains& g, Integrator& integrator, Kernel& kernel,
                           SimulationObserver& observer) {
  using clock = std::chrono::steady_clock;
  SimulationReport report;
  report.integrator = Integrator::name;
  report.velocity_feeding = Integrator::velocity_feeding;
  report.force_evaluations_per_step = Integrator::force_evaluations_per_step;

  const double dt = scene.integrator.dt;
  const std::uint64_t steps = total_steps(scene);
  const int frames = frame_count(scene);
  const double limit2 = scene.drum ? scene.drum->radius * scene.drum->radius : 1e300;
  const auto started = clock::now();

  int next_frame = 0;
  observer.frame(g, next_frame++, 0.0);
  integrator.start(g, kernel, 0.0);
  std::uint64_t next_frame_step = next_frame < frames ? step_of_frame(scene, next_frame) : steps + 1;

  for (std::uint64_t step = 1; step <= steps; ++step) {
    const double t = static_cast<double>(step - 1) * dt;
    integrator.step(g, kernel, t, dt);
    const double now = static_cast<double>(step) * dt;

    const int bad = first_bad_grain(g, limit2);
    if (bad >= 0 || kernel.fault()) [[unlikely]] {
      StepFault f;
      f.step = step;
      f.time = now;
      std::ostringstream s;
      s.precision(6);
      if (kernel.fault()) {
        const ContactFault& c = *kernel.fault();
        f.grain = c.grain;
        f.partner = c.partner;
        s << "step " << step << " (t = " << now << " s): grain " << c.grain << " overlaps "
          << (c.partner < 0 ? std::string("the drum wall") : "grain " + std::to_string(c.partner))
          << " by " << (-c.gap / c.radius * 100.0) << "% of its radius (allowed: "
          << kernel.settings().overlap_fault_fraction * 100.0 << "%)";
      } else {
        f.grain = bad;
        const bool finite = std::isfinite(g.x[bad]) && std::isfinite(g.y[bad]) && std::isfinite(g.vx[bad]) &&
                            std::isfinite(g.vy[bad]) && std::isfinite(g.omega[bad]);
        s << "step " << step << " (t = " << now << " s): grain " << bad
          << (finite ? " left the drum, at (" : " has a non-finite state, at (") << g.x[bad] << ", "
          << g.y[bad] << ") with velocity (" << g.vx[bad] << ", " << g.vy[bad] << ")";
      }
      f.what = s.str() + suggestion(scene, g, kernel.fault().has_value());
      report.fault = f;
      report.steps = step;
      break;
    }

    if (step == next_frame_step) {
      observer.frame(g, next_frame++, now);
      next_frame_step = next_frame < frames ? step_of_frame(scene, next_frame) : steps + 1;
    }
    if ((step & 4095) == 0) observer.progress(now, step, steps);
    report.steps = step;
  }

  report.wall_seconds = std::chrono::duration<double>(clock::now() - started).count();
  report.force_evaluations = kernel.evaluations();
  report.frames = next_frame;
  report.grain_steps_per_second =
      report.wall_seconds > 0 ? static_cast<double>(report.steps) * static_cast<double>(g.size()) / report.wall_seconds : 0.0;
  return report;
}

}  // namespace

SimulationReport simulate(const Scene& scene, Grains& grains, SimulationObserver& observer) {
  AnyIntegrator integrator = make_integrator(scene.integrator.scheme);
  return std::visit(
      [&](auto& scheme) {
        return with_force_kernel(scene, [&](auto& kernel) { return time_loop(scene, grains, scheme, kernel, observer); });
      },
      integrator);
}

}  // namespace drumdem

namespace drumdem {

Grains starting_grains(const Scene& scene) {
  Grains grains = initial_grains(scene);
  if (!scene.fill || scene.fill->settle <= 0) return grains;
  Scene settling = scene;
  settling.cohesion = {};
  settling.drum->rpm = 0;
  settling.run.duration = scene.fill->settle;
  settling.run.fps = 1.0 / scene.fill->settle;
  settling.run.transient = 0;
  struct Discard : SimulationObserver {
    void frame(const Grains&, int, double) override {}
  } discard;
  const SimulationReport report = simulate(settling, grains, discard);
  if (report.fault) throw SceneError("fill.settle: the settling stage failed: " + report.fault->what);
  return grains;
}

}  // namespace drumdem
