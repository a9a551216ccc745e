// Richardson extrapolation, observed order and GCI (studies/richardson) on ladders whose answer
// is known: generated from f0 + C h^p with noise of known size, oscillatory and noise-dominated
// ladders that must be flagged rather than fitted, and the analytic two-grain collision.
#include <boost/test/unit_test.hpp>

#include <array>

#include <cmath>
#include <ostream>
#include <random>
#include <set>
#include <utility>

#include "studies/richardson.hpp"
#include "studies/study_analysis.hpp"
#include "studies/study_file.hpp"
#include "studies/study_report.hpp"
#include "test_support.hpp"

#include <nlohmann/json.hpp>
#include "verification/two_grain_collision.hpp"

using drumdem::ConvergenceVerdict;
using drumdem::estimate_convergence;
using drumdem::LadderLevel;

namespace drumdem {
inline std::ostream& operator<<(std::ostream& out, ConvergenceVerdict v) { return out << to_string(v); }
}  // namespace drumdem

namespace {

// Five levels, h = h1 2^k: f0 + C h^p (+ sign^k for an oscillating ladder) plus N(0, sigma).
std::vector<LadderLevel> ladder(double f0, double C, double p, double sigma, std::mt19937_64& rng,
                                double oscillation = 1.0, int levels = 5, double h1 = 1e-5) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<LadderLevel> out;
  for (int k = 0; k < levels; ++k) {
    const double h = h1 * std::pow(2.0, k);
    const double value = f0 + C * std::pow(oscillation, k) * std::pow(h, p) + (sigma > 0 ? sigma * noise(rng) : 0.0);
    out.push_back({h, value, sigma});
  }
  return out;
}

// A completed study point as run_point records it, with what the analysis reads (one force
// evaluation a step).
nlohmann::json completed_point(double dt, nlohmann::json observables, nlohmann::json uncertainties, double wall_seconds,
                               double steps) {
  return {{"status", "completed"},
          {"observables", std::move(observables)},
          {"uncertainties", std::move(uncertainties)},
          {"wall_seconds", wall_seconds},
          {"force_evaluations", steps},
          {"simulated_time", 1.0},
          {"steps", steps},
          {"dt", dt},
          {"profile", {{"depth_over_R", nlohmann::json::array()}, {"velocity", nlohmann::json::array()}}}};
}

// The dt ladder 24 - 3 (dt / 4e-5)^0.5 deg on five levels (2.5e-6 ... 4e-5 s), each with
// `noise` deg of uncertainty; tolerance 0.8 deg.
std::pair<drumdem::Study, std::vector<nlohmann::json>> half_order_ladder(double noise,
                                                                         std::array<double, 5> offsets = {}) {
  const std::string text = std::string("name = \"ladder\"\nscene = \"") + DRUMDEM_SOURCE_DIR +
                           "/scenes/small-drum.toml\"\nallow_coarse_dt = true\nverification = \"none\"\n"
                           "[sweep]\n\"integrator.dt\" = [2.5e-6, 5e-6, 1e-5, 2e-5, 4e-5]\n"
                           "[reference]\n\"integrator.dt\" = 2.5e-6\n[tolerance]\nangle_global_deg = 0.8\n";
  drumdem::Study study = drumdem::load_study_from_string(text, fs::path(DRUMDEM_SOURCE_DIR) / "studies/x.toml");
  std::vector<nlohmann::json> points;
  for (std::size_t k = 0; k < study.points.size(); ++k) {
    const double dt = study.points[k].settings.front().second.number;
    points.push_back(completed_point(dt, {{"angle_global_deg", 24.0 - 3.0 * std::sqrt(dt / 4e-5) + offsets.at(k)}},
                                     {{"angle_global_deg", noise}}, 1.0, 1.0 / dt));
  }
  return {std::move(study), std::move(points)};
}

}  // namespace

BOOST_AUTO_TEST_SUITE(richardson)

