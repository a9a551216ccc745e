// Accuracy regression: the full catalogue passes, and no verification ladder's errors at fixed N
// or fitted order get worse than tests/golden/verification.json (regenerate with
// `build/app/drumdem verify --write-golden tests/golden/verification.json`).
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <fstream>

#include "verification/convergence.hpp"
#include "verification/golden.hpp"

using namespace drumdem;

BOOST_AUTO_TEST_SUITE(accuracy_regression)

// The full catalogue, run once (about a minute): every ladder and check passes its own bound,
// and no ladder is worse than the golden file.
BOOST_AUTO_TEST_CASE(the_full_catalogue_passes_and_no_ladder_is_worse_than_the_golden_file) {
  std::ifstream in(DRUMDEM_SOURCE_DIR "/tests/golden/verification.json");
  BOOST_REQUIRE(in.good());
  const nlohmann::json golden = nlohmann::json::parse(in);
  const Verification v = run_verification({false});
  for (const auto& l : v.ladders)
    BOOST_CHECK_MESSAGE(l.pass, l.problem << " " << l.metric << " " << l.scheme << " eps " << l.restitution << " phase "
                                          << l.onset_phase << ": order " << l.fit.order << ", expected "
                                          << l.expected_order << " (" << l.verdict << ")");
  for (const auto& c : v.checks)
    BOOST_CHECK_MESSAGE(c.pass, c.group << " " << c.scheme << " " << c.name << ": measured " << c.measured
                                        << ", bound applied " << c.reference << " (" << c.criterion << ")");
  // schemes x restitutions x (2 in-contact + 3 phases x 4 metrics), plus two CVODE-referenced ladders per scheme
  // and five CVODE-referenced ladders per scheme, four of the sticking tangential spring (slip and
  // spring, undamped and damped), and four
  // against the CVODE reference with springs (three stick-slip impacts, the frictional cluster)
  BOOST_TEST(v.ladders.size() == 6u * 4u * 14u + 6u * 5u + 6u * 4u + 6u * 4u);
  BOOST_TEST(v.ladders.size() == golden.at("ladders").size());
  for (const auto& r : regressions(v, golden)) BOOST_ERROR(r);
}

BOOST_AUTO_TEST_CASE(the_comparison_catches_a_worse_error_and_a_lower_order) {
  Verification v = run_verification({true});
  nlohmann::json golden = golden_from(v);
  BOOST_TEST(regressions(v, golden).empty());
  Verification worse = v;
  worse.ladders[0].error[3] *= 1.05;  // N = 80
  worse.ladders[1].fit.order -= 0.2;
  const auto found = regressions(worse, golden);
  BOOST_TEST(found.size() == 2u);
}

// An error that vanishes or turns NaN, or an order that stops being fitted, is a change to
// explain, not an improvement.
BOOST_AUTO_TEST_CASE(an_error_that_vanishes_is_a_regression_not_an_improvement) {
  Verification v;
  Ladder l;
  l.problem = "in-contact";
  l.metric = "gap at t_c/2";
  l.scheme = "position-leapfrog";
  l.restitution = 0.5;
  l.onset_phase = -1;
  for (int k = 0; k < 10; ++k) l.record(10 << k, 1e-3 / (1 << k), 1e-3 / (1 << k));
  l.fit = fit_order(l.dt, l.error, 1e-12, 5);
  v.ladders.push_back(l);
  const nlohmann::json golden = golden_from(v);
  BOOST_TEST(regressions(v, golden).empty());
  Verification better = v;
  better.ladders[0].error[3] *= 0.5;  // N = 80: a real improvement
  BOOST_TEST(regressions(better, golden).empty());
  for (double now : {0.0, 1e-16, static_cast<double>(NAN)}) {
    Verification changed = v;
    changed.ladders[0].error[3] = now;
    BOOST_TEST_CONTEXT("error at N = 80 now " << now) { BOOST_TEST(regressions(changed, golden).size() == 1u); }
  }
  Verification unfitted = v;
  unfitted.ladders[0].fit = OrderFit{};
  BOOST_TEST(regressions(unfitted, golden).size() == 1u);
}

BOOST_AUTO_TEST_SUITE_END()
