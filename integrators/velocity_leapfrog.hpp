#pragma once
// Velocity leapfrog, kick-drift-kick (thesis §3.1.3, first form):
//   v_{n+1/2} = v_n + f_n dt/2,   x_{n+1} = x_n + v_{n+1/2} dt,   v_{n+1} = v_{n+1/2} + f_{n+1} dt/2.
// Velocity fed to velocity-dependent forces: f_{n+1} = f(x_{n+1}, v_{n+1/2}), the half-step
// velocity, because v_{n+1} is not known yet; the dashpot and friction lag half a step.
// One force evaluation per step (f_{n+1} serves the next step's first kick), plus one at start.
#include "core/grains.hpp"
#include "integrators/kick_drift.hpp"
#include "physics/evaluation.hpp"

namespace drumdem {

struct VelocityLeapfrog {
  static constexpr const char* name = "velocity-leapfrog";
  static constexpr int force_evaluations_per_step = 1;
  static constexpr int force_evaluations_at_start = 1;
  // Global order on a smooth problem, without and with velocity-dependent forces (pinned by
  // fitted slopes in tests/test_verify.cpp).
  static constexpr int order_conservative = 2;
  static constexpr int order_velocity_dependent = 1;
  static constexpr const char* velocity_feeding =
      "force at (x_{n+1}, v_{n+1/2}): the half-step velocity, half a step behind";
  // How the contact springs (tangential, rolling) advance: the fraction of dt taken before the
  // committed force (physics/evaluation.hpp), and the slip that fraction uses.
  static constexpr double history_lead = 1.0;
  // Fraction of dt the velocities the force sees lag behind its positions: v_{n+1/2} is half a step behind x_{n+1}. The
  // spring is fed the slip on the tangent of the velocities' instant (physics/evaluation.hpp).
  static constexpr double velocity_lag = 0.5;
  static constexpr const char* history_feeding =
      "xi_{n+1} = xi_n + u_{n+1/2} dt before f_{n+1}: the half-step slip at the middle of the interval, like the "
      "drift, taken on the mid-interval tangent (second order without a tangential dashpot; the dashpot lags half a "
      "step, first order)";
  Accelerations acc;

  template <class Kernel>
  void start(Grains& g, Kernel& kernel, double t) {
    kernel.compute(g, Evaluation::trial(t), acc);
  }

  // Returns how many grains flagged(i) flagged at the end of the step (the run's fault check).
  template <class Kernel, class Flagged = NoGrainFlagged>
  std::size_t step(Grains& g, Kernel& kernel, double t, double dt, Flagged&& flagged = {}) {
    return compute_between(
        kernel, g, Evaluation::step(t + dt, dt, history_lead, dt, velocity_lag), acc,
        [&](std::size_t i) {
          kick_grain(g, acc, i, 0.5 * dt);
          drift_grain(g, i, dt);
        },
        [&](std::size_t i) { kick_grain(g, acc, i, 0.5 * dt); }, flagged);
  }
};

}  // namespace drumdem
