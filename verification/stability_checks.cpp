// The stability group: the largest stable w0*dt of each scheme on a persistent contact, found by
// bisection through the kernel, against the scheme's linear stability limit; and the amplitude
// growth of Euler and the trapezoid, unstable at every dt. Why: the limits in
// integrators/stability.hpp are derived from a linear model and are what a run's dt is checked
// against; these show that the production kernel (a contact that can open) obeys them.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "integrators/integrators.hpp"
#include "integrators/stability.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"

namespace drumdem::catalogue {

namespace {

// A grain pressed on the drum bottom by gravity, oscillating about its equilibrium overlap
// (0.01 R) with an amplitude of 5% of it: a persistent contact. Unstable when the excursion
// doubles within 4000 steps. The amplitude is small on purpose: a drift-kick-drift scheme
// evaluates the force at midpoints whose excursion is 1/sqrt(1 - (w0 dt/2)^2) times the
// step-end one, so with a large amplitude the contact opens at the midpoints before the linear
// limit (measured: with half the equilibrium overlap, position leapfrog fails from
// w0 dt = sqrt(3), exactly where that ratio reaches 2).
bool persistent_contact_stable(const std::string& scheme, double eps, double w0_dt) {
  const double w0 = std::sqrt(stiffness / grain_mass);
  const double equilibrium = 0.01 * grain_radius;
  const double gravity = stiffness * equilibrium / grain_mass;
  Scene s = wall_scene(scheme, 0.05, gravity, eps, 0.0, w0_dt / w0);
  const double amplitude = 0.05 * equilibrium;
  s.grains = {{0.0, -(0.05 - grain_radius + equilibrium + amplitude), 0, 0, 0, grain_radius, grain_mass, 0.5}};
  Grains g = initial_grains(s);
  bool stable = true;
  drive(s, g, 4000, [&](long, const Grains& state) {
    const double overlap = -(0.05 - std::hypot(state.x[0], state.y[0]) - grain_radius);
    if (!(std::abs(overlap - equilibrium) < 2.0 * amplitude)) stable = false;
    return stable;
  });
  return stable;
}

double measured_limit(const std::string& scheme, double eps) {
  double lo = 0.02, hi = 4.0;
  if (!persistent_contact_stable(scheme, eps, lo)) return 0.0;
  for (int k = 0; k < 24; ++k) {
    const double mid = 0.5 * (lo + hi);
    (persistent_contact_stable(scheme, eps, mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

void stability_checks(Verification& v, const VerificationOptions& o) {
  const std::vector<double> restitutions =
      o.quick ? std::vector<double>{1.0, 0.5} : std::vector<double>{1.0, 0.5, 0.1, 0.01};
  for (const auto& scheme : integrator_names())
    for (double eps : restitutions) {
      const LinearContact c = linear_contact(stiffness, eps, grain_mass);
      const double zeta = c.beta() / c.natural_frequency();
      const double theory = linear_stability_limit(scheme, zeta);
      if (theory == 0.0) continue;  // unstable at every dt: shown by the growth checks below
      const double measured = measured_limit(scheme, eps);
      Check k;
      k.group = "stability";
      k.name = "largest stable w0*dt, persistent contact, eps = " + std::to_string(eps).substr(0, 4);
      k.scheme = scheme;
      k.measured = measured;
      k.reference = theory;
      // Textbook bounds, for comparison: leapfrog undamped 2; central difference with
      // damping ratio zeta, 2 (sqrt(1 + zeta^2) - zeta) (Belytschko).
      const double textbook = 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta);
      k.criterion = "kernel bisection within 3% of the scheme's linear stability limit";
      k.note = "zeta = " + std::to_string(zeta).substr(0, 6) +
               "; central-difference bound 2(sqrt(1+zeta^2)-zeta) = " + std::to_string(textbook).substr(0, 6);
      k.pass = std::abs(measured - theory) <= 0.03 * theory;
      v.checks.push_back(k);
    }
  // Euler and the thesis's trapezoid are unstable on an undamped contact at every dt: the
  // amplitude grows by det(M)^(1/2) per step, (1 + (w0 dt)^2) for Euler and
  // (1 + (w0 dt)^2 / 2) for the trapezoid.
  for (const std::string scheme : {"euler", "trapezoid"}) {
    const double w0_dt = 0.1, w0 = std::sqrt(stiffness / grain_mass);
    const double equilibrium = 0.01 * grain_radius;
    Scene s = wall_scene(scheme, 0.05, stiffness * equilibrium / grain_mass, 1.0, 0.0, w0_dt / w0);
    // Small enough that 20 periods of growth keep the grain on the wall (linear regime).
    const double amplitude = 1e-4 * equilibrium;
    s.grains = {{0.0, -(0.05 - grain_radius + equilibrium + amplitude), 0, 0, 0, grain_radius, grain_mass, 0.5}};
    Grains g = initial_grains(s);
    const long steps_per_period = std::lround(2 * std::numbers::pi / w0_dt);
    const int periods = 20;
    double first = 0, last = 0;
    drive(s, g, steps_per_period * periods, [&](long step, const Grains& state) {
      const double excursion = std::abs(-(0.05 - std::hypot(state.x[0], state.y[0]) - grain_radius) - equilibrium);
      if (step <= steps_per_period) first = std::max(first, excursion);
      if (step > steps_per_period * (periods - 1)) last = std::max(last, excursion);
      return true;
    });
    const double measured = std::pow(last / first, 1.0 / (periods - 1));
    const double det = scheme == "euler" ? 1 + w0_dt * w0_dt : 1 + 0.5 * w0_dt * w0_dt;
    const double theory = std::pow(det, 0.5 * static_cast<double>(steps_per_period));
    v.checks.push_back({"stability", "amplitude growth per period, undamped contact, w0*dt = 0.1", scheme, measured,
                        theory, "within 1% of det(M)^(N/2), N steps per period", "unstable at every dt",
                        std::abs(measured - theory) < 0.01 * theory});
  }
}

}  // namespace drumdem::catalogue
