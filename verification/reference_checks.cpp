// The SUNDIALS references: CVODE with contact events (a two-grain collision, an oblique wall
// impact, a cohesive pair), CVODE without events on cases with many contacts, and ARKODE's
// forward Euler. Why: where no closed form exists, an independent integrator at a tight
// tolerance is the reference, and each reference's own error is measured (a tolerance sweep), so
// that its accuracy is stated, not assumed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "integrators/integrators.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/arkode_comparison.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/cvode_reference.hpp"
#include "verification/drive.hpp"

namespace drumdem::catalogue {

void reference_checks(Verification& v) {
  // First prove the reference on the analytic collision.
  for (double eps : {0.9, 0.5, 0.1}) {
    Scene s = pair_scene(eps);
    s.grains = {{-(grain_radius + 1e-6), 0, 0.1, 0, 0, grain_radius, grain_mass, 0.5},
                {grain_radius + 1e-6, 0, -0.1, 0, 0, grain_radius, grain_mass, 0.5}};
    const Grains g = initial_grains(s);
    const LinearContact c = linear_contact(stiffness, eps, grain_mass / 2);
    std::string sweep;
    double loose = 0, tight = 0;
    for (double tol : {1e-6, 1e-8, 1e-10, 1e-12}) {
      const ReferenceResult r = cvode_reference(s, g, 2 * c.collision_time(), tol);
      const double error = std::abs((r.grains.vx[1] - r.grains.vx[0]) / 0.2 - c.restitution());
      char line[96];
      std::snprintf(line, sizeof line, "tol %.0e: %.2e (%ld steps); ", tol, error, r.steps);
      sweep += line;
      if (tol == 1e-8) loose = error;
      if (tol == 1e-12) tight = error;
    }
    const double bound = std::min(1e-8, loose / 100);
    v.checks.push_back(
        {"reference", "CVODE two-grain restitution error at rtol 1e-12, eps = " + std::to_string(eps).substr(0, 3),
         "cvode-adams", tight, bound,
         "below min(1e-8, its error at rtol 1e-8 / 100) (the bound applied): it falls with the tolerance", sweep,
         tight < bound});
  }

  const std::vector<std::string> names = integrator_names();
  // (a) Oblique grain-wall impact with Coulomb friction and spin (eps 0.9, mu 0.3, dashpot not
  // clipped, so |F_n| has a kink where the force turns attractive: no closed form).
  {
    const LinearContact c = linear_contact(stiffness, 0.9, grain_mass);
    const double t_end = 2 * c.collision_time();
    Scene s = wall_scene("euler", flat, 0.0, 0.9, 0.3, 1e-6);
    s.grains = {{0.0, -(flat - grain_radius - 1e-6), 0.3, -0.1, 100.0, grain_radius, grain_mass, 0.5}};
    const Grains start = initial_grains(s);
    const ReferenceResult ref = cvode_reference(s, start, t_end, 1e-12);
    const ReferenceResult looser = cvode_reference(s, start, t_end, 1e-10);
    const double reference_spread =
        std::max({std::abs(looser.grains.vx[0] - ref.grains.vx[0]), std::abs(looser.grains.vy[0] - ref.grains.vy[0]),
                  grain_radius * std::abs(looser.grains.omega[0] - ref.grains.omega[0])}) /
        0.1;
    double finest = 1e300;
    for (const auto& scheme : names) {
      Ladder l = make_ladder("wall impact vs CVODE", "velocity and spin", scheme, 0.9, -1);
      for (int k = 0; k < 10; ++k) {
        const double steps = 10 << k;
        s.integrator.scheme = scheme;
        s.integrator.dt = c.collision_time() / steps;
        Grains g = start;
        drive(s, g, std::lround(2 * steps), [](long, const Grains&) { return true; });
        const double error = std::max({std::abs(g.vx[0] - ref.grains.vx[0]), std::abs(g.vy[0] - ref.grains.vy[0]),
                                       grain_radius * std::abs(g.omega[0] - ref.grains.omega[0])}) /
                             0.1;
        l.record(steps, s.integrator.dt, error);
      }
      finest = std::min(finest, l.error.back());
      add_ladder(v, l, 5);
    }
    v.checks.push_back({"reference", "oblique wall impact: CVODE rtol 1e-10 vs 1e-12 (the reference's own error)",
                        "cvode-adams", reference_spread, 0.1 * finest,
                        "below 1/10 of the smallest integrator error it judges (the bound applied)",
                        std::to_string(ref.steps) + " CVODE steps, " + std::to_string(ref.events) + " events",
                        reference_spread < 0.1 * finest});
  }
  // (d) A cohesive pair (Bo = 10) released at rest in the middle of the well: it falls in,
  // bounces, and stays captured, crossing gap = 0 at every bounce; state after 32 t_c.
  {
    const double eps = 0.5, bond = 10.0, range = 5e-4;
    const LinearContact c = linear_contact(stiffness, eps, grain_mass / 2);
    Scene s = pair_scene(eps);
    s.cohesion = {bond, range};
    const double half = grain_radius + range / 4;
    s.grains = {{-half, 0, 0, 0, 0, grain_radius, grain_mass, 0.5}, {half, 0, 0, 0, 0, grain_radius, grain_mass, 0.5}};
    const Grains start = initial_grains(s);
    const double t_end = 32 * c.collision_time();
    const ReferenceResult ref = cvode_reference(s, start, t_end, 1e-12);
    const ReferenceResult looser = cvode_reference(s, start, t_end, 1e-10);
    const double ref_gap = ref.grains.x[1] - ref.grains.x[0] - 2 * grain_radius;
    const double ref_rate = ref.grains.vx[1] - ref.grains.vx[0];
    const double speed_scale = std::sqrt(bond * grain_mass * 9.81 * range / (grain_mass / 2));
    const double reference_spread =
        std::max(std::abs(looser.grains.x[1] - looser.grains.x[0] - 2 * grain_radius - ref_gap) / range,
                 std::abs(looser.grains.vx[1] - looser.grains.vx[0] - ref_rate) / speed_scale);
    double finest = 1e300;
    for (const auto& scheme : names) {
      Ladder l = make_ladder("cohesive well vs CVODE", "gap and rate", scheme, eps, -1);
      for (int k = 0; k < 10; ++k) {
        const double steps = 10 << k;
        s.integrator.scheme = scheme;
        s.integrator.dt = c.collision_time() / steps;
        Grains g = start;
        drive(s, g, std::lround(32 * steps), [](long, const Grains&) { return true; });
        const double gap = g.x[1] - g.x[0] - 2 * grain_radius, rate = g.vx[1] - g.vx[0];
        l.record(steps, s.integrator.dt,
                 std::max(std::abs(gap - ref_gap) / range, std::abs(rate - ref_rate) / speed_scale));
      }
      finest = std::min(finest, l.error.back());
      add_ladder(v, l, 5);
    }
    v.checks.push_back({"reference", "cohesive pair: CVODE rtol 1e-10 vs 1e-12 (the reference's own error)",
                        "cvode-adams", reference_spread, 0.1 * finest,
                        "below 1/10 of the smallest integrator error it judges (the bound applied)",
                        std::to_string(ref.steps) + " CVODE steps", reference_spread < 0.1 * finest});
    v.checks.push_back({"reference", "cohesive pair: contact-state changes located by CVODE over 32 t_c", "cvode-adams",
                        static_cast<double>(ref.events), 2.0, "at least 2 (captured: it bounces and stays in the well)",
                        "final gap " + std::to_string(ref_gap) + " m", ref.events >= 2 && ref_gap < range});
  }
  // Many contacts, no events: CVODE with its step capped below the collision time.
  struct ManyContactCase {
    std::string name, problem;
    Scene scene;
    double t_end, time_unit;  // window, and the collision time that sets N
    double length_scale, speed_scale;
  };
  std::vector<ManyContactCase> cases;
  {
    // (b) A grain at rest at the bottom of a drum turning at 100 rpm, mu = 0.1: dragged up the
    // wall, then sliding back down while the wall keeps slipping past it (persistent contact).
    Scene s = wall_scene("euler", 0.05, 9.81, 0.5, 0.1, 1e-6);
    s.drum->rpm = 100;
    const double rest = grain_mass * 9.81 / stiffness;
    s.grains = {{0.0, -(0.05 - grain_radius + rest), 0, 0, 0, grain_radius, grain_mass, 0.5}};
    const double tc = linear_contact(stiffness, 0.5, grain_mass).collision_time();
    cases.push_back({"grain on the rotating wall", "in-contact", s, 200 * tc, tc, grain_radius, 0.5});
  }
  {
    // (c) A three-grain chain: the first grain hits the second, which then hits the third.
    Scene s = pair_scene(0.9);
    const double d = 2 * grain_radius + 1e-4;
    s.grains = {{-d, 0, 0.2, 0, 0, grain_radius, grain_mass, 0.5},
                {0, 0, 0, 0, 0, grain_radius, grain_mass, 0.5},
                {d, 0, 0, 0, 0, grain_radius, grain_mass, 0.5}};
    const double tc = linear_contact(stiffness, 0.9, grain_mass / 2).collision_time();
    cases.push_back({"three-grain chain", "collision", s, 12 * tc, tc, grain_radius, 0.2});
  }
  {
    // (e) Twenty grains falling into a small turning drum (radius 3.5 mm), eps = 0.9. Without
    // friction: with the slip-only Coulomb law, grains that come to rest on each other make the
    // slip chatter around zero, where the law has no classical solution (the force flips sign
    // with the slip), and CVODE stalls there (measured: mxstep reached at t = 2.2 ms with
    // mu = 0.3). A reference with friction in lasting contacts needs a regularised law.
    Scene s = wall_scene("euler", 3.5e-3, 9.81, 0.9, 0.0, 1e-6);
    s.drum->rpm = 30;
    s.fill = FillSpec{20, grain_radius, 0.1, grain_mass, 0, 0.5, 0};
    s.run.seed = 5;
    const double tc = linear_contact(stiffness, 0.9, grain_mass / 2).collision_time();
    cases.push_back({"20-grain cluster in a 3.5 mm drum", "collision", s, 16 * tc, tc, grain_radius, 0.1});
  }
  // Where contacts begin within a step changes with dt and is not controlled here, and the
  // O(dt) error made at each onset depends on it: a plain ladder scatters (measured: pairwise
  // orders from -1.8 to 4.5 for the velocity leapfrog on the chain). Each level is therefore
  // run with the step grid shifted by 0, 1/4, 1/2, 3/4 of a step (a first step of that
  // fraction) against its own reference at the shifted end time, and the largest error of the
  // four is the level's error: the envelope over onset phases.
  const std::vector<double> shifts{0.0, 0.25, 0.5, 0.75};
  for (auto& mc : cases) {
    const Grains start = initial_grains(mc.scene);
    const double max_step = mc.time_unit / 50;
    double finest = 1e300, spread = 0;
    std::vector<Ladder> ladders;
    for (const auto& scheme : names)
      ladders.push_back(
          make_ladder(mc.name + " vs CVODE", "positions and velocities", scheme, mc.scene.contact.restitution, -1));
    for (int k = 0; k < 8; ++k) {
      const double steps = 10 << k;
      const double dt = mc.time_unit / steps;
      const long full_steps = std::lround(mc.t_end / dt);
      std::vector<double> worst(names.size(), 0.0);
      for (double shift : shifts) {
        const double t_end = (shift + static_cast<double>(full_steps)) * dt;
        const ReferenceResult ref = cvode_reference_without_events(mc.scene, start, t_end, 1e-12, max_step);
        auto error_of = [&](const Grains& g) {
          double e = 0;
          for (std::size_t i = 0; i < g.size(); ++i)
            e = std::max({e, std::hypot(g.x[i] - ref.grains.x[i], g.y[i] - ref.grains.y[i]) / mc.length_scale,
                          std::hypot(g.vx[i] - ref.grains.vx[i], g.vy[i] - ref.grains.vy[i]) / mc.speed_scale});
          return e;
        };
        if (k == 7 && shift == 0.0)
          spread = error_of(cvode_reference_without_events(mc.scene, start, t_end, 1e-11, max_step).grains);
        for (std::size_t s_index = 0; s_index < names.size(); ++s_index) {
          mc.scene.integrator.scheme = names[s_index];
          mc.scene.integrator.dt = dt;
          Grains g = start;
          drive(
              mc.scene, g, full_steps, [](long, const Grains&) { return true; }, shift);
          worst[s_index] = std::max(worst[s_index], error_of(g));
        }
      }
      for (std::size_t s_index = 0; s_index < names.size(); ++s_index)
        ladders[s_index].record(steps, dt, worst[s_index]);
    }
    for (auto& l : ladders) {
      finest = std::min(finest, l.error.back());
      // Expected orders as for the matching two-grain problem.
      const std::string label = l.problem;
      l.problem = mc.problem;
      add_ladder(v, l, 4);
      v.ladders.back().problem = label;
    }
    v.checks.push_back({"reference",
                        mc.name + ": CVODE rtol 1e-11 vs 1e-12 without events (bounds the reference's own error)",
                        "cvode-adams", spread, 0.1 * finest,
                        "below 1/10 of the smallest integrator error it judges (the bound applied)",
                        "max step t_c/50, no contact events located; with tolerance proportionality the rtol-1e-12 "
                        "reference errs ~10x less than this difference",
                        spread < 0.1 * finest});
  }

  // ARKODE ERKStep, fixed step, one-stage table: the same forward Euler as drumdem's.
  {
    Scene s = pair_scene(0.9);
    const LinearContact c = linear_contact(stiffness, 0.9, grain_mass / 2);
    s.integrator.scheme = "euler";
    s.integrator.dt = c.collision_time() / 50;
    s.grains = {{-(grain_radius + 1e-6), 1e-5, 0.1, 0.01, 0, grain_radius, grain_mass, 0.5},
                {grain_radius + 1e-6, 0, -0.1, 0, 0, grain_radius, grain_mass, 0.5}};
    const Grains start = initial_grains(s);
    const long steps = 100;
    const Grains reference = arkode_forward_euler(s, start, steps);
    Grains g = start;
    drive(s, g, steps, [](long, const Grains&) { return true; });
    // Every component of every grain, compared for equality: the same operations in the same
    // order give the same bits, and a scheme that differs in any one of them is not forward Euler.
    int differing = 0;
    double largest = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
      for (const auto& [mine, theirs] :
           {std::pair{g.x[i], reference.x[i]}, std::pair{g.y[i], reference.y[i]}, std::pair{g.vx[i], reference.vx[i]},
            std::pair{g.vy[i], reference.vy[i]}, std::pair{g.omega[i], reference.omega[i]}}) {
        differing += !(mine == theirs);
        largest = std::max(largest, std::abs(mine - theirs));
      }
    v.checks.push_back({"reference",
                        "drumdem euler vs ARKODE ERKStep forward Euler (fixed step), oblique collision: state "
                        "components that differ",
                        "euler", static_cast<double>(differing), 0.0,
                        "bit for bit: every component (x, y, vx, vy, omega) of both grains equal (the bound applied)",
                        "100 steps, 50 per collision; largest difference " + std::to_string(largest), differing == 0});
  }
}

}  // namespace drumdem::catalogue