// In a partial report (a study not finished), a configuration with one seed failed and another
// not run yet is failed, whichever seed comes first: the failure is what there is to say.
BOOST_AUTO_TEST_CASE(a_failed_seed_outweighs_a_pending_one, *boost::unit_test::label("unit")) {
  const std::string text =
      std::string("name = \"seeds\"\nscene = \"") + DRUMDEM_SOURCE_DIR +
      "/scenes/small-drum.toml\"\nallow_coarse_dt = true\nverification = \"none\"\n"
      "seeds = [1, 2]\n[sweep]\n\"integrator.dt\" = [1e-5, 2e-5]\n[tolerance]\nangle_global_deg = 1.0\n";
  const drumdem::Study study = drumdem::load_study_from_string(text, fs::path(DRUMDEM_SOURCE_DIR) / "studies/x.toml");
  BOOST_TEST_REQUIRE(study.points.size() == 4u);
  std::vector<nlohmann::json> points(4);
  for (const auto& p : study.points) {
    // Configuration 0: seed 1 pending, seed 2 failed; configuration 1 the other way round.
    const bool pending = (p.configuration == 0) == (p.seed == 1);
    points[static_cast<std::size_t>(p.index)] = {{"status", pending ? "pending" : "failed"},
                                                 {"diagnostic", pending ? "not run yet" : "a fault"}};
  }
  const auto analysis = drumdem::analyse_study(study, points);
  BOOST_TEST_REQUIRE(analysis.configurations.size() == 2u);
  for (const auto& c : analysis.configurations) {
    BOOST_TEST(drumdem::to_string(c.status) == "failed", c.index);
    BOOST_TEST(c.diagnostic == "a fault", c.index);
  }
}

// Two swept keys that end alike (contact.friction and rolling.friction) are named in full in a
// family, so that a report's rows say which friction is which; a key unlike the others keeps its
// short name. (Before, both were "friction": "friction 0.6, ..., friction 0.1".)
BOOST_AUTO_TEST_CASE(a_family_names_two_swept_keys_that_end_alike_in_full, *boost::unit_test::label("unit")) {
  const std::string text = std::string("name = \"laws\"\nscene = \"") + DRUMDEM_SOURCE_DIR +
                           "/scenes/small-drum.toml\"\nallow_coarse_dt = true\nverification = \"none\"\n"
                           "[set]\n\"contact.friction_model\" = \"cundall-strack\"\n"
                           "[sweep]\n\"contact.friction\" = [0.6]\n\"rolling.friction\" = [0.0, 0.1]\n"
                           "\"drum.rpm\" = [30.0]\n\"integrator.dt\" = [1e-5, 2e-5]\n"
                           "[tolerance]\nangle_global_deg = 1.0\n";
  const drumdem::Study study = drumdem::load_study_from_string(text, fs::path(DRUMDEM_SOURCE_DIR) / "studies/x.toml");
  std::vector<nlohmann::json> points;
  for (const auto& p : study.points)
    points.push_back(completed_point(p.settings.back().second.number, {{"angle_global_deg", 24.0}},
                                     {{"angle_global_deg", 0.1}}, 1.0, 1e5));
  const auto analysis = drumdem::analyse_study(study, points);
  std::set<std::string> families;
  for (const auto& c : analysis.configurations) families.insert(c.family);
  const std::set<std::string> expected{"contact.friction 0.6, rpm 30, rolling.friction 0",
                                       "contact.friction 0.6, rpm 30, rolling.friction 0.1"};
  BOOST_TEST(families == expected, boost::test_tools::per_element());
  BOOST_TEST(drumdem::setting_name("drum.rpm", std::vector<std::string>{"drum.rpm", "integrator.dt"}) == "rpm");
}

