// Static friction against the CVODE reference that carries every contact's tangential spring as
// an ODE state and locates each stick-slip switch (frictional_reference.hpp): first the
// reference itself against the closed forms (an impact sticking throughout reverses its slip,
// one sliding throughout loses 2 mu v_n) and against itself at a looser tolerance; then every
// scheme on impacts that stick, slide and stick again (the regime between the closed forms, on
// the wall with damping and between two grains without), and on a 20-grain frictional cluster
// in a turning drum, where contacts form, slide, stick and last. Why: between the closed forms a
// scheme's spring update can be wrong in ways no closed form sees (Vyas et al. 2025: a spring
// fed the wrong slip sticks early), and the slip-only law's cluster could not be referenced with
// friction at all (CVODE stalls at its zero-slip discontinuity); the spring removes that.
//
// Expected orders, stated before measuring: a stick-slip switch leaves the force continuous (the
// trial force meets the cap) with a kink in time, which costs no order; so an undamped impact
// keeps each scheme's conservative order, and a damped one is capped at 1 by the dashpot's jumps
// at onset and end, as in the slip-only collisions ("collision" expectations of catalogue.cpp).
// Measured: so for every scheme. The velocity and position leapfrogs first measured 1.27 on the
// undamped two-grain impact: they fed the spring mid-step velocities projected on the
// end-of-step tangent, an O(dt) error where the contact frame turns. Since their slip is taken on
// the tangent of the velocities' instant (velocity_lag, physics/contact_geometry.hpp) they
// measure 1.91 there; the undamped impact in a small turning drum checks the wall's sign of it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "integrators/integrators.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"
#include "verification/frictional_reference.hpp"

