// The hard cases: dense, stiff, nearly critically damped, cohesive and fast-turning drums of
// many grains, and a grain at rest on a wall with friction. Why: the other groups use one to
// twenty grains, and the failures that matter in a production run (blow-up, overlap, energy
// gained in a pile that can only lose it) show only with many lasting contacts.
//
// Each starts from a settled pile (fill.settle: the lattice fill first falls and comes to
// rest), must stay numerically stable (no NaN, no overlap above 10% of a radius, no grain
// leaving the drum), and where the system only loses energy its mechanical energy late in the
// run must not exceed that of the settled state it started from. Starting from the lattice
// itself would compare with the energy of grains still falling, which any growth hides under.
// Run with the four leapfrog schemes; Euler and the trapezoid are unstable on an undamped
// contact at every dt (the growth checks in stability_checks.cpp). Every case runs twice: with
// the thesis's slip-only friction, and with static friction (Cundall-Strack) plus rolling
// resistance (mu_r = 0.1), whose springs must stay as stable; their stored energy is not in the
// mechanical energy compared (it is >= 0 and leaves with the contact, so leaving it out can only
// make the late energy look smaller, never hide a gain in the rest).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "integrators/integrators.hpp"
#include "integrators/settling.hpp"
#include "integrators/simulation.hpp"
#include "physics/linear_contact.hpp"
#include "scene/initial_state.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/drive.hpp"
#include "verification/energy.hpp"