BOOST_AUTO_TEST_CASE(noiseless_power_laws_give_their_order_limit_and_coefficient_to_round_off) {
  std::mt19937_64 rng(1);
  for (double p : {0.5, 1.0, 2.0, 3.0}) {
    const double C = 3.0 / std::pow(1e-5, p);  // f(h1) - f0 = 3
    const auto e = estimate_convergence(ladder(23.8, C, p, 0.0, rng));
    BOOST_TEST_REQUIRE(e.fitted(), e.explanation);
    BOOST_TEST(std::abs(e.order - p) < 1e-8, e.order);
    BOOST_TEST(std::abs(e.limit - 23.8) < 1e-8, e.limit);
    BOOST_TEST(std::abs(e.coefficient / C - 1) < 1e-8);
    BOOST_TEST(e.asymptotic);
    BOOST_TEST(e.safety_factor == 1.25);
    // GCI = 1.25 |f1 - f2| / (2^p - 1) = 1.25 * 3 (2^p - 1) / (2^p - 1) = 3.75: 1.25 times the
    // finest level's true error.
    BOOST_TEST(std::abs(e.gci_fine - 1.25 * 3.0) < 1e-6, e.gci_fine);
    BOOST_TEST(std::abs(*e.h_for_error(0.3) / (1e-5 * std::pow(0.1, 1.0 / p)) - 1) < 1e-8);
  }
  // Three levels determine the fit exactly, on a ladder of unequal ratios too.
  const std::vector<LadderLevel> three = {{1e-5, 1 + 2 * 1.0, 0}, {3e-5, 1 + 2 * 9.0, 0}, {4e-5, 1 + 2 * 16.0, 0}};
  const auto e = estimate_convergence(three);
  BOOST_TEST_REQUIRE(e.fitted(), e.explanation);
  BOOST_TEST(std::abs(e.order - 2) < 1e-8);
  BOOST_TEST(std::abs(e.limit - 1) < 1e-8);
}

// A noisy measure with no uncertainty of its own (one plug depth per run) on three levels: the
// fit goes through them exactly, which says nothing of their noise. Its order and limit carry no
// error bar (NaN), and it is not taken as shown to be in the asymptotic range (Fs = 3). The same
// values called deterministic (uncertainty 0) keep the exact fit with Fs = 1.25.
BOOST_AUTO_TEST_CASE(three_levels_without_uncertainties_fit_exactly_with_no_error_bar_and_fs_3) {
  // f = 1 + 2e5 h: order 1, limit 1; GCI of the finest = Fs |5 - 3| / (2 - 1).
  const std::vector<LadderLevel> unknown = {{1e-5, 3, NAN}, {2e-5, 5, NAN}, {4e-5, 9, NAN}};
  const auto e = estimate_convergence(unknown);
  BOOST_TEST_REQUIRE(e.fitted(), e.explanation);
  BOOST_TEST(std::abs(e.order - 1) < 1e-8);
  BOOST_TEST(std::abs(e.limit - 1) < 1e-8);
  BOOST_TEST(std::isnan(e.order_uncertainty));
  BOOST_TEST(std::isnan(e.limit_uncertainty));
  BOOST_TEST(!e.asymptotic);
  BOOST_TEST(e.safety_factor == 3.0);
  BOOST_TEST(std::abs(e.gci_fine - 3.0 * 2) < 1e-8, e.gci_fine);
  BOOST_TEST(contains(e.explanation, "no error bar"), e.explanation);
  BOOST_TEST(!contains(e.explanation, "nan"), e.explanation);

  // Four such levels (f = 1 + 2e5 h off by +-0.01): the fit has a degree of freedom, and the
  // uncertainties come from the scatter about it.
  const std::vector<LadderLevel> four = {{1e-5, 3.01, NAN}, {2e-5, 4.99, NAN}, {4e-5, 9.01, NAN}, {8e-5, 16.99, NAN}};
  const auto s = estimate_convergence(four);
  BOOST_TEST_REQUIRE(s.fitted(), s.explanation);
  BOOST_TEST(s.levels_used == 4, s.explanation);
  BOOST_TEST(std::abs(s.order - 1) < 0.05, s.order);
  BOOST_TEST((std::isfinite(s.order_uncertainty) && s.order_uncertainty > 0), s.order_uncertainty);
  BOOST_TEST((std::isfinite(s.limit_uncertainty) && s.limit_uncertainty > 0), s.limit_uncertainty);

  std::vector<LadderLevel> exact = unknown;
  for (auto& l : exact) l.uncertainty = 0;
  const auto d = estimate_convergence(exact);
  BOOST_TEST_REQUIRE(d.fitted(), d.explanation);
  BOOST_TEST(d.order_uncertainty == 0.0);
  BOOST_TEST(d.limit_uncertainty == 0.0);
  BOOST_TEST(d.asymptotic);
  BOOST_TEST(d.safety_factor == 1.25);
}

