#pragma once
// Position leapfrog, drift-kick-drift (thesis §3.1.3, second form; the thesis's choice):
//   x_{n+1/2} = x_n + v_n dt/2,   v_{n+1} = v_n + f(x_{n+1/2}) dt,   x_{n+1} = x_{n+1/2} + v_{n+1} dt/2.
// Velocity fed to velocity-dependent forces: v_n, omega_n, the start-of-step velocity, half a
// step behind the midpoint where the force is evaluated.
// One force evaluation per step.
#include "core/grains.hpp"
#include "integrators/kick_drift.hpp"
#include "physics/evaluation.hpp"

namespace drumdem {

struct PositionLeapfrog {
  static constexpr const char* name = "position-leapfrog";
  static constexpr int force_evaluations_per_step = 1;
  static constexpr int force_evaluations_at_start = 0;
  // Global order on a smooth problem, without and with velocity-dependent forces (pinned by
  // fitted slopes in tests/test_verify.cpp).
  static constexpr int order_conservative = 2;
  static constexpr int order_velocity_dependent = 1;
  static constexpr const char* velocity_feeding =
      "force at (x_{n+1/2}, v_n): the start-of-step velocity, half a step behind the midpoint";
  // How the contact springs (tangential, rolling) advance: the fraction of dt taken before the
  // committed force (physics/evaluation.hpp), and the slip that fraction uses.
  static constexpr double history_lead = 1.0;
  // Fraction of dt the velocities the force sees lag behind its positions: v_n is half a step behind x_{n+1/2}. The
  // spring is fed the slip on the tangent of the velocities' instant (physics/evaluation.hpp).
  static constexpr double velocity_lag = 0.5;
  static constexpr const char* history_feeding =
      "xi_{n+1/2} = xi_{n-1/2} + u_n dt before the force: the spring lives at the midpoints and the slip of v_n, "
      "on the tangent of t_n, sits at the middle of its interval (second order without a tangential dashpot; the "
      "dashpot lags half a step, first order)";
  Accelerations acc;

  template <class Kernel>
  void start(Grains&, Kernel&, double) {}

  // Returns how many grains flagged(i) flagged at the end of the step (the run's fault check).
  template <class Kernel, class Flagged = NoGrainFlagged>
  std::size_t step(Grains& g, Kernel& kernel, double t, double dt, Flagged&& flagged = {}) {
    return compute_between(
        kernel, g, Evaluation::step(t + 0.5 * dt, dt, history_lead, 0.5 * dt, velocity_lag), acc,
        [&](std::size_t i) { drift_grain(g, i, 0.5 * dt); },
        [&](std::size_t i) {
          kick_grain(g, acc, i, dt);
          drift_grain(g, i, 0.5 * dt);
        },
        flagged);
  }
};

}  // namespace drumdem
