#include "integrators/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/grain_order.hpp"
#include "integrators/scene_stepper.hpp"
#include "integrators/stability.hpp"
#include "physics/cell_grid.hpp"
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

std::atomic<bool> stop_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "request_stop() must be async-signal-safe");

// Index of the grain with the smallest id among those is_bad flags, or -1 (the smallest id, so
// that the grain named does not depend on the order the grains are kept in). Serial: it runs only
// once a step's own check (the scheme's, folded into its last pass) has flagged some grain.
template <class IsBad>
int first_bad_grain(const Grains& g, IsBad&& is_bad) {
  int found = -1;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (is_bad(i) && (found < 0 || g.id[i] < g.id[static_cast<std::size_t>(found)])) found = static_cast<int>(i);
  return found;
}

std::string suggestion(const Scene& scene, const Grains& grains, bool overlap) {
  const DerivedValues d = derive(scene, grains);
  // The binding mode: the stiffest contact mode for this scheme (normal, and with static
  // friction the tangential and rolling springs); a mode unstable at every dt binds first.
  const std::vector<ModeLimit> limits = mode_limits(scene.integrator.scheme, contact_modes(scene, grains));
  const ModeLimit* binding = &limits.front();
  for (const ModeLimit& l : limits)
    if (l.stable_dt < binding->stable_dt) binding = &l;
  const double dt = scene.integrator.dt;
  std::ostringstream s;
  s.precision(3);
  s << "; integrator.dt = " << dt << " s resolves the shortest collision (t_c = " << d.grain_grain.collision_time()
    << " s) in " << d.steps_per_collision << " steps, w0*dt = " << d.grain_grain.natural_frequency() * dt;
  if (binding->stable_dt <= 0) {
    s << "; " << scene.integrator.scheme << " is unstable at every dt on the " << binding->mode.name
      << " mode with this damping (see `drumdem verify`, group stability): "
         "use integrator.scheme = \"position-leapfrog-predicted\" or \"velocity-leapfrog\"";
  } else {
    s << "; the linear stability limit of " << scene.integrator.scheme << " on the " << binding->mode.name
      << " mode (damping ratio " << binding->zeta << ") is w*dt <= " << binding->w_dt_limit
      << " (checked by `drumdem verify`), dt <= " << binding->stable_dt
      << " s: try integrator.dt = " << std::min(dt / 2.0, binding->stable_dt / 2.0) << " s or smaller";
  }
  if (overlap)
    s << "; if the overlap persists at a smaller dt it is physical (a soft contact under load): "
         "raise contact.stiffness (now "
      << scene.contact.stiffness << " N/m)";
  return s.str();
}

