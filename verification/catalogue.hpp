#pragma once
// The verification catalogue run by `drumdem verify`: every claim about an integrator's
// accuracy and stability, measured through the production force kernel and integrators.
#include <string>
#include <vector>

#include "verification/convergence.hpp"

namespace drumdem {

// One error-vs-dt ladder with its fitted order.
struct Ladder {
  std::string problem;  // "collision" (apart to apart) or "in-contact" (0 to t_c/2)
  std::string metric;   // restitution, duration, peak overlap, gap Linf, gap at t_c/2, velocity at t_c/2
  std::string scheme;
  double restitution = 0;
  double onset_phase = -1;  // collision only
  std::vector<double> steps_per_collision, dt, error;
  OrderFit fit;
  double expected_order = 0;
  std::string why;  // the reason for the expected order
  // Why the scheme is exact on this ladder, where its errors may sit at round-off with no
  // order to fit; empty (every ladder today): errors at round-off are not a pass.
  std::string exact;
  std::string verdict;  // why it failed, when it did: "", "NaN or missing error", ...
  bool pass = false;

  void record(double steps, double step_size, double err) {
    steps_per_collision.push_back(steps);
    dt.push_back(step_size);
    error.push_back(err);
  }
};

// One scalar check against a bound, with its criterion.
struct Check {
  std::string group;  // stability, energy, friction, cohesion, clipping, ...
  std::string name;
  std::string scheme;
  double measured = 0;
  // The value `measured` is compared with, as the criterion applies it (the report's "bound
  // applied" column): a limit it must stay below, or the value it must match within the
  // criterion's tolerance.
  double reference = 0;
  std::string criterion;  // what must hold, in words
  std::string note;
  bool pass = false;
};

// A delta(t) trace for the overlay figure.
struct Trace {
  std::string scheme;
  double restitution, steps_per_collision;
  std::vector<double> time, gap;
};

struct Verification {
  std::vector<Ladder> ladders;
  std::vector<Check> checks;
  std::vector<Trace> traces;
  std::vector<double> analytic_time, analytic_gap;  // for the overlay, same restitution
  double trace_restitution = 0;
  bool passed() const;
};

struct VerificationOptions {
  bool quick = false;
};

Verification run_verification(const VerificationOptions& options);

// The largest stable w0*dt of `scheme` on the damped oscillator with damping ratio zeta,
// derived on paper from the scheme's update formulas (the derivation is in
// stability_checks.cpp), not from its step(); 0 where it is unstable at every dt. `formula`
// names the closed form. Throws std::invalid_argument for an unknown scheme.
double derived_stability_limit(const std::string& scheme, double zeta, std::string& formula);

// The global orders the catalogue expects of each scheme on a smooth problem, stated here with
// their reasons before any measurement. The integrator headers declare the same numbers
// (order_conservative, order_velocity_dependent) for the run loop and the docs; a test checks
// that the two agree, so lowering a header's constant relaxes neither the catalogue nor the
// order pinning.
struct StatedOrders {
  const char* scheme;
  int conservative;        // no velocity-dependent force
  int velocity_dependent;  // with the dashpot, on the smooth in-contact problem
  const char* why_conservative;
  const char* why_velocity_dependent;
};
const std::vector<StatedOrders>& stated_orders();
// Throws std::invalid_argument for a scheme the catalogue states nothing about.
const StatedOrders& stated_orders_of(const std::string& scheme);

// A ladder passes when its fitted order is at least the expected one minus this: about twice
// the largest shortfall measured on the catalogue's ladders (0.92 +- 0.02 against 1, the
// 20-grain cluster with position-leapfrog-predicted; 0.923 for its peak overlap at eps 0.9,
// onset 0.9 into a step). A scheme one order lower than stated misses by 1.
inline constexpr double order_margin = 0.15;

// The expected order of a ladder, and why (stated before measuring, from the scheme's design).
// onset_phase: where the contact begins within a step, -1 where it does not apply.
double expected_order(const std::string& scheme, const std::string& problem, const std::string& metric,
                      double restitution, double onset_phase, std::string& why);

}  // namespace drumdem
