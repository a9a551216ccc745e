// The energy group: a long elastic run with every scheme, whose energy error must stay bounded
// (the leapfrogs) or is shown to grow (Euler, the trapezoid). Why: a drum run lasts millions of collisions,
// and an order measured over one collision does not tell whether the error drifts over many.
#include <algorithm>
#include <cmath>
#include <string>

#include "integrators/integrators.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"

namespace drumdem::catalogue {

namespace {
// How far the measured per-collision energy growth of Euler and the trapezoid may stray from
// det^(t_c/dt), as a fraction of its excess over 1: measured 0.12% (Euler, 1.21801 against
// 1.21775) and 0.05% (trapezoid, 1.10367 against 1.10362; the steps straddling onset and end
// are partly in flight), times 2.5.
constexpr double energy_growth_tolerance = 0.003;
const std::string energy_growth_tolerance_text = "0.3%";
}  // namespace

// Long elastic run: one grain bouncing radially in a drum barely larger than itself, no
// gravity, eps = 1: energy after ~1e5 wall collisions (fewer in quick mode).
void energy_checks(Verification& v, const VerificationOptions& o) {
  const long collisions = o.quick ? 10000 : 100000;
  const double drum = 1.2 * grain_radius;
  const LinearContact c = linear_contact(stiffness, 1.0, grain_mass);
  for (const auto& scheme : integrator_names()) {
    Scene s = wall_scene(scheme, drum, 0.0, 1.0, 0.0, c.collision_time() / 50.0);
    s.grains = {{0.0, 0.0, 0.5, 0, 0, grain_radius, grain_mass, 0.5}};
    Grains g = initial_grains(s);
    const double e0 = 0.5 * grain_mass * 0.25;
    long count = 0;
    bool inside = false;
    double early = 0, late = 0, final_ratio = 1;
    drive(s, g, 40 * 100 * collisions, [&](long, const Grains& state) {
      const double gap = drum - std::hypot(state.x[0], state.y[0]) - grain_radius;
      if (gap < 0 && !inside) ++count;
      inside = gap < 0;
      if (!inside) {
        const double e = 0.5 * grain_mass * (state.vx[0] * state.vx[0] + state.vy[0] * state.vy[0]);
        const double error = std::abs(e / e0 - 1.0);
        final_ratio = e / e0;
        if (count <= 1000) early = std::max(early, error);
        if (count > collisions - 1000) late = std::max(late, error);
        if (e > 100 * e0) return false;  // diverged: stop, keep the count
      }
      return count < collisions;
    });
    Check k;
    k.group = "energy";
    k.scheme = scheme;
    if (is_leapfrog(scheme)) {
      k.name = "elastic energy error over " + std::to_string(collisions) + " collisions: last 1000 vs first 1000";
      k.measured = late;
      k.reference = 2.0 * early + 1e-12;
      k.criterion =
          "bounded: max error in the last 1000 collisions <= 2x that of the first 1000 + 1e-12 (the bound applied; no "
          "drift)";
      k.note = "first 1000 collisions: " + std::to_string(early) + "; ";
      k.pass = count >= collisions && late <= k.reference;
    } else {
      // In contact the step map's determinant is the energy's growth per step: 1 + h^2 for
      // Euler, 1 + h^2 / 2 for the thesis's trapezoid (stability_checks.cpp), h = w0 dt =
      // pi / 50; in flight both are exact. So a collision multiplies the energy by about
      // det^(t_c / dt) = det^50: 1.218 and 1.104.
      const double h = c.natural_frequency() * s.integrator.dt;
      const double det = scheme == "euler" ? 1 + h * h : 1 + 0.5 * h * h;
      const double predicted = std::pow(det, c.collision_time() / s.integrator.dt);
      const double per_collision = std::pow(final_ratio, 1.0 / static_cast<double>(std::max(count, 1L)));
      k.name = "elastic energy growth per collision, over " + std::to_string(count) + " collisions";
      k.measured = per_collision;
      k.reference = predicted;
      k.criterion = "grows, by det(M)^(t_c/dt) per collision within " + energy_growth_tolerance_text +
                    " of its excess over 1 (the bound applied)";
      k.pass = final_ratio > 1.0 && std::abs(per_collision - predicted) <= energy_growth_tolerance * (predicted - 1.0);
    }
    k.note += std::to_string(count) + " collisions at 50 steps per collision";
    v.checks.push_back(k);
  }
}

}  // namespace drumdem::catalogue