SimulationReport time_loop(const Scene& scene, Grains& g, SceneStepper& stepper, SimulationObserver& observer,
                           const ResumeState* resume) {
  using clock = std::chrono::steady_clock;
  if (g.id.size() != g.size() || !ids_are_a_permutation(g.id))
    throw std::invalid_argument("simulate: the grains' ids are not 0 to n - 1, each once (core/grains.hpp)");
  SimulationReport report;
  report.integrator = stepper.scheme().name;
  report.velocity_feeding = stepper.scheme().velocity_feeding;
  report.force_evaluations_per_step = stepper.scheme().force_evaluations_per_step;

  const double dt = scene.integrator.dt;
  const std::uint64_t steps = total_steps(scene);
  const int frames = frame_count(scene);
  const double limit2 = scene.drum ? scene.drum->radius * scene.drum->radius : 1e300;
  const double energy_bound = resume ? resume->energy_bound : runaway_energy_bound(scene, g);
  const std::uint64_t checkpoint_steps =
      scene.run.checkpoint_every ? std::max<std::uint64_t>(1, std::llround(*scene.run.checkpoint_every / dt)) : 0;
  constexpr auto checkpoint_wall_interval = std::chrono::minutes(5);
  const auto started = clock::now();
  auto last_checkpoint = started;

  const std::uint64_t first_step = resume ? resume->step + 1 : 1;
  const double earlier_wall = resume ? resume->wall_seconds : 0.0;
  const std::uint64_t earlier_evaluations = resume ? resume->force_evaluations : 0;
  int next_frame = 0;
  // Frames are written in id order whatever order the grains are kept in (core/grain_order.hpp).
  Grains frame_copy;
  const auto write_frame = [&](double time) { observer.frame(in_id_order(g, frame_copy), next_frame++, time); };
  if (resume) {
    next_frame = resume->frames_written;
    stepper.carried() = resume->carried;
    stepper.restore_history(resume->history, g.size(), resume->step);
    stepper.carry_largest_overlap(resume->largest_overlap);
  } else {
    write_frame(0.0);
    stepper.start(g, 0.0);
  }
  std::uint64_t next_frame_step = next_frame < frames ? step_of_frame(scene, next_frame) : steps + 1;
  auto checkpoint = [&](std::uint64_t step) {
    const double wall = earlier_wall + std::chrono::duration<double>(clock::now() - started).count();
    const ContactHistory history = stepper.history();
    observer.checkpoint({g, stepper.carried(), step, static_cast<double>(step) * dt, next_frame,
                         earlier_evaluations + stepper.evaluations(), wall, energy_bound, history,
                         stepper.largest_overlap()});
    last_checkpoint = clock::now();
  };
  report.steps = report.started_at_step = first_step - 1;
  if (!resume) checkpoint(0);  // a run always has a checkpoint to fall back on

  const GrainBounds bounds{limit2, energy_bound};
  const LeftOrRanAway left_or_ran_away{g, bounds};
  for (std::uint64_t step = first_step; step <= steps; ++step) {
    const double t = static_cast<double>(step - 1) * dt;
    const std::size_t flagged = stepper.step(g, t, dt, bounds);
    const double now = static_cast<double>(step) * dt;

    const int bad = flagged ? first_bad_grain(g, left_or_ran_away) : -1;
    if (bad >= 0 || stepper.fault()) [[unlikely]] {
      StepFault f;
      f.step = step;
      f.time = now;
      std::ostringstream s;
      s.precision(6);
      if (stepper.fault()) {
        const ContactFault& c = *stepper.fault();
        f.grain = c.grain;
        f.partner = c.partner;
        s << "step " << step << " (t = " << now << " s): grain " << c.grain << " overlaps "
          << (c.partner < 0 ? std::string("the drum wall") : "grain " + std::to_string(c.partner)) << " by "
          << (-c.gap / c.radius * 100.0) << "% of its radius (allowed: " << stepper.overlap_fault_fraction() * 100.0
          << "%)";
      } else {
        f.grain = g.id[static_cast<std::size_t>(bad)];
        const bool finite = std::isfinite(g.x[bad]) && std::isfinite(g.y[bad]) && std::isfinite(g.vx[bad]) &&
                            std::isfinite(g.vy[bad]) && std::isfinite(g.omega[bad]);
        const bool inside = g.x[bad] * g.x[bad] + g.y[bad] * g.y[bad] < limit2;
        s << "step " << step << " (t = " << now << " s): grain " << f.grain;
        if (!finite)
          s << " has a non-finite state";
        else if (!inside)
          s << " left the drum";
        else
          s << " has a specific kinetic energy of " << specific_kinetic_energy(g, static_cast<std::size_t>(bad))
            << " J/kg, beyond the runaway bound " << energy_bound << " J/kg (" << runaway_energy_factor
            << " times the most this scene can give a grain): energy is growing, the integration is unstable";
        s << ", at (" << g.x[bad] << ", " << g.y[bad] << ") with velocity (" << g.vx[bad] << ", " << g.vy[bad]
          << ") and spin " << g.omega[bad];
      }
      f.what = s.str() + suggestion(scene, in_id_order(g, frame_copy), stepper.fault().has_value());
      report.fault = f;
      report.steps = step;
      break;
    }
    report.steps = step;
    // Every run.sort_every steps the grains are put in cell order, neighbours next to each other
    // in memory, before this step's frame and checkpoint (a resumed run then holds the same
    // order as the uninterrupted one, which is what keeps it bit for bit).
    if (scene.run.sort_every && step % scene.run.sort_every == 0) {
      const GrainOrder order = stepper.cell_order(g);
      if (!is_identity(order)) {
        reorder(g, order);
        reorder(stepper.carried(), order);
        stepper.grains_reordered(order);
        ++report.grain_sorts;
      }
    }

    bool checkpoint_now = false;
    if (step == next_frame_step) {
      write_frame(now);
      next_frame_step = next_frame < frames ? step_of_frame(scene, next_frame) : steps + 1;
      checkpoint_now = checkpoint_steps == 0;
    }
    if (checkpoint_steps && step % checkpoint_steps == 0) checkpoint_now = true;
    if (stop_flag.load(std::memory_order_relaxed)) [[unlikely]] {
      checkpoint(step);
      report.interrupted = true;
      break;
    }
    if ((step & 4095) == 0) {
      observer.progress(now, step, steps);
      if (clock::now() - last_checkpoint > checkpoint_wall_interval) checkpoint_now = true;
    }
    if (checkpoint_now || step == steps) checkpoint(step);
  }

  report.wall_seconds = std::chrono::duration<double>(clock::now() - started).count();
  if (!is_identity(g.id)) reorder(g, id_order(g));  // the caller gets the grains in id order
  const std::uint64_t steps_now = report.steps - (first_step - 1);
  report.grain_steps_per_second =
      report.wall_seconds > 0 ? static_cast<double>(steps_now) * static_cast<double>(g.size()) / report.wall_seconds
                              : 0.0;
  report.wall_seconds += earlier_wall;
  report.force_evaluations = earlier_evaluations + stepper.evaluations();
  report.frames = next_frame;
  report.largest_overlap = stepper.largest_overlap();
  return report;
}

}  // namespace

