#include "verification/catalogue.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "integrators/simulation.hpp"
#include "integrators/stability.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/arkode_comparison.hpp"
#include "verification/cvode_reference.hpp"
#include "verification/drive.hpp"
#include "verification/two_grain_collision.hpp"

namespace drumdem {

namespace {

constexpr double grain_radius = 5e-4;
constexpr double grain_mass = 4e-6;
constexpr double stiffness = 200.0;

bool is_predicted(const std::string& scheme) { return scheme.find("-predicted") != std::string::npos; }
bool is_leapfrog(const std::string& scheme) { return scheme.find("leapfrog") != std::string::npos; }

// ---------------------------------------------------------------------------------------------
// Ladders

Ladder make_ladder(const std::string& problem, const std::string& metric, const std::string& scheme, double eps,
                   double phase) {
  Ladder l;
  l.problem = problem;
  l.metric = metric;
  l.scheme = scheme;
  l.restitution = eps;
  l.onset_phase = phase;
  return l;
}

void add_ladder(Verification& v, Ladder ladder, int skip_coarse) {
  ladder.fit = fit_order(ladder.dt, ladder.error, 1e-12, skip_coarse);
  ladder.expected_order = expected_order(ladder.scheme, ladder.problem, ladder.metric, ladder.restitution, ladder.why);
  // Errors already at round-off over the whole window cannot show an order: they pass.
  ladder.pass = !ladder.fit.valid() || ladder.fit.order >= ladder.expected_order - 0.3;
  v.ladders.push_back(std::move(ladder));
}

void collision_ladders(Verification& v, const VerificationOptions& o) {
  const std::vector<double> restitutions =
      o.quick ? std::vector<double>{0.9, 0.5} : std::vector<double>{1.0, 0.9, 0.5, 0.1};
  const std::vector<double> phases =
      o.quick ? std::vector<double>{1.0 / 3.0} : std::vector<double>{0.0, 1.0 / 3.0, 0.9};
  // N = 10 .. 5120; the order is fitted over the finest 5 levels (N = 320 .. 5120):
  // where an O(dt) onset error and an O(dt^2) error have opposite signs, the total passes
  // through zero at some coarse N, and a window that reaches back to it reads a false order.
  // Quick mode runs fewer restitutions and phases, not a shorter ladder: the coarse levels are
  // pre-asymptotic for some metrics.
  const int levels = 10;
  const int skip = 5;
  for (const auto& scheme : integrator_names())
    for (double eps : restitutions) {
      // In-contact problem.
      Ladder gap = make_ladder("in-contact", "gap at t_c/2", scheme, eps, -1);
      Ladder rate = make_ladder("in-contact", "velocity at t_c/2", scheme, eps, -1);
      for (int k = 0; k < levels; ++k) {
        CollisionSetup s;
        s.scheme = scheme;
        s.restitution = eps;
        s.steps_per_collision = 10 << k;
        s.in_contact_only = true;
        const CollisionOutcome out = collide(s);
        gap.record(s.steps_per_collision, out.dt, out.gap_error_end);
        rate.record(s.steps_per_collision, out.dt, out.velocity_error_end);
      }
      add_ladder(v, gap, skip);
      add_ladder(v, rate, skip);
      // Full collision, for each onset phase.
      for (double phase : phases) {
        Ladder e = make_ladder("collision", "restitution", scheme, eps, phase);
        Ladder d = make_ladder("collision", "duration", scheme, eps, phase);
        Ladder p = make_ladder("collision", "peak overlap", scheme, eps, phase);
        Ladder l = make_ladder("collision", "gap Linf", scheme, eps, phase);
        for (int k = 0; k < levels; ++k) {
          CollisionSetup s;
          s.scheme = scheme;
          s.restitution = eps;
          s.steps_per_collision = 10 << k;
          s.onset_phase = phase;
          const CollisionOutcome out = collide(s);
          const double n = s.steps_per_collision;
          e.record(n, out.dt, std::abs(out.restitution - out.expected_restitution));
          d.record(n, out.dt, std::abs(out.contact_duration - out.expected_duration) / out.expected_duration);
          p.record(n, out.dt, std::abs(out.peak_overlap - out.expected_peak_overlap) / out.expected_peak_overlap);
          l.record(n, out.dt, out.gap_error_linf);
        }
        for (const Ladder& x : {e, d, p, l}) add_ladder(v, x, skip);
      }
    }
}

void overlay_traces(Verification& v) {
  const double eps = 0.5, steps = 10;
  v.trace_restitution = eps;
  for (const auto& scheme : integrator_names()) {
    CollisionSetup s;
    s.scheme = scheme;
    s.restitution = eps;
    s.steps_per_collision = steps;
    s.onset_phase = 1.0 / 3.0;
    s.record_trace = true;
    const CollisionOutcome out = collide(s);
    v.traces.push_back({scheme, eps, steps, out.trace_time, out.trace_gap});
  }
  const LinearContact c = linear_contact(stiffness, eps, grain_mass / 2.0);
  for (int k = 0; k <= 400; ++k) {
    const double t = -0.2 * c.collision_time() + 1.4 * c.collision_time() * k / 400.0;
    v.analytic_time.push_back(t);
    // Approach at 0.2 m/s, the analytic contact, then separation at eps * 0.2 m/s.
    const double gap = t < 0 ? -0.2 * t : t > c.collision_time() ? 0.2 * eps * (t - c.collision_time()) : c.gap(t, 0.2);
    v.analytic_gap.push_back(gap);
  }
}

// ---------------------------------------------------------------------------------------------
// Scenes with one grain against the drum wall.

Scene wall_scene(const std::string& scheme, double drum_radius, double gravity, double eps, double mu, double dt) {
  Scene s;
  s.name = "wall verification";
  s.gravity = gravity;
  s.drum = DrumSpec{drum_radius, 0.0};
  s.contact.stiffness = stiffness;
  s.contact.restitution = eps;
  s.contact.friction = mu;
  s.integrator.scheme = scheme;
  s.integrator.dt = dt;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Linear stability limits of each scheme: integrators/stability.hpp.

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

// ---------------------------------------------------------------------------------------------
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
      k.reference = early;
      k.criterion = "bounded: max error in the last 1000 collisions <= 2x that of the first 1000 (no drift)";
      k.pass = count >= collisions && late <= 2.0 * early + 1e-12;
    } else {
      k.name = "elastic energy after " + std::to_string(count) + " collisions / initial";
      k.measured = final_ratio;
      k.reference = 1.0;
      k.criterion = "grows (the scheme gains energy at every collision)";
      k.pass = final_ratio > 1.0;
    }
    k.note = std::to_string(count) + " collisions at 50 steps per collision";
    v.checks.push_back(k);
  }
}