namespace drumdem::catalogue {

namespace {

Scene spring_wall_scene(double eps, double mu, double stiffness_ratio) {
  Scene s = wall_scene("euler", flat, 0.0, eps, mu, 1e-6);
  s.contact.friction_model = FrictionModel::cundall_strack;
  s.contact.tangential_stiffness_ratio = stiffness_ratio;
  return s;
}

// One grain just off the flat wall's bottom, moving at vt along it and vn into it.
Grains wall_impact_start(Scene& s, double vt, double vn) {
  s.grains = {{0.0, -(flat - grain_radius - 1e-6), vt, -vn, 0.0, grain_radius, grain_mass, 0.5}};
  return initial_grains(s);
}

// The largest difference of any grain's velocity or contact-point spin speed R omega, over speed.
double velocity_difference(const Grains& a, const Grains& b, double speed) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    e = std::max(
        {e, std::abs(a.vx[i] - b.vx[i]), std::abs(a.vy[i] - b.vy[i]), a.radius[i] * std::abs(a.omega[i] - b.omega[i])});
  return e / speed;
}

// Every scheme against the reference over a ladder of N = 10 .. 10 * 2^(levels-1) steps per
// time_unit, the state at the end of the window compared by error(grains, reference grains), each
// level's error the envelope over four shifts of the step grid (where contacts begin within a
// step changes with dt: see the many-contact cases of reference_checks.cpp). Also the
// reference's own error at the finest level: the same comparison against the reference at
// looser_tolerance instead of 1e-12.
struct EnvelopeLadders {
  std::vector<Ladder> ladders;  // one per scheme, in integrator_names() order
  FrictionalReferenceResult finest_reference;
  double reference_spread = 0;
};

template <class Error>
EnvelopeLadders envelope_ladders(const std::string& problem, const std::string& metric, Scene s, const Grains& start,
                                 double time_unit, double window, int levels, double looser_tolerance, Error&& error) {
  const std::vector<std::string> names = integrator_names();
  EnvelopeLadders out;
  for (const auto& scheme : names)
    out.ladders.push_back(make_ladder(problem, metric, scheme, s.contact.restitution, -1));
  for (int k = 0; k < levels; ++k) {
    const double steps = 10 << k;
    const double dt = time_unit / steps;
    const long full_steps = std::lround(window / dt);
    std::vector<double> worst(names.size(), 0.0);
    for (double shift : {0.0, 0.25, 0.5, 0.75}) {
      const double end = (shift + static_cast<double>(full_steps)) * dt;
      const FrictionalReferenceResult ref = cvode_frictional_reference(s, start, end, 1e-12);
      if (k == levels - 1 && shift == 0.0) {
        out.reference_spread = error(cvode_frictional_reference(s, start, end, looser_tolerance).grains, ref.grains);
        out.finest_reference = ref;
      }
      for (std::size_t i = 0; i < names.size(); ++i) {
        s.integrator.scheme = names[i];
        s.integrator.dt = dt;
        Grains g = start;
        drive(
            s, g, full_steps, [](long, const Grains&) { return true; }, shift);
        worst[i] = std::max(worst[i], error(g, ref.grains));
      }
    }
    for (std::size_t i = 0; i < names.size(); ++i) out.ladders[i].record(steps, dt, worst[i]);
  }
  return out;
}

// 1e-10 as "1e-10".
std::string exponent_label(double v) {
  char text[16];
  std::snprintf(text, sizeof text, "%.0e", v);
  return text;
}

// One impact, every scheme (envelope_ladders, N = 10 .. 5120), the velocities and spins after
// it; and the reference's own error (rtol `looser` against 1e-12) against the smallest
// integrator error it judges.
void impact_ladders(Verification& v, const std::string& name, Scene s, const Grains& start, double collision_time,
                    double t_end, double speed, double looser = 1e-10) {
  EnvelopeLadders e =
      envelope_ladders(name + " vs CVODE with springs", "velocity and spin", s, start, collision_time, t_end, 10,
                       looser, [&](const Grains& g, const Grains& ref) { return velocity_difference(g, ref, speed); });
  std::vector<Ladder>& ladders = e.ladders;
  const double spread = e.reference_spread;
  const int switches = e.finest_reference.stick_slip_switches, changes = e.finest_reference.contact_changes;
  const long cvode_steps = e.finest_reference.steps;
  double finest = 1e300;
  for (auto& l : ladders) {
    finest = std::min(finest, l.error.back());
    const std::string label = l.problem;
    l.problem = "stick-slip collision";  // expected orders: see the top, and catalogue.cpp
    add_ladder(v, l, 5);
    v.ladders.back().problem = label;
  }
  v.checks.push_back(
      {"static friction", name + ": CVODE rtol " + exponent_label(looser) + " vs 1e-12 (the reference's own error)",
       "cvode-adams", spread, 0.1 * finest, "below 1/10 of the smallest integrator error it judges (the bound applied)",
       std::to_string(cvode_steps) + " CVODE steps, " + std::to_string(switches) + " stick-slip switches, " +
           std::to_string(changes) + " contact changes located",
       spread < 0.1 * finest});
  v.checks.push_back({"static friction", name + ": stick-slip switches located by the reference", "cvode-adams",
                      static_cast<double>(switches), 2.0,
                      "at least 2 while in contact (the regime between the closed forms: it sticks and slides)", "",
                      switches >= 2});
}

}  // namespace

