// The catalogue's public entry points (catalogue.hpp): the expected orders, stated before any
// measurement, and run_verification, which runs the groups in a fixed order (that order is the
// order of the ladders and checks in the golden file and the reports). The groups themselves
// live one per file, their shared helpers in catalogue_groups.hpp.
#include "verification/catalogue.hpp"

#include <algorithm>
#include <string>
#include <type_traits>
#include <variant>

#include "integrators/integrators.hpp"
#include "verification/catalogue_groups.hpp"

namespace drumdem {

using catalogue::is_predicted;

double expected_order(const std::string& scheme, const std::string& problem, const std::string& metric, double eps,
                      std::string& why) {
  (void)metric;
  const bool damped = eps < 1.0;
  AnyIntegrator integrator = make_integrator(scheme);
  return std::visit(
      [&](const auto& s) -> double {
        using S = std::decay_t<decltype(s)>;
        const double smooth = damped ? S::order_velocity_dependent : S::order_conservative;
        if (scheme == "euler") {
          why = "forward Euler: first order";
        } else if (scheme == "trapezoid") {
          why = "the thesis's trapezoid evaluates the force at x_n only: v advances by Euler, first order";
        } else if (!damped) {
          why = "leapfrog, no velocity-dependent force: second order; the elastic force is continuous at onset and end";
        } else if (problem == "in-contact") {
          why = is_predicted(scheme)
                    ? "the dashpot sees a velocity predicted to O(dt^2): second order on the smooth contact"
                    : "the dashpot sees a velocity half a step old: first order";
        }
        if (!damped || problem == "in-contact") return smooth;
        why =
            "the dashpot force jumps at contact onset and end; a step straddling them errs by O(dt) whatever the "
            "scheme";
        return std::min(smooth, 1.0);
      },
      integrator);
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
  catalogue::cohesion_checks(v);
  catalogue::reference_checks(v);
  catalogue::hard_case_checks(v, options);
  return v;
}

}  // namespace drumdem