// The stated uncertainties hold the truth as often as they say: over 400 ladders per order, the
// 2-sigma intervals of p and f0 hold the generating values in about 95 % of them (the binomial
// spread over 400 draws is about 1 %).
BOOST_AUTO_TEST_CASE(two_sigma_intervals_of_order_and_limit_hold_the_truth_about_95_percent_of_the_time) {
  for (double p : {0.5, 1.0, 2.0}) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(p * 1000));
    const double C = 3.0 / std::pow(1e-5, p);
    // The noise is 5 % of the finest difference: every difference is resolved.
    const double sigma = 0.05 * 3.0 * (std::pow(2.0, p) - 1.0);
    int p_inside = 0, limit_inside = 0, fitted = 0;
    const int draws = 400;
    for (int d = 0; d < draws; ++d) {
      const auto e = estimate_convergence(ladder(23.8, C, p, sigma, rng));
      if (!e.fitted()) continue;
      ++fitted;
      p_inside += std::abs(e.order - p) <= 2 * e.order_uncertainty;
      limit_inside += std::abs(e.limit - 23.8) <= 2 * e.limit_uncertainty;
    }
    BOOST_TEST_MESSAGE("p = " << p << ": " << fitted << " fitted, p inside 2 sigma " << p_inside << ", f0 inside "
                              << limit_inside);
    BOOST_TEST(fitted == draws);
    BOOST_TEST(p_inside >= 0.92 * draws);
    BOOST_TEST(p_inside <= 0.99 * draws);
    BOOST_TEST(limit_inside >= 0.92 * draws);
    BOOST_TEST(limit_inside <= 0.99 * draws);
  }
}

BOOST_AUTO_TEST_CASE(oscillatory_noise_dominated_divergent_and_short_ladders_are_named_not_fitted) {
  std::mt19937_64 rng(7);
  const double C = 3.0 / 1e-5;
  BOOST_TEST(estimate_convergence(ladder(23.8, C, 1.0, 0.01, rng, -1.0)).verdict == ConvergenceVerdict::oscillatory);
  // Differences of 3e-4 .. 5e-3 against a noise of 0.1.
  BOOST_TEST(estimate_convergence(ladder(23.8, 1e-4 / 1e-5, 1.0, 0.1, rng)).verdict ==
             ConvergenceVerdict::noise_dominated);
  // Growing as h shrinks: f = f0 + C h^-1.
  BOOST_TEST(estimate_convergence(ladder(23.8, 3e-5, -1.0, 0.001, rng)).verdict == ConvergenceVerdict::divergent);
  BOOST_TEST(estimate_convergence(ladder(23.8, C, 1.0, 0.0, rng, 1.0, 2)).verdict ==
             ConvergenceVerdict::too_few_levels);
  // A second power at the coarse end (f0 + C h + D h^2, the quadratic term 4 times the linear
  // one at the coarsest level, a quarter of it at the finest): one power law cannot fit all five
  // levels, so the coarsest are left out, and the finest levels extrapolate to f0.
  std::vector<LadderLevel> mixed;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int k = 0; k < 5; ++k) {
    const double x = std::pow(2.0, k);
    mixed.push_back({1e-5 * x, 24.0 + 0.4 * x + 0.1 * x * x + 0.002 * unit(rng), 0.002});
  }
  const auto e = estimate_convergence(mixed);
  BOOST_TEST_MESSAGE("mixed powers: " << e.explanation << "; limit " << e.limit << " +- " << e.limit_uncertainty
                                      << ", GCI " << e.gci_fine);
  BOOST_TEST_REQUIRE(e.fitted(), e.explanation);
  BOOST_TEST(e.levels == 5);
  BOOST_TEST(e.levels_used < 5);
  BOOST_TEST(contains(e.explanation, "coarsest level(s) left out"), e.explanation);
  BOOST_TEST(std::abs(e.limit - 24.0) <= e.gci_fine, e.limit);
}