// ---------------------------------------------------------------------------------------------
// Closed forms with friction and cohesion, 2D disks (I = m R^2 / 2), on a flat wall (a drum of
// radius 1000 m: its curvature over a contact is below 1e-6).

constexpr double flat = 1000.0;

void friction_checks(Verification& v, const VerificationOptions&) {
  const LinearContact wall = linear_contact(stiffness, 0.5, grain_mass);
  const double dt = wall.collision_time() / 200.0;
  for (const auto& scheme : integrator_names()) {
    // Oblique impact in gross sliding, with the attraction clipped so that |F_n| = F_n: the
    // tangential impulse is then exactly mu times the normal one at every evaluation, so
    // v_t' = v_t - mu (1 + e) v_n and omega' = -2 mu (1 + e) v_n / R hold to round-off with the
    // measured e, which is compared with the clipped closed form.
    {
      const double mu = 0.1, vn = 0.1, vt = 1.0;
      Scene s = wall_scene(scheme, flat, 0.0, 0.5, mu, dt);
      s.contact.clip_attractive = true;
      s.grains = {{0.0, -(flat - grain_radius - 1e-6), vt, -vn, 0, grain_radius, grain_mass, 0.5}};
      Grains g = initial_grains(s);
      bool touched = false;
      drive(s, g, 100000, [&](long, const Grains& state) {
        const double gap = flat - std::hypot(state.x[0], state.y[0]) - grain_radius;
        if (gap < 0) touched = true;
        return !(touched && gap > 0);
      });
      // Outgoing normal and tangential velocity in the wall's frame at the grain's position.
      const double nx = -g.x[0] / std::hypot(g.x[0], g.y[0]), ny = -g.y[0] / std::hypot(g.x[0], g.y[0]);
      const double out_n = g.vx[0] * nx + g.vy[0] * ny;
      const double out_t = g.vx[0] * ny - g.vy[0] * nx;  // along (ny, -nx) = +x at the bottom
      const double e = out_n / vn;
      const double expected_vt = vt - mu * (1 + e) * vn;
      // The tangential impulse gives the spin exactly: delta omega = R F_t dt / I = 2 delta v_t / R.
      const double expected_spin = -2 * (vt - out_t) / grain_radius;
      v.checks.push_back({"friction", "oblique sliding impact: v_t' vs v_t - mu(1+e)v_n", scheme, out_t, expected_vt,
                          "relative difference < 1e-5 (the 1000 m wall turns the normal by ~5e-7 rad)",
                          "clipped dashpot, eps 0.5, mu 0.1, v_t 1, v_n 0.1 m/s, 200 steps per collision",
                          std::abs(out_t - expected_vt) < 1e-5 * std::abs(expected_vt)});
      v.checks.push_back({"friction", "oblique sliding impact: omega' vs -2 (v_t - v_t') / R (= -2 mu (1+e) v_n / R)",
                          scheme, g.omega[0], expected_spin, "relative difference < 1e-5", "",
                          std::abs(g.omega[0] - expected_spin) < 1e-5 * std::abs(expected_spin)});
      if (is_leapfrog(scheme)) {
        const double clipped = wall.clipped_restitution();
        v.checks.push_back(
            {"clipping", "normal restitution with the attraction clipped vs closed form e*", scheme, e, clipped,
             "within 0.5% at 200 steps per collision",
             "unclipped eps = 0.5; e* = |d delta/dt (t*)| / v, t* = [pi - atan2(2 beta w, w^2 - beta^2)]/w",
             std::abs(e - clipped) < 0.005 * clipped});
      }
    }
    // A disk launched sliding on the wall: sliding stops at u0 / (3 mu g), then it rolls at 2 u0 / 3.
    {
      const double mu = 0.3, u0 = 0.5, gravity = 9.81;
      Scene s = wall_scene(scheme, flat, gravity, 0.5, mu, 5e-6);
      const double rest = grain_mass * gravity / stiffness;
      s.grains = {{0.0, -(flat - grain_radius + rest), u0, 0, 0, grain_radius, grain_mass, 0.5}};
      Grains g = initial_grains(s);
      const double stop_time = u0 / (3 * mu * gravity);
      double measured_stop = -1;
      drive(s, g, std::lround(1.5 * stop_time / 5e-6), [&](long step, const Grains& state) {
        const double slip = state.vx[0] + grain_radius * state.omega[0];
        if (measured_stop < 0 && slip < 3 * mu * gravity * 5e-6) measured_stop = static_cast<double>(step) * 5e-6;
        return true;
      });
      v.checks.push_back({"friction", "sliding disk: time when sliding stops vs u0/(3 mu g)", scheme, measured_stop,
                          stop_time, "within 1%", "u0 = 0.5 m/s, mu = 0.3",
                          std::abs(measured_stop - stop_time) < 0.01 * stop_time});
      v.checks.push_back({"friction", "sliding disk: rolling speed vs 2 u0 / 3", scheme, g.vx[0], 2 * u0 / 3,
                          "within 0.1%", "slip-only Coulomb chatters around zero slip by ~mu g dt",
                          std::abs(g.vx[0] - 2 * u0 / 3) < 1e-3 * 2 * u0 / 3});
    }
    // Energy never increases in an oblique impact, over a sweep of impact angles.
    {
      double worst = -1e300;
      for (int angle = 0; angle <= 85; angle += 5) {
        const double a = angle * std::numbers::pi / 180.0, speed = 0.2;
        Scene s = wall_scene(scheme, flat, 0.0, 0.9, 0.3,
                             linear_contact(stiffness, 0.9, grain_mass).collision_time() / 100.0);
        s.grains = {{0.0, -(flat - grain_radius - 1e-6), speed * std::sin(a), -speed * std::cos(a), 0, grain_radius,
                     grain_mass, 0.5}};
        Grains g = initial_grains(s);
        bool touched = false;
        drive(s, g, 100000, [&](long, const Grains& state) {
          const double gap = flat - std::hypot(state.x[0], state.y[0]) - grain_radius;
          if (gap < 0) touched = true;
          return !(touched && gap > 0);
        });
        const double before = 0.5 * grain_mass * speed * speed;
        const double after =
            0.5 * grain_mass * (g.vx[0] * g.vx[0] + g.vy[0] * g.vy[0]) + 0.5 * g.inertia[0] * g.omega[0] * g.omega[0];
        worst = std::max(worst, after / before - 1.0);
      }
      v.checks.push_back({"energy", "oblique impacts 0..85 deg: largest relative energy change", scheme, worst, 0.0,
                          "never increases (<= 1e-12)", "eps 0.9, mu 0.3, 100 steps per collision", worst <= 1e-12});
    }
    // Where static friction would hold: a disk on the wall at 15 degrees (tan 15 = 0.27 < mu = 0.6).
    // A disk rolls down any slope (rolling needs friction (1/3) m g sin(theta) < mu N); the
    // slip-only model has no force at zero slip, so it can only keep slip near zero by
    // chattering: the creep is the mean slip speed, and the acceleration should be rolling's
    // (2/3) g sin(theta).
    {
      const double mu = 0.6, gravity = 9.81, theta = 15 * std::numbers::pi / 180.0, step_dt = 5e-6;
      Scene s = wall_scene(scheme, flat, gravity, 0.5, mu, step_dt);
      const double rest = grain_mass * gravity * std::cos(theta) / stiffness;
      const double d = flat - grain_radius + rest;
      s.grains = {{d * std::sin(theta), -d * std::cos(theta), 0, 0, 0, grain_radius, grain_mass, 0.5}};
      Grains g = initial_grains(s);
      const long steps = 20000;
      double slip_sum = 0;
      drive(s, g, steps, [&](long, const Grains& state) {
        const double r = std::hypot(state.x[0], state.y[0]);
        const double nx = -state.x[0] / r, ny = -state.y[0] / r;
        const double vt = state.vx[0] * ny - state.vy[0] * nx;
        slip_sum += std::abs(vt + grain_radius * state.omega[0]);
        return true;
      });
      const double speed = std::hypot(g.vx[0], g.vy[0]);
      const double acceleration = speed / (steps * step_dt);
      const double rolling = 2.0 / 3.0 * gravity * std::sin(theta);
      v.checks.push_back(
          {"friction",
           "disk on a 15 deg slope (static friction would hold sliding): acceleration vs rolling (2/3) g sin", scheme,
           acceleration, rolling, "within 1%",
           "mean |slip| (the creep) = " + std::to_string(slip_sum / steps) +
               " m/s; mu g dt = " + std::to_string(mu * gravity * step_dt),
           std::abs(acceleration - rolling) < 0.01 * rolling});
    }
  }
}

