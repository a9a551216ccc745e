// Static friction (Cundall-Strack) and rolling resistance (EPSD) against the closed forms of
// MODEL.md §3b, through the production kernel and integrators: a disk on a slope below and above
// tan(theta) = 3 mu, at rest and rolling under rolling resistance, held and sliding under a
// tangential load, the tangential oscillation at w_t and its damping, the sticking impact's full
// reversal, the sliding impact's slip-only closed form, slide to roll (the velocity-Verlet
// failure of Vyas et al. 2025 sticks it early), energy over impact angles 0..89 deg, and the
// order of each scheme on the sticking spring. Why: a spring carried as contact history has its
// own update in each scheme (history_lead); these are the results that pin it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "core/grains.hpp"
#include "integrators/integrators.hpp"
#include "integrators/stability.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"

namespace drumdem::catalogue {

namespace {

constexpr double g_acc = 9.81;
constexpr double step_dt = 5e-6;  // 89 steps per wall collision at eps 0.5
// The slope closed forms hold to 7e-6 relative for every scheme (the 1000 m wall's curvature:
// the slope turns as the disk moves); the bound is 2.5 times that, rounded up.
constexpr double slope_tolerance = 2e-5;
const std::string slope_criterion = "within 2e-5 relative";

Scene static_scene(const std::string& scheme, double eps, double mu, double dt, double rolling = 0) {
  Scene s = wall_scene(scheme, flat, g_acc, eps, mu, dt);
  s.contact.friction_model = FrictionModel::cundall_strack;
  s.rolling.friction = rolling;
  return s;
}

// A grain resting (at the overlap its weight gives) on the flat wall where the wall's slope is
// theta: the centre at angle theta from the bottom.
void place_on_slope(Scene& s, double theta) {
  const double rest = grain_mass * s.gravity * std::cos(theta) / s.contact.stiffness;
  const double d = flat - grain_radius + rest;
  s.grains = {{d * std::sin(theta), -d * std::cos(theta), 0, 0, 0, grain_radius, grain_mass, 0.5}};
}

// Velocity along the slope (down-slope positive) and the contact point's slip.
struct SlopeMotion {
  double speed, slip;
};
SlopeMotion slope_motion(const Grains& g) {
  const double r = std::hypot(g.x[0], g.y[0]);
  const double nx = -g.x[0] / r, ny = -g.y[0] / r;
  const double along = g.vx[0] * ny - g.vy[0] * nx;  // along (ny, -nx), up-slope for theta > 0 ... sign below
  return {-along, along + grain_radius * g.omega[0]};
}

std::string fixed(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// The disk's motion on a slope over `steps` steps, measured over their second half (the
// springs start at zero, so the first instants are a transient at w_t): acceleration along the
// slope, mean |slip|, spin-up rate; and the final down-slope speed.
struct SlopeRun {
  double acceleration, mean_slip, spin_rate, speed;
};
SlopeRun run_on_slope(Scene s, double theta, long steps) {
  place_on_slope(s, theta);
  Grains g = initial_grains(s);
  double slip_sum = 0, half_speed = 0, half_spin = 0;
  drive(s, g, steps, [&](long step, const Grains& state) {
    if (step == steps / 2) {
      half_speed = slope_motion(state).speed;
      half_spin = state.omega[0];
    }
    if (step > steps / 2) slip_sum += std::abs(slope_motion(state).slip);
    return true;
  });
  const double half = static_cast<double>(steps - steps / 2) * s.integrator.dt;
  const SlopeMotion m = slope_motion(g);
  return {(m.speed - half_speed) / half, slip_sum / static_cast<double>(steps - steps / 2),
          (g.omega[0] - half_spin) / half, m.speed};
}

// The wall's tangential mode for the catalogue's grain (I = m R^2 / 2): m_t* = m/3, k_t, and
// eta_t = (eta_t/eta_n) eta_n with the wall's eta_n.
LinearContact wall_tangential_mode(const Scene& s) {
  const double eta_n = linear_contact(s.contact.stiffness, s.contact.restitution, grain_mass).eta;
  return {grain_mass / 3.0, s.contact.tangential_stiffness(), s.contact.tangential_damping_ratio * eta_n};
}

// A disk resting on the bottom of the flat wall (no slope), its contact point slipping at u0
// along +x: it sticks, and the slip oscillates at w_t, u(t) = u0 e^{-bt}(cos w t - (b/w) sin w t).
Grains sticking_disk(Scene& s, double u0) {
  place_on_slope(s, 0.0);
  s.grains[0].vx = u0;
  return initial_grains(s);
}
double contact_slip(const Grains& g) { return g.vx[0] + grain_radius * g.omega[0]; }
double sticking_slip(const LinearContact& mode, double u0, double t) {
  const double w = mode.damped_frequency(), b = mode.beta();
  return u0 * std::exp(-b * t) * (std::cos(w * t) - b / w * std::sin(w * t));
}

// Runs one grain into the flat wall (from just outside it) until it leaves; returns it then.
Grains impact(const Scene& s, double vt, double vn, double spin = 0) {
  Scene scene = s;
  scene.gravity = 0;
  scene.grains = {{0.0, -(flat - grain_radius - 1e-6), vt, -vn, spin, grain_radius, grain_mass, 0.5}};
  Grains g = initial_grains(scene);
  bool touched = false;
  drive(scene, g, 1000000, [&](long, const Grains& state) {
    const double gap = flat - std::hypot(state.x[0], state.y[0]) - grain_radius;
    if (gap < 0) touched = true;
    return !(touched && gap > 0);
  });
  return g;
}

double kinetic_energy(const Grains& g) {
  double e = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    e += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) + 0.5 * g.inertia[i] * g.omega[i] * g.omega[i];
  return e;
}

// The largest |u' + u0| / u0 each scheme may make on the sticking reversal at 200 steps per
// collision: 2.5 times the error measured on the development machine, given beside each. Euler
// and the trapezoid gain energy on an undamped contact (first order); the leapfrogs start the
// spring at the surfaces' meeting (HistoryAdvance) and are nearly exact.
double reversal_error_bound(const std::string& scheme) {
  if (scheme == "euler" || scheme == "trapezoid") return 2.5 * 0.0250;
  if (scheme == "velocity-leapfrog") return 2.5 * 1.5e-8;
  if (scheme == "position-leapfrog") return 2.5 * 1.2e-7;
  if (scheme == "velocity-leapfrog-predicted") return 2.5 * 1.5e-6;
  if (scheme == "position-leapfrog-predicted") return 2.5 * 2.1e-6;
  throw std::invalid_argument("no sticking reversal error bound for scheme '" + scheme + "'");
}

}  // namespace

void static_friction_checks(Verification& v, const VerificationOptions& /*options*/) {
  // 0.05 s in both modes: the 1000 m wall's curvature error grows with the distance rolled.
  const long slope_steps = 10000;
  for (const auto& scheme : integrator_names()) {
    // Below tan(theta) = 3 mu a disk rolls without slipping at (2/3) g sin(theta); the spring
    // holds the slip at its elastic creep (the slip-only law chatters at ~mu g dt instead).
    {
      const double mu = 0.6, theta = 15 * std::numbers::pi / 180.0;
      const SlopeRun r = run_on_slope(static_scene(scheme, 0.5, mu, step_dt), theta, slope_steps);
      const double rolling = 2.0 / 3.0 * g_acc * std::sin(theta);
      v.checks.push_back({"static friction", "disk on a 15 deg slope, mu 0.6 (tan < 3 mu): acceleration vs (2/3) g sin",
                          scheme, r.acceleration, rolling, slope_criterion,
                          "mean |slip| " + fixed(r.mean_slip, 3) +
                              " m/s (slip-only chatter ~ mu g dt = " + fixed(mu * g_acc * step_dt, 3) + ")",
                          std::abs(r.acceleration - rolling) < slope_tolerance * rolling});
      v.checks.push_back({"static friction", "disk on a 15 deg slope, mu 0.6: mean |slip| (no chatter)", scheme,
                          r.mean_slip, 1e-3 * mu * g_acc * step_dt, "below 0.1% of the slip-only chatter mu g dt",
                          "over the second half of the run; measured 1.4e-11 m/s for every scheme",
                          r.mean_slip < 1e-3 * mu * g_acc * step_dt});
    }
    // Above tan(theta) = 3 mu it slides: a = g (sin - mu cos), alpha = 2 mu g cos / R.
    {
      const double mu = 0.1, theta = 30 * std::numbers::pi / 180.0;
      const SlopeRun r = run_on_slope(static_scene(scheme, 0.5, mu, step_dt), theta, slope_steps);
      const double sliding = g_acc * (std::sin(theta) - mu * std::cos(theta));
      const double spin = 2 * mu * g_acc * std::cos(theta) / grain_radius;
      v.checks.push_back({"static friction",
                          "disk on a 30 deg slope, mu 0.1 (tan > 3 mu): acceleration vs g (sin - mu cos)", scheme,
                          r.acceleration, sliding, slope_criterion, "",
                          std::abs(r.acceleration - sliding) < slope_tolerance * sliding});
      v.checks.push_back({"static friction", "disk on a 30 deg slope, mu 0.1: spin-up vs 2 mu g cos / R", scheme,
                          std::abs(r.spin_rate), spin, slope_criterion, "",
                          std::abs(std::abs(r.spin_rate) - spin) < slope_tolerance * spin});
    }
    // Rolling resistance: at rest while tan(theta) <= mu_r, else rolling at (2/3) g (sin - mu_r cos).
    {
      const double mu = 0.6, mu_r = 0.2;
      const SlopeRun rest =
          run_on_slope(static_scene(scheme, 0.5, mu, step_dt, mu_r), 8 * std::numbers::pi / 180.0, slope_steps);
      const double free_fall_speed =
          g_acc * std::sin(8 * std::numbers::pi / 180.0) * static_cast<double>(slope_steps) * step_dt;
      v.checks.push_back({"rolling resistance", "disk on an 8 deg slope, mu_r 0.2 (tan < mu_r): speed after the run",
                          scheme, std::abs(rest.speed), 1e-3 * free_fall_speed,
                          "below 0.1% of the speed rolling would reach", "at rest",
                          std::abs(rest.speed) < 1e-3 * free_fall_speed});
      const double theta = 20 * std::numbers::pi / 180.0;
      const SlopeRun roll = run_on_slope(static_scene(scheme, 0.5, mu, step_dt, mu_r), theta, slope_steps);
      const double expected = 2.0 / 3.0 * g_acc * (std::sin(theta) - mu_r * std::cos(theta));
      v.checks.push_back({"rolling resistance",
                          "disk on a 20 deg slope, mu_r 0.2: acceleration vs (2/3) g (sin - mu_r cos)", scheme,
                          roll.acceleration, expected, slope_criterion, "",
                          std::abs(roll.acceleration - expected) < slope_tolerance * expected});
    }
    // A tangential load below mu F_n is held; above it the disk slides at the Coulomb force.
    // Rolling resistance mu_r = 0.9 keeps the disk from rolling, so the load is all tangential.
    {
      const double mu = 0.3, mu_r = 0.9;
      const SlopeRun held =
          run_on_slope(static_scene(scheme, 0.5, mu, step_dt, mu_r), 10 * std::numbers::pi / 180.0, slope_steps);
      const double scale = g_acc * std::sin(10 * std::numbers::pi / 180.0) * static_cast<double>(slope_steps) * step_dt;
      v.checks.push_back({"static friction", "tangential load m g sin 10 deg < mu F_n (mu 0.3): speed after the run",
                          scheme, std::abs(held.speed), 1e-3 * scale, "below 0.1% of the free slide's speed",
                          "held still", std::abs(held.speed) < 1e-3 * scale});
      const double theta = 25 * std::numbers::pi / 180.0;
      const SlopeRun slide = run_on_slope(static_scene(scheme, 0.5, mu, step_dt, mu_r), theta, slope_steps);
      const double expected = g_acc * (std::sin(theta) - mu * std::cos(theta));
      v.checks.push_back({"static friction",
                          "tangential load above mu F_n (25 deg, mu 0.3): acceleration vs g (sin - mu cos)", scheme,
                          slide.acceleration, expected, slope_criterion, "spin held by mu_r 0.9",
                          std::abs(slide.acceleration - expected) < slope_tolerance * expected});
    }
    // Slide to roll (Vyas et al. 2025: velocity Verlet feeding a half-step slip to a full-step
    // spring sticks grains early): sliding stops at u0 / (3 mu g), then rolling at 2 u0 / 3.
    {
      const double mu = 0.3, u0 = 0.5;
      Scene s = static_scene(scheme, 0.5, mu, step_dt);
      place_on_slope(s, 0.0);
      s.grains[0].vx = u0;
      Grains g = initial_grains(s);
      const double stop_time = u0 / (3 * mu * g_acc);
      double measured_stop = -1;
      drive(s, g, std::lround(1.5 * stop_time / step_dt), [&](long step, const Grains& state) {
        const double slip = state.vx[0] + grain_radius * state.omega[0];
        if (measured_stop < 0 && slip < 3 * mu * g_acc * step_dt) measured_stop = static_cast<double>(step) * step_dt;
        return true;
      });
      v.checks.push_back({"static friction", "slide to roll: time when sliding stops vs u0/(3 mu g)", scheme,
                          measured_stop, stop_time, "within 1%", "u0 = 0.5 m/s, mu = 0.3",
                          std::abs(measured_stop - stop_time) < 0.01 * stop_time});
      v.checks.push_back({"static friction", "slide to roll: rolling speed vs 2 u0 / 3", scheme, g.vx[0], 2 * u0 / 3,
                          "within 0.01%", "a spring that sticks early would keep more speed",
                          std::abs(g.vx[0] - 2 * u0 / 3) < 1e-4 * 2 * u0 / 3});
    }

    // Sticking throughout, no damping, k_t/k_n = 1/3 (w_t = w_0): the contact point's slip
    // leaves reversed, u' = u0 cos(pi w_t / w_0) = -u0 (needs mu >= (k_t/k_n) u0 / v_n).
    {
      const double vn = 0.1, u0 = 0.05;
      Scene s = static_scene(scheme, 1.0, 0.4, linear_contact(stiffness, 1.0, grain_mass).collision_time() / 200.0);
      s.contact.tangential_stiffness_ratio = 1.0 / 3.0;
      const Grains g = impact(s, u0, vn);
      const double out = contact_slip(g);
      const double bound = reversal_error_bound(scheme);
      v.checks.push_back({"static friction", "sticking impact, k_t/k_n = 1/3, no damping: outgoing slip vs -u0", scheme,
                          out, -u0, "|u' + u0| <= " + fixed(bound, 3) + " u0",
                          "v_n 0.1, u0 0.05 m/s, mu 0.4, 200 steps per collision; |u' + u0| / u0 = " +
                              fixed(std::abs(out + u0) / u0, 3),
                          std::abs(out + u0) <= bound * u0});
    }
    // Gross sliding (small mu): the slip-only closed form v_t' = v_t - mu (1 + e*) v_n.
    {
      const double mu = 0.1, vn = 0.1, vt = 1.0;
      Scene s = static_scene(scheme, 0.5, mu, linear_contact(stiffness, 0.5, grain_mass).collision_time() / 200.0);
      s.contact.clip_attractive = true;
      const Grains g = impact(s, vt, vn);
      const double expected = vt - mu * (1 + linear_contact(stiffness, 0.5, grain_mass).clipped_restitution()) * vn;
      v.checks.push_back({"static friction", "sliding impact (mu 0.1): v_t' vs v_t - mu (1 + e*) v_n", scheme, g.vx[0],
                          expected, "within 4e-4 of v_t' (2.5 times Euler's 1.5e-4, the largest measured)",
                          "clipped dashpot, eps 0.5, v_n 0.1, v_t 1 m/s",
                          std::abs(g.vx[0] - expected) < 4e-4 * expected});
    }
    // No energy gain at any impact angle 0..89 deg, on the wall and between two grains, at 50
    // and 200 steps per collision (a peer's wall history gained up to 34% in grazing impacts).
    {
      double worst = -1e300;
      int worst_angle = -1;
      for (const double steps : {50.0, 200.0})
        for (int angle = 0; angle < 90; ++angle) {
          const double a = angle * std::numbers::pi / 180.0, speed = 0.2;
          const double dt = linear_contact(stiffness, 0.9, grain_mass).collision_time() / steps;
          Scene s = static_scene(scheme, 0.9, 0.3, dt, 0.1);
          s.gravity = 0;
          s.grains = {{0.0, -(flat - grain_radius - 1e-6), speed * std::sin(a), -speed * std::cos(a), 0, grain_radius,
                       grain_mass, 0.5}};
          Grains wall_grain = initial_grains(s);
          const double before_wall = kinetic_energy(wall_grain);
          wall_grain = impact(s, speed * std::sin(a), speed * std::cos(a));
          Scene p = s;
          p.drum.reset();
          // Surfaces just touching (gap 0): at any angle below 90 deg they close at once.
          p.grains = {{-grain_radius, 0, speed * std::cos(a), speed * std::sin(a), 0, grain_radius, grain_mass, 0.5},
                      {grain_radius, 0, 0, 0, 0, grain_radius, grain_mass, 0.5}};
          p.integrator.dt = linear_contact(stiffness, 0.9, grain_mass / 2).collision_time() / steps;
          Grains pair = initial_grains(p);
          const double before_pair = kinetic_energy(pair);
          bool touched = false;
          drive(p, pair, 200000, [&](long, const Grains& state) {
            const double gap = std::hypot(state.x[0] - state.x[1], state.y[0] - state.y[1]) - 2 * grain_radius;
            if (gap < 0) touched = true;
            return !(touched && gap > 0);
          });
          for (const double change :
               {kinetic_energy(wall_grain) / before_wall - 1, kinetic_energy(pair) / before_pair - 1})
            if (change > worst) {
              worst = change;
              worst_angle = angle;
            }
        }
      v.checks.push_back({"energy",
                          "static friction and rolling resistance, impacts 0..89 deg: largest relative energy change",
                          scheme, worst, 1e-12, "never increases (<= 1e-12)",
                          "wall and pair, eps 0.9, mu 0.3, mu_r 0.1, 50 and 200 steps per collision; worst at " +
                              std::to_string(worst_angle) + " deg",
                          worst <= 1e-12});
    }
    // Stability of the tangential mode on a real contact: bisection on w_t dt where a sticking,
    // damped contact (k_t = 4 k_n, so the tangential mode binds before the normal one) stops
    // decaying, against the limit of the spring model (integrators/stability.cpp).
    {
      Scene s = static_scene(scheme, 0.5, 1e6, step_dt);
      s.contact.tangential_stiffness_value = 4 * stiffness;
      const LinearContact mode = wall_tangential_mode(s);
      const double w = mode.natural_frequency(), zeta = mode.beta() / w;
      const double predicted = spring_stability_limit(scheme, zeta);
      auto decays = [&](double w_dt) {
        Scene t = s;
        t.integrator.dt = w_dt / w;
        Grains g = sticking_disk(t, 1e-3);
        double late = 0;
        bool finite = true;
        drive(t, g, 4000, [&](long step, const Grains& state) {
          finite = std::isfinite(state.vx[0]) && std::isfinite(state.omega[0]);
          if (step > 3000) late = std::max(late, std::abs(contact_slip(state)));
          return finite;
        });
        return finite && late < 1e-3;  // below the starting slip: decaying
      };
      double lo = 0.01, hi = 4.0;
      if (!decays(lo)) lo = hi = 0;
      for (int k = 0; k < 30 && hi > 0; ++k) {
        const double mid = 0.5 * (lo + hi);
        (decays(mid) ? lo : hi) = mid;
      }
      v.checks.push_back({"stability", "largest stable w_t dt, sticking tangential spring, eps 0.5", scheme, lo,
                          predicted, "kernel bisection within 1% of the spring model's limit (or both 0)",
                          "zeta_t = " + fixed(zeta) + ", k_t = 4 k_n; the spring advances by history_lead",
                          predicted == 0 ? lo <= 0.011 : std::abs(lo - predicted) < 0.01 * predicted});
    }
  }
  // The order of each scheme on the sticking spring: |slip(T) - closed form| at T = 2.3 periods,
  // and the spring the kernel holds then against its own closed form, xi(t) = (u0 / w_d)
  // e^(-beta t) sin(w_d t), at the instant that spring belongs to: stated here for each scheme
  // from its update formulas (integrators/*.hpp), not read from its constants, so that a changed
  // history_lead or a new contact's lost onset credit shows as a lost order.
  // eps 0.9 (zeta_t = 0.054): with heavier damping (eps 0.5) the velocity leapfrogs' first- and
  // second-order errors cancel at the coarse levels (measured: flat 1.2e-4 from 25 to 100 steps
  // per period, order 1 only past 400), which no fit window should have to hide.
  // Where the spring stands after a step ending at t, in steps from t: Euler and the trapezoid
  // add dt u_n to xi_n (t); the velocity leapfrog adds dt u_{n+1/2} before f_{n+1} (t); the
  // position leapfrog's spring lives at the midpoints (t - dt/2); velocity-leapfrog-predicted
  // adds u* dt/2 after its end-of-step force (t + dt/2); position-leapfrog-predicted the same
  // after its midpoint force (t).
  auto spring_instant = [](const std::string& scheme) {
    if (scheme == "position-leapfrog") return -0.5;
    if (scheme == "velocity-leapfrog-predicted") return 0.5;
    return 0.0;
  };
  for (const auto& scheme : integrator_names())
    for (const double eps : {1.0, 0.9}) {
      Ladder l = make_ladder("tangential", "slip at 2.3 periods of w_t", scheme, eps, -1);
      Ladder spring = make_ladder("tangential", "spring at 2.3 periods of w_t", scheme, eps, -1);
      const double u0 = 1e-3;
      // 40 ... 1280 steps per period in both modes (cheap: one grain), so that the golden file's
      // reference levels (80 and 1280) are on the ladder; the fit leaves out the coarsest (40),
      // where Euler's growth on the undamped spring, (1 + (w dt)^2)^(n/2), is already 3x.
      for (int k = 1; k < 7; ++k) {
        const double per_period = 20.0 * std::pow(2.0, k);
        Scene s = static_scene(scheme, eps, 0.6, step_dt);
        const LinearContact mode = wall_tangential_mode(s);
        const double w = mode.damped_frequency();
        const double period = 2 * std::numbers::pi / w;
        s.integrator.dt = period / per_period;
        const long steps = std::lround(2.3 * per_period);
        Grains g = sticking_disk(s, u0);
        double held = 0;
        drive(
            s, g, steps, [](long, const Grains&) { return true; }, 0.0,
            [&](const ContactHistory& history) { held = history.wall_values.at(0); });
        const double t = static_cast<double>(steps) * s.integrator.dt;
        l.record(per_period, s.integrator.dt, std::abs(contact_slip(g) - sticking_slip(mode, u0, t)) / u0);
        const double at = t + spring_instant(scheme) * s.integrator.dt;
        // At the bottom of the drum t = (-n_y, n_x) = (-1, 0): the spring counts the slip along -x.
        const double exact = -u0 / w * std::exp(-mode.beta() * at) * std::sin(w * at);
        spring.record(per_period, s.integrator.dt, std::abs(held - exact) / (u0 / w));
      }
      add_ladder(v, l, 1);
      add_ladder(v, spring, 1);
    }
}

}  // namespace drumdem::catalogue