// Where the limit is known exactly: the two-grain collision's restitution as dt -> 0 is the
// analytic one (MODEL.md section 5). For every scheme, a ladder of 100 to 1600 steps per
// collision extrapolates to it within the finest level's GCI.
BOOST_AUTO_TEST_CASE(the_two_grain_collision_extrapolates_to_the_analytic_restitution_within_its_gci) {
  for (const std::string scheme : {"euler", "trapezoid", "velocity-leapfrog", "position-leapfrog",
                                   "velocity-leapfrog-predicted", "position-leapfrog-predicted"}) {
    std::vector<LadderLevel> levels;
    double expected = 0;
    for (double steps : {1600.0, 800.0, 400.0, 200.0, 100.0}) {
      drumdem::CollisionSetup setup;
      setup.scheme = scheme;
      setup.steps_per_collision = steps;
      setup.onset_phase = 0.0;
      const auto outcome = drumdem::collide(setup);
      levels.push_back({outcome.dt, outcome.restitution, 0.0});
      expected = outcome.expected_restitution;
    }
    const auto e = estimate_convergence(levels);
    BOOST_TEST_MESSAGE(scheme << ": " << e.explanation << "; limit " << e.limit << " vs " << expected << ", GCI "
                              << e.gci_fine << ", finest error " << levels[0].value - expected);
    BOOST_TEST_REQUIRE(e.fitted(), scheme << ": " << e.explanation);
    BOOST_TEST(std::abs(e.limit - expected) <= e.gci_fine, scheme);
    BOOST_TEST(std::abs(levels[0].value - expected) <= e.gci_fine, scheme);  // what the GCI is for
  }
}

// The study's analysis on a dt ladder whose observable follows 24 - 3 (dt / 4e-5)^0.5 deg exactly
// (half an order: the slow approach that makes the finest run a poor reference). Against the
// finest run, dt = 1e-5 s looks within a tolerance of 0.8 deg (its error against 2.5e-6 s is
// 0.75); against the extrapolated limit it is 1.5 deg off, and only 2.5e-6 s (0.75 off) is within.
// The finest dt's GCI, 1.25 x 0.311 / (2^0.5 - 1) = 0.94 deg, exceeds the tolerance: the study
// says it cannot certify, and predicts the dt that would: (0.8 / (1.25 |C|))^2 with
// |C| = 3 / sqrt(4e-5), 1.82e-6 s.
BOOST_AUTO_TEST_CASE(a_study_measures_its_dt_selection_against_the_extrapolated_limit) {
  const auto [study, points] = half_order_ladder(0.0);
  const auto analysis = drumdem::analyse_study(study, points);
  BOOST_TEST_REQUIRE(analysis.convergence.size() == 1u);
  const auto& c = analysis.convergence[0];
  BOOST_TEST_REQUIRE(c["verdict"] == "converging", c.dump(1));
  BOOST_TEST(std::abs(c["order"].get<double>() - 0.5) < 1e-6);
  BOOST_TEST(std::abs(c["limit"].get<double>() - 24.0) < 1e-6);
  BOOST_TEST(std::abs(c["gci_finest"].get<double>() -
                      1.25 * 3 * (std::sqrt(0.125) - std::sqrt(0.0625)) / (std::sqrt(2.0) - 1)) < 1e-6);
  BOOST_TEST(c["certified"] == false);
  BOOST_TEST_REQUIRE(analysis.selection.size() == 1u);
  const auto& f = analysis.selection[0];
  BOOST_TEST(f["recommended_dt"].get<double>() == 1e-5);  // against the finest run
  const auto& a = f["against_limit"];
  BOOST_TEST(a["recommended_dt"].get<double>() == 2.5e-6, a.dump(1));
  BOOST_TEST(a["certified"] == false);
  const double C = 3.0 / std::sqrt(4e-5);
  BOOST_TEST(std::abs(a["dt_to_certify"].get<double>() / std::pow(0.8 / (1.25 * C), 2.0) - 1) < 1e-6);
  // The fitted error |C| dt^p is the tolerance at (0.8 / |C|)^2.
  BOOST_TEST(std::abs(c["dt_for_tolerance"].get<double>() / std::pow(0.8 / C, 2.0) - 1) < 1e-6, c.dump(1));
  BOOST_TEST(contains(a["limited_by"].get<std::string>(), "dt = 5e-06 s: angle_global_deg off its limit by -1.06"),
             a["limited_by"]);
}

// The rule behind every prediction of a dt: p known to a quarter of itself, the quarter included.
BOOST_AUTO_TEST_CASE(an_order_is_resolved_to_a_quarter_of_itself_and_not_without_an_error_bar) {
  drumdem::ConvergenceEstimate e;
  e.verdict = drumdem::ConvergenceVerdict::converging;
  e.order = 0.5;
  e.order_uncertainty = 0.125;
  BOOST_TEST(e.order_resolved());
  e.order_uncertainty = 0.1251;
  BOOST_TEST(!e.order_resolved());
  e.order_uncertainty = NAN;
  BOOST_TEST(!e.order_resolved());
}