namespace drumdem::catalogue {

namespace {

struct HardCase {
  std::string name;
  Scene scene;
  bool dissipative;  // energy can only be lost: the late energy must not exceed the settled start's
  double duration;   // s
  double settle;     // s of fill.settle before t = 0
};

}  // namespace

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
  // The fill falls about 5 mm (30 ms) and comes to rest within 0.2 s; the stiff case's settling
  // runs at its own dt, sqrt(1000) times smaller, so it settles for less.
  const double settle = 0.2;
  std::vector<HardCase> cases = {
      {"dense resting pile, stopped drum", drum_scene(0, 0.9, 0.6, 200, 0), true, duration, settle},
      {"near-critical damping eps = 0.01", drum_scene(0, 0.01, 0.6, 200, 0), true, duration, settle},
      // dt is sqrt(1000) times smaller: the same number of collision times would cost 30x.
      {"very stiff contacts, k = 2e5 N/m (1000x)", drum_scene(0, 0.9, 0.6, 2e5, 0), true, duration / 20, settle / 4},
      // The lattice fill first settles without cohesion (fill.settle), as a cohesive run does.
      // With the thesis's k = 200 N/m the pile comes to rest with overlaps of 13% of a radius:
      // cohesion pulls each grain into its contacts with up to F_c = 100 m g per neighbour
      // in range, and F_c / k = 2e-5 m = 4% of R per neighbour. That is the model, not the
      // integrator: the case uses k = 2000 N/m, which keeps the same criterion meaningful.
      {"strong cohesion Bo = 100 (k = 2000 N/m), stopped drum", drum_scene(0, 0.5, 0.6, 2000, 100), true, duration,
       settle},
      {"drum at 100 rpm", drum_scene(100, 0.9, 0.6, 200, 0), false, duration, settle},
  };
  std::vector<HardCase> with_springs = cases;
  for (auto& hc : with_springs) {
    // The quick catalogue's size (80 grains, 0.1 s) in both modes: the spring variants would
    // otherwise double the catalogue's time (the sanitizer job runs it twice).
    hc.scene.fill->count = std::min(hc.scene.fill->count, 80);
    hc.duration = std::min(hc.duration, hc.name.find("stiff") != std::string::npos ? 0.1 / 20 : 0.1);
    hc.name += ", static friction and rolling resistance";
    hc.scene.contact.friction_model = FrictionModel::cundall_strack;
    hc.scene.rolling.friction = 0.1;
  }
  cases.insert(cases.end(), with_springs.begin(), with_springs.end());
  for (auto& hc : cases) {
    const long steps = std::lround(hc.duration / hc.scene.integrator.dt);
    hc.scene.fill->settle = hc.settle;
    // Settled once: the settling stage does not depend on the run's scheme.
    const Grains settled_start = starting_grains(hc.scene);
    const double start_energy = mechanical_energy(settled_start, hc.scene);
    for (const std::string scheme :
         {"velocity-leapfrog", "position-leapfrog", "velocity-leapfrog-predicted", "position-leapfrog-predicted"}) {
      hc.scene.integrator.scheme = scheme;
      Grains g = settled_start;
      bool finite = true;
      double worst_overlap = 0, late = -1e300, peak_kinetic = 0;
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
        if (step > steps - steps / 5) late = std::max(late, mechanical_energy(state, hc.scene));
        return finite;
      });
      Check k;
      k.group = "hard cases";
      k.name = hc.name + ": largest overlap / radius";
      k.scheme = scheme;
      k.measured = worst_overlap;
      k.reference = 0.1;
      k.criterion = "finite, inside the drum, overlap <= 10% of a radius (the bound applied)";
      char note[320];
      std::snprintf(note, sizeof note,
                    "%d grains settled for %.3g s, then %ld steps; peak kinetic %.3g J; coordination at end %.2f",
                    hc.scene.fill->count, hc.settle, steps, peak_kinetic, coordination(g));
      k.note = note;
      k.pass = finite && worst_overlap <= 0.1;
      v.checks.push_back(k);
      if (!hc.dissipative) continue;
      // The discrete energy of a leapfrog fluctuates by O(dt^2) around the true one: allow 1% of
      // the peak kinetic energy above the settled start.
      const double allowed = start_energy + 0.01 * peak_kinetic;
      std::snprintf(note, sizeof note, "mechanical energy at the settled start %.8g J; peak kinetic %.3g J",
                    start_energy, peak_kinetic);
      v.checks.push_back({"hard cases", hc.name + ": largest mechanical energy in the last fifth (J)", scheme, late,
                          allowed,
                          "<= the settled start's energy + 1% of the peak kinetic energy (the bound applied); "
                          "the system only loses energy",
                          note, finite && late <= allowed});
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
         late / chatter, 4.0,
         "below 4x the chatter scale 1/2 m (mu g dt)^2 (the bound applied), and no growth: last 0.1 s <= first 0.1 s",
         "1 s at rest on the wall, nudged by 1e-6 m/s; first 0.1 s: " + std::to_string(early / chatter).substr(0, 6) +
             " x chatter scale",
         late <= early * (1 + 1e-9) && late <= 4 * chatter});
    // With static friction and rolling resistance the nudged grain stops: the springs hold it, no
    // chatter. (Static friction alone does not stop it: in the curved drum it rolls to and fro
    // without slipping, a pendulum, as a disk in a bowl does.)
    s.contact.friction_model = FrictionModel::cundall_strack;
    s.rolling.friction = 0.1;
    Grains held = initial_grains(s);
    double held_late = 0;
    drive(s, held, steps, [&](long step, const Grains& state) {
      if (step > steps - steps / 10)
        held_late = std::max(held_late, 0.5 * grain_mass * (state.vx[0] * state.vx[0] + state.vy[0] * state.vy[0]) +
                                            0.5 * state.inertia[0] * state.omega[0] * state.omega[0]);
      return true;
    });
    v.checks.push_back(
        {"hard cases",
         "static friction and rolling resistance at zero slip: largest kinetic energy in the last 0.1 s / "
         "chatter scale",
         scheme, held_late / chatter, 1e-6,
         "below 1e-6 of the slip-only chatter scale 1/2 m (mu g dt)^2: the springs hold the grain still",
         "the same nudged grain with friction_model = cundall-strack and mu_r = 0.1", held_late <= 1e-6 * chatter});
  }
}

}  // namespace drumdem::catalogue