void cohesion_checks(Verification& v) {
  // Pull-off force: the kernel's force between two grains at gap p/2 is -F_c = -Bo m g.
  for (double bond : {1.0, 10.0, 100.0}) {
    Scene s;
    s.gravity = 9.81;
    s.contact.stiffness = stiffness;
    s.contact.restitution = 0.9;
    s.cohesion = {bond, 5e-4};
    s.integrator.dt = 5e-6;
    s.grains = {{-(grain_radius + 1.25e-4), 0, 0, 0, 0, grain_radius, grain_mass, 0.5},
                {grain_radius + 1.25e-4, 0, 0, 0, 0, grain_radius, grain_mass, 0.5}};
    Grains g = initial_grains(s);
    double force = 0;
    with_force_kernel(s, [&](auto& kernel) {
      Accelerations a;
      kernel.compute(g, Evaluation::trial(0.0), a);
      force = grain_mass * a.ax[0];  // gravity acts along y only
      return 0;
    });
    const double fc = bond * grain_mass * 9.81;
    v.checks.push_back({"cohesion", "pull-off force at gap p/2, Bo = " + std::to_string(static_cast<int>(bond)),
                        "kernel", force, fc, "equals F_c = Bo m g to 1e-12", "pulls grain 0 towards +x",
                        std::abs(force - fc) < 1e-12 * fc});
  }
}