// The same ladder with 0.1 deg of noise on every level: its differences still stand above twice
// their noise (converging), but the order is known to no better than a quarter of itself. Neither
// the dt that would certify it nor the dt for the tolerance is predicted from such an order (the
// second was, before 2026-12-18: 2.8e-6 s from p = 0.50 +- 0.15).
BOOST_AUTO_TEST_CASE(an_unresolved_order_predicts_no_dt) {
  const auto [study, points] = half_order_ladder(0.1);
  const auto analysis = drumdem::analyse_study(study, points);
  BOOST_TEST_REQUIRE(analysis.convergence.size() == 1u);
  const auto& c = analysis.convergence[0];
  BOOST_TEST_MESSAGE(c.dump(1));
  BOOST_TEST_REQUIRE(c["verdict"] == "converging", c.dump(1));
  BOOST_TEST_REQUIRE(c["order_uncertainty"].get<double>() > 0.25 * c["order"].get<double>(), c.dump(1));
  BOOST_TEST(c["asymptotic"] == false);
  BOOST_TEST(contains(c["explanation"].get<std::string>(), "the order known to no better than a quarter of itself"),
             c.dump(1));
  BOOST_TEST(c["dt_for_tolerance"].is_null(), c.dump(1));
  const auto& a = analysis.selection[0]["against_limit"];
  BOOST_TEST(a["certified"] == false, a.dump(1));
  BOOST_TEST(a["dt_to_certify"].is_null(), a.dump(1));
  BOOST_TEST(contains(a["dt_to_certify_why"].get<std::string>(), "known to no better than a quarter of itself"),
             a.dump(1));
  const fs::path out = scratch("unresolved-order-study");
  fs::create_directories(out);
  drumdem::write_study_report(study, points, nullptr, out, {});
  const std::string report = slurp(out / "report.md");
  BOOST_TEST(contains(report, "| angle_global_deg | converging |"), report);
  BOOST_TEST(contains(report, "| no | **no** | n/a |"), report);
}

// The same ladder, 0.02 deg of noise on each level, the second finest 0.03 deg up and the third
// 0.03 deg down: one power law still fits (p = 0.48 +- 0.04, resolved), but the differences do
// not follow r^p (not asymptotic: Fs = 3). An error that the fit resolves still gives the dt where
// |C| dt^p is the tolerance, and the dt that would certify it; the asymptotic range sets only the
// GCI's safety factor.
BOOST_AUTO_TEST_CASE(a_resolved_order_outside_the_asymptotic_range_still_predicts_a_dt_for_tolerance) {
  const auto [study, points] = half_order_ladder(0.02, {0.0, 0.03, -0.03, 0.0, 0.0});
  const auto analysis = drumdem::analyse_study(study, points);
  BOOST_TEST_REQUIRE(analysis.convergence.size() == 1u);
  const auto& c = analysis.convergence[0];
  BOOST_TEST_MESSAGE(c.dump(1));
  BOOST_TEST_REQUIRE(c["verdict"] == "converging", c.dump(1));
  BOOST_TEST_REQUIRE(c["order_uncertainty"].get<double>() <= 0.25 * c["order"].get<double>(), c.dump(1));
  BOOST_TEST(c["asymptotic"] == false);
  BOOST_TEST(c["safety_factor"] == 3.0);
  BOOST_TEST_REQUIRE(c["dt_for_tolerance"].is_number(), c.dump(1));
  // Within a factor of 1.5 of the noiseless ladder's (0.8 / |C|)^2 = 2.84e-6 s.
  const double exact = std::pow(0.8 / (3.0 / std::sqrt(4e-5)), 2.0);
  const double ratio = c["dt_for_tolerance"].get<double>() / exact;
  BOOST_TEST_MESSAGE("dt for tolerance " << c["dt_for_tolerance"] << " s, " << ratio << " of the noiseless ladder's");
  BOOST_TEST((ratio > 1 / 1.5 && ratio < 1.5), ratio);
  // The dt that would certify it, Fs |C| dt^p = 0.8 with this ladder's Fs = 3, is the dt for
  // tolerance times 3^(-1/p).
  const auto& a = analysis.selection[0]["against_limit"];
  BOOST_TEST_REQUIRE(a["dt_to_certify"].is_number(), a.dump(1));
  const double p = c["order"].get<double>();
  BOOST_TEST(std::abs(a["dt_to_certify"].get<double>() / c["dt_for_tolerance"].get<double>() / std::pow(3.0, -1 / p) -
                      1) < 1e-9,
             a.dump(1));
}

