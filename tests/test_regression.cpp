// Accuracy regression: every verification ladder's errors at fixed N and fitted order must not
// get worse than tests/golden/verification.json (regenerate with
// `build/app/drumdem verify --write-golden tests/golden/verification.json`).
#include <boost/test/unit_test.hpp>

#include <fstream>

#include "verification/golden.hpp"

using namespace drumdem;

BOOST_AUTO_TEST_SUITE(accuracy_regression)

BOOST_AUTO_TEST_CASE(no_ladder_is_worse_than_the_golden_file) {
  std::ifstream in(DRUMDEM_SOURCE_DIR "/tests/golden/verification.json");
  BOOST_REQUIRE(in.good());
  const nlohmann::json golden = nlohmann::json::parse(in);
  const Verification v = run_verification({false});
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

BOOST_AUTO_TEST_SUITE_END()
