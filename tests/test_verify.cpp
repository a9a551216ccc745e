// `drumdem verify`: its groups, its stated orders, its report and figures (the full catalogue
// runs once, in test_regression, against its own bounds and the golden file).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <type_traits>
#include <variant>

#include <nlohmann/json.hpp>

#include "integrators/integrators.hpp"
#include "integrators/stability.hpp"
#include "physics/linear_contact.hpp"
#include "verification/catalogue.hpp"
#include "verification/catalogue_groups.hpp"

namespace fs = std::filesystem;
using namespace drumdem;

BOOST_AUTO_TEST_SUITE(verify)

BOOST_AUTO_TEST_CASE(declared_orders_are_pinned_by_fitted_slopes) {
  // What the catalogue states (stated_orders, which each header's order_conservative and
  // order_velocity_dependent must equal) is what the fit measures on the smooth in-contact
  // problem, within 0.15: elastic for the first, damped for the second. Only the collision
  // ladders' group runs here (the full catalogue runs once, in test_regression).
  Verification v;
  catalogue::collision_ladders(v, {false});
  int pinned = 0;
  for (const auto& l : v.ladders) {
    if (l.problem != "in-contact") continue;
    // For the elastic contact the velocity passes through zero at t_c/2, where Euler's
    // first-order error term vanishes (it measures 2.0 there): the gap pins it instead.
    if (l.restitution == 1.0 && l.metric == "velocity at t_c/2") continue;
    BOOST_TEST_CONTEXT(l.scheme << " " << l.metric << " eps " << l.restitution) {
      BOOST_TEST(l.fit.valid());
      BOOST_TEST(std::abs(l.fit.order - l.expected_order) < 0.15);
    }
    ++pinned;
  }
  BOOST_TEST(pinned == 6 * (2 * 3 + 1));
}

// The catalogue states its expected orders itself; the headers' declarations must agree, in
// both directions (every scheme stated, every stated scheme an integrator).
BOOST_AUTO_TEST_CASE(headers_declare_the_orders_the_catalogue_states) {
  const auto names = integrator_names();
  BOOST_TEST(stated_orders().size() == names.size());
  for (const auto& name : names) {
    AnyIntegrator integrator = make_integrator(name);
    std::visit(
        [&](const auto& s) {
          using S = std::decay_t<decltype(s)>;
          const StatedOrders& stated = stated_orders_of(name);
          BOOST_TEST_CONTEXT(name) {
            BOOST_TEST(S::order_conservative == stated.conservative);
            BOOST_TEST(S::order_velocity_dependent == stated.velocity_dependent);
          }
        },
        integrator);
  }
  BOOST_CHECK_THROW(stated_orders_of("no-such-scheme"), std::invalid_argument);
}

namespace {
// A ladder of N = 10 .. 5120 whose errors fall at exactly the given order.
Ladder synthetic_ladder(const std::string& scheme, double order, double eps) {
  Ladder l = catalogue::make_ladder("in-contact", "gap at t_c/2", scheme, eps, -1);
  for (int k = 0; k < 10; ++k) {
    const double n = 10 << k;
    l.record(n, 1.0 / n, 1e-2 * std::pow(10.0 / n, order));
  }
  return l;
}
Ladder judged(const Ladder& l) {
  Verification v;
  catalogue::add_ladder(v, l, 5);
  return v.ladders.back();
}
}  // namespace