// ---------------------------------------------------------------------------------------------
// SUNDIALS references.

Scene pair_scene(double eps) {
  Scene s;
  s.name = "pair";
  s.gravity = 0.0;
  s.contact.stiffness = stiffness;
  s.contact.restitution = eps;
  s.integrator.dt = 1e-6;
  return s;
}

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
    v.checks.push_back({"reference",
                        "CVODE two-grain restitution error at rtol 1e-12, eps = " + std::to_string(eps).substr(0, 3),
                        "cvode-adams", tight, 1e-8, "below 1e-8, and 100x below its error at rtol 1e-8", sweep,
                        tight < 1e-8 && tight < loose / 100});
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
                        "cvode-adams", reference_spread, finest,
                        "below 1/10 of the smallest integrator error it judges (the reference column)",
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
                        "cvode-adams", reference_spread, finest,
                        "below 1/10 of the smallest integrator error it judges (the reference column)",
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
                        "cvode-adams", spread, finest, "below 1/10 of the smallest integrator error it judges",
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
    double worst = 0;
    for (std::size_t i = 0; i < 2; ++i)
      worst = std::max({worst, std::abs(g.x[i] - reference.x[i]) / grain_radius,
                        std::abs(g.vx[i] - reference.vx[i]) / 0.1, std::abs(g.vy[i] - reference.vy[i]) / 0.1});
    v.checks.push_back({"reference", "drumdem euler vs ARKODE ERKStep forward Euler (fixed step), oblique collision",
                        "euler", worst, 0.0, "identical to round-off (<= 1e-13 of the scale)",
                        "100 steps, 50 per collision", worst <= 1e-13});
  }
}