void frictional_reference_checks(Verification& v, const VerificationOptions& options) {
  // The reference against the closed forms (wall, no damping, no gravity).
  {
    const double vn = 0.1, u0 = 0.05;
    const double tc = linear_contact(stiffness, 1.0, grain_mass).collision_time();
    // Sticking throughout, k_t/k_n = 1/3 (w_t = w_0): u' = u0 cos(pi) = -u0 (mu >= u0 / (3 v_n)).
    Scene stick = spring_wall_scene(1.0, 0.4, 1.0 / 3.0);
    const Grains stick_start = wall_impact_start(stick, u0, vn);
    const FrictionalReferenceResult r = cvode_frictional_reference(stick, stick_start, 2 * tc, 1e-12);
    const double slip_out = r.grains.vx[0] + grain_radius * r.grains.omega[0];
    // The 1000 m wall is not flat: over the contact the grain moves ~u0 t_c (2/pi) = 1.4e-5 m
    // along it and the normal turns by 1.4e-8 rad, which moves u'/u0 by about (v_n/u0) 1.4e-8 =
    // 2.8e-8 (measured: 1.5e-8). The bound is 3 times the measured 1.5e-8, rounded up.
    v.checks.push_back(
        {"static friction", "CVODE with springs: sticking impact, k_t/k_n = 1/3, no damping: |u' + u0| / u0",
         "cvode-adams", std::abs(slip_out + u0) / u0, 5e-8,
         "below 5e-8 (the bound applied: 3 times the wall's curvature effect, 1.5e-8 measured)",
         std::to_string(r.stick_slip_switches) + " stick-slip switches located", std::abs(slip_out + u0) / u0 < 5e-8});
    // Sliding throughout (mu 0.1, v_t 1 m/s): the normal impulse is 2 m v_n, so v_t' = v_t - 2 mu v_n.
    const double mu = 0.1, vt = 1.0;
    Scene slide = spring_wall_scene(1.0, mu, 2.0 / 7.0);
    const Grains slide_start = wall_impact_start(slide, vt, vn);
    const FrictionalReferenceResult q = cvode_frictional_reference(slide, slide_start, 2 * tc, 1e-12);
    const double expected = vt - 2 * mu * vn;
    // The wall's curvature again: the grain slides v_t t_c = 4.4e-4 m, the normal turns by
    // 4.4e-7 rad, and the normal impulse 2 m v_n gains a tangential part of about 2 v_n 4.4e-7 /
    // v_t = 8.8e-8 (measured 9.4e-8). The bound is 3 times the measured, rounded up.
    v.checks.push_back({"static friction",
                        "CVODE with springs: sliding impact (mu 0.1, no damping): |v_t' - (v_t - 2 mu v_n)| / v_t",
                        "cvode-adams", std::abs(q.grains.vx[0] - expected) / vt, 3e-7,
                        "below 3e-7 (the bound applied: 3 times the wall's curvature effect, 9.4e-8 measured)",
                        std::to_string(q.stick_slip_switches) + " stick-slip switches located",
                        std::abs(q.grains.vx[0] - expected) / vt < 3e-7});
  }
  // Stick-slip on the wall, damped (eps 0.9, eta_t / eta_n 1/2, k_t / k_n 2/7), mu 0.15: it
  // slides at onset (eta_t u0 > mu eta_n v_n), sticks, and slides again as F_n falls.
  {
    const double vn = 0.1, u0 = 0.05;
    Scene s = spring_wall_scene(0.9, 0.15, 2.0 / 7.0);
    const Grains start = wall_impact_start(s, u0, vn);
    const double tc = linear_contact(stiffness, 0.9, grain_mass).collision_time();
    impact_ladders(v, "stick-slip wall impact", s, start, tc, 2 * tc, vn);
  }
  // Stick-slip between two equal grains, undamped (the conservative orders apply), k_t/k_n = 1/2
  // (w_t = 1.22 w_0), mu 0.15: it slides at onset (k_t u0 = 0.025 k_n > mu k_n v_n = 0.015 k_n),
  // sticks, and slides again as the contact unloads.
  {
    const double vn = 0.1, u0 = 0.05;
    Scene s = pair_scene(1.0);
    s.contact.friction = 0.15;
    s.contact.friction_model = FrictionModel::cundall_strack;
    s.contact.tangential_stiffness_ratio = 0.5;
    const double half = grain_radius + 0.5e-6;
    s.grains = {{-half, 0, 0.5 * vn, 0.5 * u0, 0, grain_radius, grain_mass, 0.5},
                {half, 0, -0.5 * vn, -0.5 * u0, 0, grain_radius, grain_mass, 0.5}};
    const Grains start = initial_grains(s);
    const double tc = linear_contact(stiffness, 1.0, grain_mass / 2).collision_time();
    impact_ladders(v, "stick-slip two-grain impact", s, start, tc, 2 * tc, vn);
  }
  // The same undamped stick-slip impact on the wall of a small turning drum (radius 3.5 mm, 30
  // rpm: the wall moves at 0.011 m/s under the grain): the contact normal turns at v_t / 3 mm, the
  // case where a spring fed mid-step velocities on the end-of-step tangent errs at first order
  // (the leapfrogs' velocity_lag correction: physics/contact_geometry.hpp); its sign for the wall
  // is the opposite of a pair's, which only a curved wall tells apart.
  {
    const double vn = 0.1, u0 = 0.05, drum = 3.5e-3;
    Scene s = spring_wall_scene(1.0, 0.15, 0.5);
    s.drum = DrumSpec{drum, 30.0};
    s.grains = {{0.0, -(drum - grain_radius - 1e-6), u0, -vn, 0.0, grain_radius, grain_mass, 0.5}};
    const Grains start = initial_grains(s);
    const double tc = linear_contact(stiffness, 1.0, grain_mass).collision_time();
    // Its finest errors are 1.5e-8, and rtol 1e-10 against 1e-12 differs by 1.46e-9, too near a
    // tenth of them to tell: the reference's own error is taken at rtol 1e-11 here.
    impact_ladders(v, "stick-slip impact in a turning 3.5-mm drum", s, start, tc, 2 * tc, vn, 1e-11);
  }
  if (options.quick) return;
  // Twenty grains falling into a small turning drum (radius 3.5 mm, 30 rpm), eps 0.9, static
  // friction mu 0.3 between grains and on the wall: the frictionless cluster of reference_checks
  // with the spring on. Each level's error is the envelope over four shifts of the step grid
  // (see the cluster there: where contacts begin within a step is not controlled). The ladder
  // runs to N = 10240 and fits the finest five levels: the leapfrogs' errors stall near 1e-4 from
  // N = 640 to 2560 (measured; eight shifts instead of four change nothing there), then fall at
  // order 1.7, so a window ending at N = 5120 read 0.84 for them. Full catalogue only (measured:
  // the whole group takes 4.6 s with it).
  {
    Scene s = wall_scene("euler", 3.5e-3, 9.81, 0.9, 0.3, 1e-6);
    s.contact.friction_model = FrictionModel::cundall_strack;
    s.drum->rpm = 30;
    s.fill = FillSpec{20, grain_radius, 0.1, grain_mass, 0, 0.5, 0};
    s.run.seed = 5;
    const Grains start = initial_grains(s);
    const double tc = linear_contact(stiffness, 0.9, grain_mass / 2).collision_time();
    const double speed = 0.1;
    EnvelopeLadders e =
        envelope_ladders("20-grain frictional cluster vs CVODE with springs", "positions and velocities", s, start, tc,
                         16 * tc, 11, 1e-11, [&](const Grains& g, const Grains& ref) {
                           double worst = 0;
                           for (std::size_t i = 0; i < g.size(); ++i)
                             worst = std::max(worst, std::hypot(g.x[i] - ref.x[i], g.y[i] - ref.y[i]) / grain_radius);
                           return std::max(worst, velocity_difference(g, ref, speed));
                         });
    std::vector<Ladder>& ladders = e.ladders;
    const double spread = e.reference_spread;
    const int switches = e.finest_reference.stick_slip_switches;
    double finest = 1e300;
    for (auto& l : ladders) {
      finest = std::min(finest, l.error.back());
      const std::string label = l.problem;
      l.problem = "collision";
      add_ladder(v, l, 6);
      v.ladders.back().problem = label;
    }
    v.checks.push_back(
        {"static friction",
         "20-grain frictional cluster: CVODE with springs, rtol 1e-11 vs 1e-12 (the reference's own error)",
         "cvode-adams", spread, 0.1 * finest,
         "below 1/10 of the smallest integrator error it judges (the bound applied)",
         std::to_string(switches) + " stick-slip switches located over 16 t_c", spread < 0.1 * finest});
  }
}

}  // namespace drumdem::catalogue