// A study whose observable has no within-run uncertainty (one seed: the plug depth) on three dt
// levels: its limit and order are null in the analysis (what study.json holds and --report-only
// reads back), the report prints "n/a" for them, and no dt to certify is predicted from an
// order without an error bar.
BOOST_AUTO_TEST_CASE(a_study_reports_a_fit_of_levels_without_uncertainties_without_an_error_bar) {
  const std::string text = std::string("name = \"ladder\"\nscene = \"") + DRUMDEM_SOURCE_DIR +
                           "/scenes/small-drum.toml\"\nallow_coarse_dt = true\nverification = \"none\"\n"
                           "[sweep]\n\"integrator.dt\" = [1e-5, 2e-5, 4e-5]\n"
                           "[reference]\n\"integrator.dt\" = 1e-5\n[tolerance]\nplug_flow_depth_over_R = 0.01\n";
  const drumdem::Study study = drumdem::load_study_from_string(text, fs::path(DRUMDEM_SOURCE_DIR) / "studies/x.toml");
  std::vector<nlohmann::json> points;
  for (const auto& p : study.points) {
    const double dt = p.settings.front().second.number;
    points.push_back(completed_point(dt, {{"plug_flow_depth_over_R", 0.3 + 0.1 * dt / 4e-5}}, nlohmann::json::object(),
                                     1e-4 / dt, 1.0 / dt));
  }
  const auto analysis = drumdem::analyse_study(study, points);
  BOOST_TEST_REQUIRE(analysis.convergence.size() == 1u);
  const auto& c = analysis.convergence[0];
  BOOST_TEST_REQUIRE(c["verdict"] == "converging", c.dump(1));
  BOOST_TEST(std::abs(c["order"].get<double>() - 1.0) < 1e-6);
  BOOST_TEST(std::abs(c["limit"].get<double>() - 0.3) < 1e-9);
  BOOST_TEST(c["order_uncertainty"].is_null(), c.dump(1));
  BOOST_TEST(c["limit_uncertainty"].is_null(), c.dump(1));
  BOOST_TEST(c["levels_against_limit"][0]["uncertainty"].is_null(), c.dump(1));
  BOOST_TEST(c["safety_factor"].get<double>() == 3.0);
  // GCI = 3 |0.35 - 0.325| / (2 - 1) = 0.075 > 0.01: not certified, and nothing to extrapolate from.
  BOOST_TEST(std::abs(c["gci_finest"].get<double>() - 0.075) < 1e-9);
  BOOST_TEST_REQUIRE(analysis.selection.size() == 1u);
  const auto& a = analysis.selection[0]["against_limit"];
  BOOST_TEST(a["certified"] == false, a.dump(1));
  BOOST_TEST(a["dt_to_certify"].is_null(), a.dump(1));
  BOOST_TEST(contains(a["dt_to_certify_why"].get<std::string>(), "no error bar"), a.dump(1));
  BOOST_TEST(contains(a["limited_by"].get<std::string>(),
                      "dt = 1e-05 s: plug_flow_depth_over_R off its limit by 0.025 (no error bar)"),
             a.dump(1));

  const fs::path out = scratch("no-error-bar-study");
  fs::create_directories(out);
  drumdem::write_study_report(study, points, nullptr, out, {});
  const std::string report = slurp(out / "report.md");
  BOOST_TEST(c["dt_for_tolerance"].is_null(), c.dump(1));
  BOOST_TEST(
      contains(report, "| plug_flow_depth_over_R | converging | 1 +- n/a | 0.3 +- n/a | 0.075 | no | **no** | n/a |"),
      report);
  BOOST_TEST(c["levels_against_limit"][0]["value_uncertainty"].is_null(), c.dump(1));

  // The same for the dynamic angle (analyse gives it no uncertainty when a run has too few frames
  // to block-average): the report's opening table says n/a too.
  const std::string angle_text = std::string("name = \"ladder\"\nscene = \"") + DRUMDEM_SOURCE_DIR +
                                 "/scenes/small-drum.toml\"\nallow_coarse_dt = true\nverification = \"none\"\n"
                                 "[sweep]\n\"integrator.dt\" = [1e-5, 2e-5, 4e-5]\n"
                                 "[reference]\n\"integrator.dt\" = 1e-5\n[tolerance]\nangle_global_deg = 10.0\n";
  const drumdem::Study angle_study =
      drumdem::load_study_from_string(angle_text, fs::path(DRUMDEM_SOURCE_DIR) / "studies/x.toml");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const double dt = angle_study.points[k].settings.front().second.number;
    points[k]["observables"] = {{"angle_global_deg", 24.0 - 2e5 * dt}};
  }
  const fs::path angle_out = scratch("no-error-bar-angle-study");
  fs::create_directories(angle_out);
  drumdem::write_study_report(angle_study, points, nullptr, angle_out, {});
  const std::string angle_report = slurp(angle_out / "report.md");
  BOOST_TEST(contains(angle_report, "| all | angle_global_deg | 24 +- n/a | 1 +- n/a |"), angle_report);
  // Its GCI, 3 |22 - 20| / (2 - 1) = 6, is within the tolerance of 10, yet three noisy levels
  // without error bars certify nothing.
  const auto angle_analysis = drumdem::analyse_study(angle_study, points);
  BOOST_TEST_REQUIRE(angle_analysis.convergence.size() == 1u);
  BOOST_TEST(std::abs(angle_analysis.convergence[0]["gci_finest"].get<double>() - 6.0) < 1e-9);
  BOOST_TEST(angle_analysis.convergence[0]["certified"] == false);
  const auto& angle_selection = angle_analysis.selection[0]["against_limit"];
  BOOST_TEST(angle_selection["certified"] == false, angle_selection.dump(1));
  BOOST_TEST(contains(angle_selection["not_certified_by"].get<std::string>(), "from a fit without an error bar"),
             angle_selection.dump(1));
  BOOST_TEST(contains(angle_selection["dt_to_certify_why"].get<std::string>(), "has no error bar"),
             angle_selection.dump(1));
}