// ---------------------------------------------------------------------------------------------
// Hard cases: each must stay numerically stable (no NaN, no overlap above 10% of a radius, no
// grain leaving the drum) and its kinetic energy must not grow where the system only loses
// energy. Run with the four leapfrog schemes; Euler and the trapezoid are unstable on an
// undamped contact at every dt (the growth checks above).

struct HardCase {
  std::string name;
  Scene scene;
  bool dissipative;  // energy can only be lost: the late kinetic energy must not exceed the early one
  double duration;   // s
};

double max_overlap_fraction(const Grains& g, const Scene& scene) {
  double worst = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (scene.drum) {
      const double gap = scene.drum->radius - std::hypot(g.x[i], g.y[i]) - g.radius[i];
      worst = std::max(worst, -gap / g.radius[i]);
    }
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double gap = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) - g.radius[i] - g.radius[j];
      if (gap < 0) worst = std::max(worst, -gap / std::min(g.radius[i], g.radius[j]));
    }
  }
  return worst;
}

// Mechanical energy: kinetic (translation and spin) + gravitational + spring + cohesive well
// (U(delta) = integral from delta to p of F, negative in the well). Without dissipation it is
// conserved; with it, it can only fall.
double mechanical_energy(const Grains& g, const Scene& scene) {
  const double k = scene.contact.stiffness;
  const double fc = scene.cohesion_force(), p = scene.cohesion.range;
  double e = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    e += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) + 0.5 * g.inertia[i] * g.omega[i] * g.omega[i] +
         g.mass[i] * scene.gravity * g.y[i];
    if (scene.drum) {
      const double gap = scene.drum->radius - std::hypot(g.x[i], g.y[i]) - g.radius[i];
      if (gap < 0) e += 0.5 * k * gap * gap;
    }
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double gap = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) - g.radius[i] - g.radius[j];
      if (gap < 0) {
        // A touching pair sits at the bottom of the cohesive well, U(0) = -2/3 F_c p, plus its
        // spring; leaving that out made every new contact look like 2/3 F_c p of energy gained.
        e += 0.5 * k * gap * gap + (scene.cohesion.enabled() ? -2.0 / 3.0 * fc * p : 0.0);
      } else if (scene.cohesion.enabled() && gap < p) {
        const double u = 2 * gap / p - 1;
        e += 0.5 * fc * p * (-2.0 / 3.0 - (u * u * u / 3.0 - u));
      }
    }
  }
  return e;
}

double coordination(const Grains& g) {
  int contacts = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      contacts += std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) < g.radius[i] + g.radius[j];
  return 2.0 * contacts / static_cast<double>(g.size());
}

