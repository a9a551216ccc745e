// `drumdem verify`: the catalogue passes, and its report and figures are written.
#include <boost/test/unit_test.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "verification/catalogue.hpp"

namespace fs = std::filesystem;
using namespace drumdem;

BOOST_AUTO_TEST_SUITE(verify)

BOOST_AUTO_TEST_CASE(full_catalogue_passes) {
  const Verification v = run_verification({false});
  for (const auto& l : v.ladders)
    BOOST_CHECK_MESSAGE(l.pass, l.problem << " " << l.metric << " " << l.scheme << " eps " << l.restitution << " phase "
                                          << l.onset_phase << ": order " << l.fit.order << ", expected "
                                          << l.expected_order);
  for (const auto& c : v.checks)
    BOOST_CHECK_MESSAGE(c.pass, c.group << " " << c.scheme << " " << c.name << ": measured " << c.measured
                                        << ", reference " << c.reference << " (" << c.criterion << ")");
  // schemes x restitutions x (2 in-contact + 3 phases x 4 metrics), plus two CVODE-referenced ladders per scheme
  BOOST_TEST(v.ladders.size() == 6u * 4u * 14u + 6u * 5u);  // and five CVODE-referenced ladders per scheme
}

BOOST_AUTO_TEST_CASE(declared_orders_are_pinned_by_fitted_slopes) {
  // What each header declares (order_conservative, order_velocity_dependent) is what the fit
  // measures on the smooth in-contact problem, within 0.15: elastic for the first, damped for
  // the second.
  const Verification v = run_verification({false});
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
