// The stability group: the largest stable w0*dt of each scheme on a persistent contact, found by
// bisection through the kernel, against the limit derived on paper from the scheme's update
// formulas (below); and the amplitude growth of Euler and the trapezoid, unstable at every dt.
// Why: a run's dt is checked against integrators/stability.hpp's limits, the spectral radius of
// each scheme's own step(); a reference computed from that same step() would follow any change
// to it, so the bound asserted here is the one derived from the schemes as documented, and the
// spectral radius is reported beside it as the explanation.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "integrators/integrators.hpp"
#include "integrators/stability.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"

namespace drumdem {

// The damped oscillator a = -w0^2 x - 2 zeta w0 v, with h = w0 dt (w0 = 1), through each
// scheme's update formulas as its header writes them. A scheme is stable while every root of
// the characteristic polynomial of its one-step map has |lambda| <= 1 (Jury's conditions).
//
// Euler: x' = x + h v, v' = v + h (-x - 2 zeta v). Trace 2 - 2 zeta h, determinant
//   1 - 2 zeta h + h^2. For zeta < 1 the roots are complex, |lambda|^2 = det <= 1: h <= 2 zeta.
// Trapezoid (thesis): x' = x + h v + h^2 a / 2, v' = v + h a, a = -x - 2 zeta v. Trace
//   2 - h^2/2 - 2 zeta h, determinant 1 - 2 zeta h + h^2/2. det <= 1: h <= 4 zeta; and
//   1 + det + trace = 4 - 4 zeta h >= 0: h <= 1 / zeta.
// Velocity leapfrog, in the half-step velocity u = v_{n-1/2}: u' = u + h (-x - 2 zeta u),
//   x' = x + h u'. Trace 2 - h^2 - 2 zeta h, determinant 1 - 2 zeta h; 1 + det + trace =
//   4 - 4 zeta h - h^2 >= 0: h <= 2 (sqrt(1 + zeta^2) - zeta), the central-difference bound
//   (Belytschko). Position leapfrog (x_{1/2} = x + h v / 2, v' = v + h (-x_{1/2} - 2 zeta v),
//   x' = x_{1/2} + h v' / 2) has the same trace and determinant, hence the same bound.
// The predicted variants carry the acceleration a: velocity-leapfrog-predicted
//   x' = x + h v + h^2 a / 2, a' = -x' - 2 zeta (v + h a), v' = v + h (a + a') / 2;
//   position-leapfrog-predicted a' = -(x + h v / 2) - 2 zeta (v + h a / 2), v' = v + h a',
//   x' = x + h (v + v') / 2. Both give, with lambda^n trial solutions,
//     lambda^3 + (h^2 + 3 zeta h - 2) lambda^2 + (1 - 4 zeta h) lambda + zeta h = 0.
//   Jury for z^3 + a2 z^2 + a1 z + a0: P(1) = h^2 > 0 always; -P(-1) = 4 - h^2 - 8 zeta h >= 0:
//   h <= 2 (sqrt(1 + 4 zeta^2) - 2 zeta); |a0| <= 1: h <= 1 / zeta; 1 - a0^2 >= |a1 - a0 a2|,
//   whose binding side is 2 - 2 zeta h - 4 zeta^2 h^2 - zeta h^3 >= 0. The limit is the
//   smallest of the three; the first binds for every zeta in the catalogue (1.316 at eps 0.5).
double derived_stability_limit(const std::string& scheme, double zeta, std::string& formula) {
  if (scheme == "euler") {
    formula = "2 zeta";
    return 2.0 * zeta;
  }
  if (scheme == "trapezoid") {
    formula = "min(4 zeta, 1/zeta)";
    return zeta > 0 ? std::min(4.0 * zeta, 1.0 / zeta) : 0.0;
  }
  if (scheme == "velocity-leapfrog" || scheme == "position-leapfrog") {
    formula = "2(sqrt(1+zeta^2)-zeta)";
    return 2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta);
  }
  if (scheme == "velocity-leapfrog-predicted" || scheme == "position-leapfrog-predicted") {
    formula = "min(2(sqrt(1+4zeta^2)-2zeta), 1/zeta, root of 2-2zeta h-4zeta^2 h^2-zeta h^3)";
    double limit = 2.0 * (std::sqrt(1.0 + 4.0 * zeta * zeta) - 2.0 * zeta);
    if (zeta > 0) {
      limit = std::min(limit, 1.0 / zeta);
      // The cubic falls monotonically from 2 at h = 0; bisect its root on [0, 1/zeta].
      double lo = 0.0, hi = 1.0 / zeta;
      for (int k = 0; k < 100; ++k) {
        const double h = 0.5 * (lo + hi);
        (2.0 - 2.0 * zeta * h - 4.0 * zeta * zeta * h * h - zeta * h * h * h > 0 ? lo : hi) = h;
      }
      limit = std::min(limit, lo);
    }
    return limit;
  }
  throw std::invalid_argument("no derived stability limit for scheme '" + scheme + "'");
}

}  // namespace drumdem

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
      std::string formula;
      const double derived = derived_stability_limit(scheme, zeta, formula);
      if (derived == 0.0) continue;  // unstable at every dt: shown by the growth checks below
      const double measured = measured_limit(scheme, eps);
      const double spectral = linear_stability_limit(scheme, zeta);
      Check k;
      k.group = "stability";
      k.name = "largest stable w0*dt, persistent contact, eps = " + std::to_string(eps).substr(0, 4);
      k.scheme = scheme;
      k.measured = measured;
      k.reference = derived;
      // Measured: within 0.18% of the derived limit for every scheme and eps (the contact's
      // gravity offset and its nonlinearity); 0.5% keeps a margin of 2.8.
      k.criterion = "kernel bisection within 0.5% of the limit derived from the scheme's formulas, " + formula;
      k.note = "zeta = " + std::to_string(zeta).substr(0, 6) +
               "; spectral radius of the scheme's own step() reaches 1 at " + std::to_string(spectral).substr(0, 6);
      k.pass = std::abs(measured - derived) <= 0.005 * derived;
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