BOOST_AUTO_TEST_CASE(a_ladder_needs_finite_errors_and_its_order) {
  // position-leapfrog-predicted, damped, in contact: expected 2.
  const Ladder good = synthetic_ladder("position-leapfrog-predicted", 2.0, 0.5);
  BOOST_TEST(judged(good).pass);
  BOOST_TEST(judged(good).expected_order == 2.0);
  // One order low fails, as does an order just below the margin.
  BOOST_TEST(!judged(synthetic_ladder("position-leapfrog-predicted", 1.0, 0.5)).pass);
  BOOST_TEST(!judged(synthetic_ladder("position-leapfrog-predicted", 2.0 - order_margin - 0.02, 0.5)).pass);
  BOOST_TEST(judged(synthetic_ladder("position-leapfrog-predicted", 2.0 - order_margin + 0.02, 0.5)).pass);
  // A NaN anywhere fails: in the fit window, at its end (where "error > floor" would quietly
  // end the window), and among the coarse levels left out of the fit.
  for (int k : {9, 7, 2}) {
    Ladder nan = good;
    nan.error[k] = NAN;
    BOOST_TEST_CONTEXT("NaN at level " << k) {
      BOOST_TEST(!judged(nan).fit.valid());
      BOOST_TEST(!judged(nan).pass);
    }
  }
  Ladder missing = good;
  missing.error.pop_back();
  BOOST_TEST(!judged(missing).pass);
}

BOOST_AUTO_TEST_CASE(round_off_errors_pass_only_where_the_scheme_is_stated_exact) {
  Ladder flat = synthetic_ladder("velocity-leapfrog", 0.0, 1.0);
  for (double& e : flat.error) e = 1e-15;
  BOOST_TEST(!judged(flat).fit.valid());
  BOOST_TEST(!judged(flat).pass);
  flat.exact = "a test's reason";
  BOOST_TEST(judged(flat).pass);
  // Stated exact, but one error in the window above round-off: not exact.
  flat.error[8] = 1e-6;
  BOOST_TEST(!judged(flat).pass);
}

// The limits derived on paper agree with the spectral radius of each scheme's own step() (a
// scheme changed to be less stable fails here and in the catalogue's bisection).
BOOST_AUTO_TEST_CASE(derived_stability_limits_agree_with_each_step) {
  for (const auto& scheme : integrator_names())
    for (double eps : {1.0, 0.9, 0.5, 0.1, 0.01}) {
      const LinearContact c = linear_contact(200.0, eps, 4e-6);
      const double zeta = c.beta() / c.natural_frequency();
      std::string formula;
      const double derived = derived_stability_limit(scheme, zeta, formula);
      BOOST_TEST_CONTEXT(scheme << " eps " << eps << " zeta " << zeta << ": " << formula) {
        BOOST_TEST(std::abs(linear_stability_limit(scheme, zeta) - derived) <= 1e-6 * std::max(derived, 1e-3));
      }
    }
  // Hand values: the README's 1.615 and 1.316 at eps = 0.5 (zeta = 0.2155).
  std::string formula;
  const double zeta = -std::log(0.5) / std::sqrt(std::pow(std::acos(-1.0), 2) + std::pow(std::log(0.5), 2));
  BOOST_TEST(std::abs(derived_stability_limit("velocity-leapfrog", zeta, formula) - 1.6151) < 1e-3);
  BOOST_TEST(std::abs(derived_stability_limit("position-leapfrog-predicted", zeta, formula) - 1.3158) < 1e-3);
  BOOST_TEST(std::abs(derived_stability_limit("euler", zeta, formula) - 2 * zeta) < 1e-12);
}

BOOST_AUTO_TEST_CASE(command_writes_report_json_and_figures, *boost::unit_test::label("integration")) {
  const fs::path out = fs::temp_directory_path() / ("drumdem-verify-" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string command = std::string(DRUMDEM_BINARY) + " verify --quick --out " + out.string() + " > /dev/null";
  BOOST_TEST(std::system(command.c_str()) == 0);
  for (const char* f :
       {"verify.json", "report.md", "convergence_restitution.png", "convergence_in_contact.png", "overlay_gap.png"})
    BOOST_TEST(fs::exists(out / f), f);
  std::ifstream in(out / "verify.json");
  const auto j = nlohmann::json::parse(in);
  BOOST_TEST(j["passed"].get<bool>());
  BOOST_TEST(j["ladders"].size() > 10u);
  fs::remove_all(out);
}

BOOST_AUTO_TEST_SUITE_END()
