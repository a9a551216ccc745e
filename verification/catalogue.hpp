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
  bool pass = false;

  void record(double steps, double step_size, double err) {
    steps_per_collision.push_back(steps);
    dt.push_back(step_size);
    error.push_back(err);
  }
};

// One scalar check against a reference, with its criterion.
struct Check {
  std::string group;  // stability, energy, friction, cohesion, clipping, ...
  std::string name;
  std::string scheme;
  double measured = 0;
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

// The expected order of a ladder, and why (stated before measuring, from the scheme's design).
double expected_order(const std::string& scheme, const std::string& problem, const std::string& metric,
                      double restitution, std::string& why);

}  // namespace drumdem
