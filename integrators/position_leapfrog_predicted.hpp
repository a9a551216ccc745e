#pragma once
// Position leapfrog with a predicted midpoint velocity (a variant beyond the thesis):
//   x_{n+1/2} = x_n + v_n dt/2,
//   f = f(x_{n+1/2}, v*),  v* = v_n + a_{n-1/2} dt/2  (the previous step's acceleration),
//   v_{n+1} = v_n + f dt,  x_{n+1} = x_{n+1/2} + v_{n+1} dt/2.
// The thesis's position leapfrog feeds v_n, half a step behind the midpoint, which makes the
// damped contact first order; v* is within O(dt^2) of v(t_{n+1/2}), which restores second
// order on a smooth contact at no extra force evaluation.
// One force evaluation per step, plus one at start (a_{-1/2} := f(x_0, v_0)).
#include "core/grains.hpp"
#include "integrators/kick_drift.hpp"
#include "integrators/predicted_velocity.hpp"
#include "physics/evaluation.hpp"

namespace drumdem {

struct PositionLeapfrogPredicted {
  static constexpr const char* name = "position-leapfrog-predicted";
  static constexpr int force_evaluations_per_step = 1;
  static constexpr int force_evaluations_at_start = 1;
  // Global order on a smooth problem, without and with velocity-dependent forces (pinned by
  // fitted slopes in tests/test_verify.cpp).
  static constexpr int order_conservative = 2;
  static constexpr int order_velocity_dependent = 2;
  static constexpr const char* velocity_feeding =
      "force at (x_{n+1/2}, v_n + a_{n-1/2} dt/2): the midpoint velocity predicted from the previous acceleration";
  // How the contact springs (tangential, rolling) advance: the fraction of dt taken before the
  // committed force (physics/evaluation.hpp), and the slip that fraction uses.
  static constexpr double history_lead = 0.5;
  // Fraction of dt the velocities the force sees lag behind its positions: the predicted velocity is at the instant of
  // the positions. The spring is fed the slip on the tangent of the velocities' instant (physics/evaluation.hpp).
  static constexpr double velocity_lag = 0.0;
  static constexpr const char* history_feeding =
      "xi advances by u* dt/2 before and after each midpoint force, u* the slip at the predicted midpoint velocity: "
      "the trapezoid rule between consecutive midpoints (second order)";
  Accelerations acc;
  PredictedVelocity predicted;

  template <class Kernel>
  void start(Grains& g, Kernel& kernel, double t) {
    kernel.compute(g, Evaluation::trial(t), acc);
  }

  // Returns how many grains flagged(i) flagged at the end of the step (the run's fault check).
  template <class Kernel, class Flagged = NoGrainFlagged>
  std::size_t step(Grains& g, Kernel& kernel, double t, double dt, Flagged&& flagged = {}) {
    drift(g, 0.5 * dt);
    predicted.predict(g, acc, 0.5 * dt);
    predicted.swap_into(g);
    kernel.compute(g, Evaluation::step(t + 0.5 * dt, dt, history_lead, 0.5 * dt, velocity_lag), acc);
    predicted.swap_into(g);
    kick(g, acc, dt);
    drift(g, 0.5 * dt);
    return count_flagged(g.size(), flagged);
  }
};

}  // namespace drumdem
