// The catalogue's public entry points (catalogue.hpp): the expected orders, stated here before
// any measurement (not read from the integrator headers, which a test holds to agree), and
// run_verification, which runs the groups in a fixed order (that order is the order of the
// ladders and checks in the golden file and the reports). The groups themselves live one per
// file, their shared helpers in catalogue_groups.hpp.
#include "verification/catalogue.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "verification/catalogue_groups.hpp"

namespace drumdem {

const std::vector<StatedOrders>& stated_orders() {
  static const std::vector<StatedOrders> orders{
      {"euler", 1, 1, "forward Euler: first order", "forward Euler: first order"},
      {"trapezoid", 1, 1, "the thesis's trapezoid evaluates the force at x_n only: v advances by Euler, first order",
       "the thesis's trapezoid evaluates the force at x_n only: v advances by Euler, first order"},
      {"velocity-leapfrog", 2, 1,
       "leapfrog, no velocity-dependent force: second order; the elastic force is continuous at onset and end",
       "the dashpot sees a velocity half a step old: first order"},
      {"position-leapfrog", 2, 1,
       "leapfrog, no velocity-dependent force: second order; the elastic force is continuous at onset and end",
       "the dashpot sees a velocity half a step old: first order"},
      {"velocity-leapfrog-predicted", 2, 2,
       "leapfrog, no velocity-dependent force: second order; the elastic force is continuous at onset and end",
       "the dashpot sees a velocity predicted to O(dt^2): second order on the smooth contact"},
      {"position-leapfrog-predicted", 2, 2,
       "leapfrog, no velocity-dependent force: second order; the elastic force is continuous at onset and end",
       "the dashpot sees a velocity predicted to O(dt^2): second order on the smooth contact"},
  };
  return orders;
}

const StatedOrders& stated_orders_of(const std::string& scheme) {
  for (const auto& s : stated_orders())
    if (scheme == s.scheme) return s;
  throw std::invalid_argument("the verification catalogue states no orders for scheme '" + scheme + "'");
}

double expected_order(const std::string& scheme, const std::string& problem, const std::string& metric, double eps,
                      double onset_phase, std::string& why) {
  const StatedOrders& stated = stated_orders_of(scheme);
  if (eps >= 1.0) {
    why = stated.why_conservative;
    return stated.conservative;
  }
  if (problem == "in-contact" || problem == "tangential") {
    why = stated.why_velocity_dependent;
    return stated.velocity_dependent;
  }
  // Measured on every damped restitution and onset inside a step: order 2.00 +- 0.01. At onset
  // on a step end (phase 0) the first evaluation in contact sits on the jump itself, at gap 0
  // to round-off, and which side it lands on is luck: velocity-leapfrog-predicted at eps 0.9
  // measures order 1.0 there, so no cancellation is claimed.
  if (metric == "restitution" && stated.velocity_dependent >= 2 && onset_phase > 0) {
    why =
        "restitution, onset inside a step: the O(dt) errors at the dashpot jumps at onset and end are equal and "
        "opposite and cancel in the outgoing velocity; with the dashpot fed a velocity predicted to O(dt^2), what "
        "remains is second order";
    return 2;
  }
  why = std::string(stated.velocity_dependent >= 2 && metric == "restitution" ? "onset on a step end: " : "") +
        "the dashpot force jumps at contact onset and end; a step straddling them errs by O(dt) whatever the "
        "scheme";
  return std::min(stated.velocity_dependent, 1);
}

bool Verification::passed() const {
  for (const auto& l : ladders)
    if (!l.pass) return false;
  for (const auto& c : checks)
    if (!c.pass) return false;
  return true;
}

Verification run_verification(const VerificationOptions& options) {
  Verification v;
  catalogue::collision_ladders(v, options);
  catalogue::overlay_traces(v);
  catalogue::stability_checks(v, options);
  catalogue::energy_checks(v, options);
  catalogue::friction_checks(v, options);
  catalogue::static_friction_checks(v, options);
  catalogue::cohesion_checks(v);
  catalogue::reference_checks(v);
  catalogue::hard_case_checks(v, options);
  catalogue::frictional_reference_checks(v, options);
  return v;
}

}  // namespace drumdem