// The stiffness ladder (delta_max -> 0 is the rigid limit) gets the same treatment; no dt
// selection, since dt is not swept.
BOOST_AUTO_TEST_CASE(a_stiffness_study_extrapolates_to_the_rigid_limit) {
  const std::string text =
      std::string("name = \"stiff\"\nscene = \"") + DRUMDEM_SOURCE_DIR +
      "/scenes/thesis-drum-delta-max.toml\"\nverification = \"none\"\n"
      "[sweep]\n\"contact.delta_max\" = [7.0710678118654755e-5, 1e-4, 1.4142135623730951e-4, 2e-4]\n"
      "[reference]\n\"contact.delta_max\" = 1.4142135623730951e-4\n[tolerance]\nangle_mid_deg = 1.0\n";
  const drumdem::Study study = drumdem::load_study_from_string(text, fs::path(DRUMDEM_SOURCE_DIR) / "studies/x.toml");
  std::vector<nlohmann::json> points;
  for (const auto& p : study.points) {
    const double delta = p.settings.front().second.number;
    points.push_back(
        completed_point(5e-6, {{"angle_mid_deg", 30.0 + 2e4 * delta}}, {{"angle_mid_deg", 0.01}}, 1.0, 1000.0));
  }
  const auto analysis = drumdem::analyse_study(study, points);
  BOOST_TEST_REQUIRE(analysis.convergence.size() == 1u);
  const auto& c = analysis.convergence[0];
  BOOST_TEST(c["refined"] == "contact.delta_max");
  BOOST_TEST_REQUIRE(c["verdict"] == "converging", c.dump(1));
  BOOST_TEST(std::abs(c["order"].get<double>() - 1.0) < 1e-6);
  BOOST_TEST(std::abs(c["limit"].get<double>() - 30.0) < 1e-6);
  BOOST_TEST(analysis.selection.empty());
}

BOOST_AUTO_TEST_SUITE_END()