void hard_case_checks(Verification& v, const VerificationOptions& o) {
  const int count = o.quick ? 80 : 250;
  const double duration = o.quick ? 0.1 : 0.4;
  auto drum_scene = [&](double rpm, double eps, double mu, double k, double bond) {
    Scene s;
    s.gravity = 9.81;
    s.drum = DrumSpec{0.012, rpm};
    s.fill = FillSpec{count, 5e-4, 0.1, 4e-6, 0, 0.5, 0};
    s.contact.stiffness = k;
    s.contact.restitution = eps;
    s.contact.friction = mu;
    if (bond > 0) s.cohesion = {bond, 5e-4};
    // 50 steps per (grain-grain) collision, whatever the stiffness.
    s.integrator.dt = linear_contact(k, eps, 2e-6).collision_time() / 50;
    return s;
  };
  std::vector<HardCase> cases = {
      {"dense resting pile, stopped drum", drum_scene(0, 0.9, 0.6, 200, 0), true, duration},
      {"near-critical damping eps = 0.01", drum_scene(0, 0.01, 0.6, 200, 0), true, duration},
      // dt is sqrt(1000) times smaller: the same number of collision times would cost 30x.
      {"very stiff contacts, k = 2e5 N/m (1000x)", drum_scene(0, 0.9, 0.6, 2e5, 0), true, duration / 20},
      // The lattice fill first settles without cohesion (fill.settle), as a cohesive run does.
      // With the thesis's k = 200 N/m the pile comes to rest with overlaps of 13% of a radius:
      // cohesion pulls each grain into its contacts with up to F_c = 100 m g per neighbour
      // in range, and F_c / k = 2e-5 m = 4% of R per neighbour. That is the model, not the
      // integrator: the case uses k = 2000 N/m, which keeps the same criterion meaningful.
      {"strong cohesion Bo = 100 (k = 2000 N/m), stopped drum", drum_scene(0, 0.5, 0.6, 2000, 100), true, duration},
      {"drum at 100 rpm", drum_scene(100, 0.9, 0.6, 200, 0), false, duration},
  };
  cases[3].scene.fill->settle = 0.2;
  for (auto& hc : cases) {
    const long steps = std::lround(hc.duration / hc.scene.integrator.dt);
    for (const std::string scheme :
         {"velocity-leapfrog", "position-leapfrog", "velocity-leapfrog-predicted", "position-leapfrog-predicted"}) {
      hc.scene.integrator.scheme = scheme;
      Grains g = starting_grains(hc.scene);
      bool finite = true;
      double worst_overlap = 0, early = -1e300, late = -1e300, peak_kinetic = 0;
      const long probe = std::max(1L, steps / 200);
      drive(hc.scene, g, steps, [&](long step, const Grains& state) {
        if (step % probe) return true;
        double kinetic = 0;
        for (std::size_t i = 0; i < state.size(); ++i) {
          kinetic += 0.5 * state.mass[i] * (state.vx[i] * state.vx[i] + state.vy[i] * state.vy[i]) +
                     0.5 * state.inertia[i] * state.omega[i] * state.omega[i];
          finite = finite && std::isfinite(state.x[i] + state.vx[i] + state.omega[i]) &&
                   std::hypot(state.x[i], state.y[i]) < hc.scene.drum->radius;
        }
        worst_overlap = std::max(worst_overlap, max_overlap_fraction(state, hc.scene));
        peak_kinetic = std::max(peak_kinetic, kinetic);
        const double energy = mechanical_energy(state, hc.scene);
        if (step <= steps / 5) early = std::max(early, energy);
        if (step > steps - steps / 5) late = std::max(late, energy);
        return finite;
      });
      // The discrete energy of a leapfrog fluctuates by O(dt^2) around the true one: allow 1% of
      // the peak kinetic energy.
      const bool energy_ok = !hc.dissipative || late <= early + 0.01 * peak_kinetic;
      Check k;
      k.group = "hard cases";
      k.name = hc.name + ": largest overlap / radius";
      k.scheme = scheme;
      k.measured = worst_overlap;
      k.reference = 0.1;
      k.criterion =
          std::string("finite, inside the drum, overlap <= 10% of a radius") +
          (hc.dissipative ? ", mechanical energy in the last fifth <= first fifth (+1% of peak kinetic)" : "");
      char note[256];
      std::snprintf(note, sizeof note,
                    "%d grains, %ld steps; mechanical energy first fifth %.4g J, last %.4g J; peak kinetic %.3g J; "
                    "coordination at end %.2f",
                    count, steps, early, late, peak_kinetic, coordination(g));
      k.note = note;
      k.pass = finite && worst_overlap <= 0.1 && energy_ok;
      v.checks.push_back(k);
    }
  }
  // A resting grain must not gain energy from the friction sign flipping: a grain on the
  // bottom of a stopped drum with a 1e-6 m/s nudge. With slip-only Coulomb friction the slip
  // chatters around zero: each step the friction flips sign, and the velocity jumps by up to
  // mu g dt. The kinetic energy may rise to that chatter scale, 1/2 m (mu g dt)^2, but must not
  // grow with time.
  for (const auto& scheme : integrator_names()) {
    const double mu = 0.6, step_dt = 5e-6;
    Scene s = wall_scene(scheme, 0.05, 9.81, 0.5, mu, step_dt);
    const double rest = grain_mass * 9.81 / stiffness;
    s.grains = {{0.0, -(0.05 - grain_radius + rest), 1e-6, 0, 0, grain_radius, grain_mass, 0.5}};
    Grains g = initial_grains(s);
    const long steps = 200000;
    double early = 0, late = 0;
    drive(s, g, steps, [&](long step, const Grains& state) {
      const double kinetic = 0.5 * grain_mass * (state.vx[0] * state.vx[0] + state.vy[0] * state.vy[0]) +
                             0.5 * state.inertia[0] * state.omega[0] * state.omega[0];
      if (step <= steps / 10) early = std::max(early, kinetic);
      if (step > steps - steps / 10) late = std::max(late, kinetic);
      return true;
    });
    const double chatter = 0.5 * grain_mass * std::pow(mu * 9.81 * step_dt, 2);
    v.checks.push_back(
        {"hard cases", "friction at zero slip: largest kinetic energy in the last 0.1 s / chatter scale", scheme,
         late / chatter, 1.0, "no growth (last 0.1 s <= first 0.1 s) and below 4x the chatter scale 1/2 m (mu g dt)^2",
         "1 s at rest on the wall, nudged by 1e-6 m/s; first 0.1 s: " + std::to_string(early / chatter).substr(0, 6) +
             " x chatter scale",
         late <= early * (1 + 1e-9) && late <= 4 * chatter});
  }
}

}  // namespace