void request_stop() { stop_flag.store(true, std::memory_order_relaxed); }
bool stop_requested() { return stop_flag.load(std::memory_order_relaxed); }
void clear_stop_request() { stop_flag.store(false, std::memory_order_relaxed); }

double runaway_energy_bound(const Scene& scene, const Grains& g) {
  const std::size_t n = g.size();
  if (n == 0) return 1e300;
  double start = 0, min_mass = 1e300, max_radius = 0, low = 1e300, high = -1e300;
  for (std::size_t i = 0; i < n; ++i) {
    start = std::max(start, specific_kinetic_energy(g, i));
    min_mass = std::min(min_mass, g.mass[i]);
    max_radius = std::max(max_radius, g.radius[i]);
    low = std::min(low, g.y[i]);
    high = std::max(high, g.y[i]);
  }
  const double height = scene.drum ? 2.0 * scene.drum->radius : high - low + 2.0 * max_radius;
  const double fall = std::abs(scene.gravity) * height;
  const double wall = scene.drum ? 0.5 * std::pow(scene.drum->angular_velocity() * scene.drum->radius, 2) : 0.0;
  const double well = 6.0 * scene.cohesion_force() * scene.cohesion.range / min_mass;
  // Elastic energy stored in the starting overlaps (explicit grains may start pressed together;
  // a generated fill has none). Overlapping pairs come from a cell grid, so this is linear in n;
  // they are summed in ascending (first, second) order, each grain's wall term last.
  std::vector<std::pair<int, int>> touching;
  CellGrid grid;
  grid.build(g.x.data(), g.y.data(), n, 2.0 * max_radius,
             {*std::min_element(g.x.begin(), g.x.end()), low, *std::max_element(g.x.begin(), g.x.end()), high});
  grid.for_each_candidate_pair([&](int i, int j) {
    if (std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) < g.radius[i] + g.radius[j])
      touching.emplace_back(std::min(i, j), std::max(i, j));
  });
  std::sort(touching.begin(), touching.end());
  std::vector<double> stored(n, 0.0);
  for (const auto& [i, j] : touching) {
    const double overlap = g.radius[i] + g.radius[j] - std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]);
    stored[i] += 0.5 * scene.contact.stiffness * overlap * overlap;
    stored[j] += 0.5 * scene.contact.stiffness * overlap * overlap;
  }
  double elastic = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (scene.drum) {
      const double overlap = std::hypot(g.x[i], g.y[i]) + g.radius[i] - scene.drum->radius;
      if (overlap > 0) stored[i] += 0.5 * scene.contact.stiffness * overlap * overlap;
    }
    elastic = std::max(elastic, stored[i] * g.inverse_mass[i]);
  }
  return runaway_energy_factor * (start + fall + wall + well + elastic) + 1e-300;
}

SimulationReport simulate(const Scene& scene, Grains& grains, SimulationObserver& observer, const ResumeState* resume) {
  const std::unique_ptr<SceneStepper> stepper = make_scene_stepper(scene);
  return time_loop(scene, grains, *stepper, observer, resume);
}

}  // namespace drumdem
