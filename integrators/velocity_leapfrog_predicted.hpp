#pragma once
// Velocity leapfrog with a predicted end-of-step velocity (a variant beyond the thesis):
//   v_{n+1/2} = v_n + a_n dt/2,  x_{n+1} = x_n + v_{n+1/2} dt,
//   a_{n+1} = f(x_{n+1}, v*)/m,  v* = v_{n+1/2} + a_n dt/2,
//   v_{n+1} = v_{n+1/2} + a_{n+1} dt/2.
// The plain velocity leapfrog feeds v_{n+1/2}, half a step behind x_{n+1}; v* is within O(dt^2)
// of v(t_{n+1}), which restores second order on a smooth damped contact without an extra
// force evaluation. One force evaluation per step, plus one at start.
#include "core/grains.hpp"
#include "integrators/kick_drift.hpp"
#include "integrators/predicted_velocity.hpp"
#include "physics/evaluation.hpp"

namespace drumdem {

struct VelocityLeapfrogPredicted {
  static constexpr const char* name = "velocity-leapfrog-predicted";
  static constexpr int force_evaluations_per_step = 1;
  static constexpr int force_evaluations_at_start = 1;
  // Global order on a smooth problem, without and with velocity-dependent forces (pinned by
  // fitted slopes in tests/test_verify.cpp).
  static constexpr int order_conservative = 2;
  static constexpr int order_velocity_dependent = 2;
  static constexpr const char* velocity_feeding =
      "force at (x_{n+1}, v_{n+1/2} + a_n dt/2): the end-of-step velocity predicted from the last acceleration";
  // How the contact springs (tangential, rolling) advance: the fraction of dt taken before the
  // committed force (physics/evaluation.hpp), and the slip that fraction uses.
  static constexpr double history_lead = 0.5;
  // Fraction of dt the velocities the force sees lag behind its positions: v* is predicted at the instant of x_{n+1}.
  // The spring is fed the slip on the tangent of the velocities' instant (physics/evaluation.hpp).
  static constexpr double velocity_lag = 0.0;
  static constexpr const char* history_feeding =
      "xi advances by u* dt/2 before and after each force, u* the slip at the predicted velocity: the trapezoid rule "
      "between consecutive evaluations (second order)";
  Accelerations acc;
  PredictedVelocity predicted;

  template <class Kernel>
  void start(Grains& g, Kernel& kernel, double t) {
    kernel.compute(g, Evaluation::trial(t), acc);
  }

  // Returns how many grains flagged(i) flagged at the end of the step (the run's fault check).
  template <class Kernel, class Flagged = NoGrainFlagged>
  std::size_t step(Grains& g, Kernel& kernel, double t, double dt, Flagged&& flagged = {}) {
    kick(g, acc, 0.5 * dt);
    drift(g, dt);
    predicted.predict(g, acc, 0.5 * dt);
    predicted.swap_into(g);
    kernel.compute(g, Evaluation::step(t + dt, dt, history_lead, dt, velocity_lag), acc);
    predicted.swap_into(g);
    kick(g, acc, 0.5 * dt);
    return count_flagged(g.size(), flagged);
  }
};

}  // namespace drumdem