double expected_order(const std::string& scheme, const std::string& problem, const std::string& metric, double eps,
                      std::string& why) {
  (void)metric;
  const bool damped = eps < 1.0;
  AnyIntegrator integrator = make_integrator(scheme);
  return std::visit(
      [&](const auto& s) -> double {
        using S = std::decay_t<decltype(s)>;
        const double smooth = damped ? S::order_velocity_dependent : S::order_conservative;
        if (scheme == "euler") {
          why = "forward Euler: first order";
        } else if (scheme == "trapezoid") {
          why = "the thesis's trapezoid evaluates the force at x_n only: v advances by Euler, first order";
        } else if (!damped) {
          why = "leapfrog, no velocity-dependent force: second order; the elastic force is continuous at onset and end";
        } else if (problem == "in-contact") {
          why = is_predicted(scheme)
                    ? "the dashpot sees a velocity predicted to O(dt^2): second order on the smooth contact"
                    : "the dashpot sees a velocity half a step old: first order";
        }
        if (!damped || problem == "in-contact") return smooth;
        why =
            "the dashpot force jumps at contact onset and end; a step straddling them errs by O(dt) whatever the "
            "scheme";
        return std::min(smooth, 1.0);
      },
      integrator);
}

bool Verification::passed() const {
  for (const auto& l : ladders)
    if (!l.pass) return false;
  for (const auto& c : checks)
    if (!c.pass) return false;
  return true;
}

Verification run_verification(const VerificationOptions& options) {
  Verification v;
  collision_ladders(v, options);
  overlay_traces(v);
  stability_checks(v, options);
  energy_checks(v, options);
  friction_checks(v, options);
  cohesion_checks(v);
  reference_checks(v);
  hard_case_checks(v, options);
  return v;
}

}  // namespace drumdem
