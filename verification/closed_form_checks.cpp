// Closed forms with friction and cohesion on a flat wall: an oblique sliding impact, the clipped
// restitution, slip to rolling, energy over a sweep of impact angles, a disk on a slope, and the
// pull-off force. Why: the collision ladders have neither tangential forces nor cohesion; these
// are the analytic results that pin those effects as the integrators and the kernel see them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/grains.hpp"
#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"

namespace drumdem::catalogue {

// Closed forms with friction and cohesion, 2D disks (I = m R^2 / 2), on a flat wall (a drum of
// radius 1000 m: its curvature over a contact is below 1e-6).

namespace {
// The largest |e - e*| each scheme may make on the clipped oblique impact at 200 steps per
// collision (eps 0.5): 2.5 times the error measured on the development machine, given beside
// each. First order for every scheme here (the clipped force still jumps at onset).
double clipped_restitution_error_bound(const std::string& scheme) {
  if (scheme == "euler") return 2.5 * 0.0148;
  if (scheme == "trapezoid") return 2.5 * 0.0073;
  if (scheme == "velocity-leapfrog") return 2.5 * 1.03e-4;
  if (scheme == "position-leapfrog") return 2.5 * 2.02e-3;
  if (scheme == "velocity-leapfrog-predicted") return 2.5 * 3.5e-4;
  if (scheme == "position-leapfrog-predicted") return 2.5 * 1.55e-3;
  throw std::invalid_argument("no clipped restitution error bound for scheme '" + scheme + "'");
}
}  // namespace

void friction_checks(Verification& v, const VerificationOptions&) {
  const LinearContact wall = linear_contact(stiffness, 0.5, grain_mass);
  const double dt = wall.collision_time() / 200.0;
  for (const auto& scheme : integrator_names()) {
    // Oblique impact in gross sliding, with the attraction clipped so that |F_n| = F_n: the
    // tangential impulse is then exactly mu times the normal one at every evaluation, so
    // v_t' = v_t - mu (1 + e) v_n and omega' = -2 mu (1 + e) v_n / R with e the outgoing
    // normal restitution. The reference takes e from the requested eps = 0.5 (the clipped
    // closed form e*), not from the run: the scheme's own restitution error |e - e*| then
    // enters as mu v_n |e - e*| in v_t' and 2 mu v_n |e - e*| / R in omega', and is bounded
    // per scheme by clipped_restitution_error_bound.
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
      const double clipped = wall.clipped_restitution();
      const double allowed = clipped_restitution_error_bound(scheme);
      const double expected_vt = vt - mu * (1 + clipped) * vn;
      const double expected_spin = -2 * mu * (1 + clipped) * vn / grain_radius;
      // The 1000 m wall turns the normal by ~5e-7 rad over the contact: 1e-5 relative.
      const double vt_bound = mu * vn * allowed + 1e-5 * std::abs(expected_vt);
      const double spin_bound = 2 * mu * vn * allowed / grain_radius + 1e-5 * std::abs(expected_spin);
      char note[200];
      std::snprintf(note, sizeof note,
                    "clipped dashpot, eps 0.5 (e* = %.6f), mu 0.1, v_t 1, v_n 0.1 m/s, 200 steps per collision; the "
                    "scheme's |e - e*| = %.3g (bound %.3g)",
                    clipped, std::abs(e - clipped), allowed);
      const std::string criterion_vt = "|difference| <= mu v_n " + std::to_string(allowed).substr(0, 7) +
                                       " + 1e-5 |v_t'| = " + std::to_string(vt_bound).substr(0, 8);
      const std::string criterion_spin = "|difference| <= 2 mu v_n " + std::to_string(allowed).substr(0, 7) +
                                         " / R + 1e-5 |omega'| = " + std::to_string(spin_bound).substr(0, 8);
      v.checks.push_back({"friction", "oblique sliding impact: v_t' vs v_t - mu(1+e*)v_n, e* from the requested eps",
                          scheme, out_t, expected_vt, criterion_vt, note, std::abs(out_t - expected_vt) <= vt_bound});
      v.checks.push_back(
          {"friction", "oblique sliding impact: omega' vs -2 mu (1+e*) v_n / R, e* from the requested eps", scheme,
           g.omega[0], expected_spin, criterion_spin, "", std::abs(g.omega[0] - expected_spin) <= spin_bound});
      if (is_leapfrog(scheme)) {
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
      v.checks.push_back({"energy", "oblique impacts 0..85 deg: largest relative energy change", scheme, worst, 1e-12,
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

}  // namespace drumdem::catalogue
