#pragma once
// Explicit Euler (thesis §3.1.1):
//   x_{n+1} = x_n + v_n dt,   v_{n+1} = v_n + f(x_n, v_n) dt   (and omega like v).
// Velocity fed to velocity-dependent forces: v_n, omega_n (the state at the start of the step).
// One force evaluation per step. First order; not symplectic: an elastic contact gains energy.
#include "core/grains.hpp"
#include "integrators/kick_drift.hpp"
#include "physics/evaluation.hpp"

namespace drumdem {

struct Euler {
  static constexpr const char* name = "euler";
  static constexpr int force_evaluations_per_step = 1;
  static constexpr int force_evaluations_at_start = 0;
  // Global order on a smooth problem, without and with velocity-dependent forces (pinned by
  // fitted slopes in tests/test_verify.cpp).
  static constexpr int order_conservative = 1;
  static constexpr int order_velocity_dependent = 1;
  static constexpr const char* velocity_feeding = "force at (x_n, v_n): the velocity at the start of the step";
  // How the contact springs (tangential, rolling) advance: the fraction of dt taken before the
  // committed force (physics/evaluation.hpp), and the slip that fraction uses.
  static constexpr double history_lead = 0.0;
  // Fraction of dt the velocities the force sees lag behind its positions: the force sees x_n and v_n: no lag. The
  // spring is fed the slip on the tangent of the velocities' instant (physics/evaluation.hpp).
  static constexpr double velocity_lag = 0.0;
  static constexpr const char* history_feeding =
      "xi_{n+1} = xi_n + u(x_n, v_n) dt: the spring advances like the positions, with the start-of-step slip (forward "
      "Euler, first order)";
  Accelerations acc;

  template <class Kernel>
  void start(Grains&, Kernel&, double) {}

  // Returns how many grains flagged(i) flagged at the end of the step (the run's fault check).
  template <class Kernel, class Flagged = NoGrainFlagged>
  std::size_t step(Grains& g, Kernel& kernel, double t, double dt, Flagged&& flagged = {}) {
    return compute_between(
        kernel, g, Evaluation::step(t, dt, history_lead, 0.0, velocity_lag), acc, NoGrainUpdate{},
        [&](std::size_t i) {
          drift_grain(g, i, dt);
          kick_grain(g, acc, i, dt);
        },
        flagged);
  }
};

}  // namespace drumdem
