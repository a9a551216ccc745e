// The thesis's section-4 claims (studies/thesis_claims.hpp): the test primitives; every claim
// holding on a synthetic grid built to follow the thesis, and failing on one built against it
// (so every claim's tests can fail); and the whole pipeline on a tiny grid of short runs.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <cctype>
#include <cmath>
#include <functional>

#include <nlohmann/json.hpp>

#include "measure/dury.hpp"
#include "studies/study_analysis.hpp"
#include "studies/study_file.hpp"
#include "studies/thesis_claims.hpp"

namespace drumdem {
// For Boost.Test's messages.
inline std::ostream& operator<<(std::ostream& out, Verdict v) { return out << verdict_text(v); }
}  // namespace drumdem

namespace {

using drumdem::Verdict;

// The thesis's grid in miniature: rpm 30, 70, 100 at Bo 0, 5, 10; Bo at 30, 70 and 100 rpm; mu
// 0.2, 0.6, 1.0 at Bo 0 and 5; mu 0 at Bo 0; both friction laws. On the 400-grain drum.
std::string tiny_grid(const std::string& duration) {
  return std::string("name = \"tiny-section4\"\nscene = \"") + DRUMDEM_SOURCE_DIR + R"(/scenes/small-drum.toml"
allow_coarse_dt = true
seeds = [1]
verification = "none"
claims = "thesis-section4"

[set]
"run.duration" = )" +
         duration + R"(
"run.transient" = 0.2
"run.fps" = 20.0
"fill.settle" = 0.1
"cohesion.range" = 5e-4
"contact.overlap_fault_fraction" = 0.3

[[sweep]]
"contact.friction_model" = ["coulomb", "cundall-strack"]
"integrator.dt" = [2e-5]
"drum.rpm" = [30.0, 70.0, 100.0]
"cohesion.bond" = [0.0, 5.0, 10.0]
"contact.friction" = [0.6]

[[sweep]]
"contact.friction_model" = ["coulomb", "cundall-strack"]
"integrator.dt" = [2e-5]
"drum.rpm" = [30.0]
"cohesion.bond" = [0.0, 5.0]
"contact.friction" = [0.0, 0.2, 1.0]

[reference]
"contact.friction_model" = "coulomb"
"drum.rpm" = 30.0
"cohesion.bond" = 0.0
"contact.friction" = 0.6

[tolerance]
angle_global_deg = 1.0
)";
}

struct Values {
  std::map<std::string, double> observables;  // absent: no value (no plug flow)
  double surface_velocity = 0, flowing_layer = 0;
  std::function<double(double)> profile;  // drum-frame velocity against d/R
};

// A point's result as run_point writes it, with the given measurements (each with an
// uncertainty of 0.2 % plus 0.005) and profile.
nlohmann::json synthetic_point(const drumdem::StudyPoint& p, const Values& v) {
  nlohmann::json j = {{"index", p.index},
                      {"id", p.id},
                      {"seed", p.seed},
                      {"configuration", p.configuration},
                      {"status", "completed"},
                      {"dt", 2e-5},
                      {"wall_seconds", 1.0},
                      {"simulated_time", 1.0},
                      {"force_evaluations", 1.0},
                      {"grain_steps_per_second", 1.0},
                      {"steps", 1.0}};
  for (const auto& [key, value] : p.settings) j["settings"][key] = value.label;
  for (const auto& [name, value] : v.observables) {
    j["observables"][name] = value;
    j["uncertainties"][name] = 0.002 * std::abs(value) + 0.005;
  }
  nlohmann::json depth = nlohmann::json::array(), velocity = nlohmann::json::array(), u = nlohmann::json::array();
  for (int k = 0; k < 45; ++k) {
    const double d = 0.02 * k;
    depth.push_back(d);
    velocity.push_back(v.profile(d));
    u.push_back(0.001);
  }
  j["profile"] = {{"depth_over_R", depth}, {"velocity", velocity}, {"velocity_uncertainty", u}};
  return j;
}

double setting(const drumdem::StudyPoint& p, const std::string& key) {
  for (const auto& [k, v] : p.settings)
    if (k == key) return v.number;
  return NAN;
}

// Every point of the tiny grid with measurements made by `make` (rpm, Fr, Bo, mu).
drumdem::ThesisClaims claims_of(const std::function<Values(double, double, double, double)>& make) {
  const fs::path file = fs::path(DRUMDEM_SOURCE_DIR) / "studies" / "tiny.toml";
  const drumdem::Study study = drumdem::load_study_from_string(tiny_grid("0.5"), file);
  std::vector<nlohmann::json> points;
  for (const auto& p : study.points) {
    const double rpm = setting(p, "drum.rpm"), omega = rpm * 2 * M_PI / 60;
    const double froude = omega * omega * 0.015 / 9.81;  // the small drum's radius
    points.push_back(
        synthetic_point(p, make(rpm, froude, setting(p, "cohesion.bond"), setting(p, "contact.friction"))));
  }
  const drumdem::StudyAnalysis analysis = drumdem::analyse_study(study, points);
  return drumdem::evaluate_thesis_claims(study, analysis);
}

// The global angle as the cohesive Dury model gives it at mu 0.6 (c = 100 s/m^2), plus a bump of
// 1 degree at Bo 5: a slight maximum against Bo.
double dury_like(double rpm, double bond) {
  const drumdem::DuryPoint p{rpm * 2 * M_PI / 60, 0.015, bond, 0.6, 0.0};
  return drumdem::dury_angle_deg(100.0, p) + 1.0 * bond * (10 - bond) / 25;
}

// Measurements shaped as the thesis describes them.
Values as_the_thesis_says(double rpm, double fr, double bond, double mu) {
  Values v;
  auto& o = v.observables;
  const double depth = 0.3 + 1.5 * fr;
  const double surface = 0.01 * rpm * (1 - 0.04 * bond);
  o["flowing_layer_depth_over_R"] = depth;
  o["surface_velocity"] = surface;
  o["plug_flow_depth_over_R"] = 0.01 + 0.33 * (1 - std::exp(-bond / 3));  // hardly any without cohesion
  o["angle_bottom_deg"] = 20 - 30 * fr + 1.0 * bond + 3 * (mu - 0.6);
  o["angle_mid_deg"] = 25 + 20 * fr;
  o["angle_top_deg"] = 26 + 100 * fr - 600 * fr * fr - 0.5 * bond - 3 * (mu - 0.6);  // peaks near Fr 0.08
  o["angle_global_deg"] = mu == 0 ? 0.5 : dury_like(rpm, bond);
  o["isoperimetric_ratio"] = 0.7 + 0.3 * std::exp(-fr / 0.1) + 0.01 * bond;
  o["fluct_theta_mid_deg"] = 1 + 20 * fr / (1 + 0.5 * bond);
  o["fluct_spatiotemporal_over_d"] = 0.5 + 3 * fr + bond * fr;
  v.profile = [=](double d) { return d <= depth ? surface * (1 - d / depth) : 0.0; };
  return v;
}

// Measurements that contradict every test of every claim.
Values against_the_thesis(double rpm, double fr, double bond, double mu) {
  Values v;
  auto& o = v.observables;
  const double depth = 0.6 - 2 * fr;
  // Falling with rpm, and not on a line (R^2 0.87 over 30, 70, 100 rpm).
  const double surface = (rpm <= 30 ? 1.0 : rpm <= 70 ? 0.85 : 0.4) * (1 + 0.02 * bond) + 0.5 * mu;
  o["flowing_layer_depth_over_R"] = depth + 0.3 * mu;
  o["surface_velocity"] = surface;
  o["plug_flow_depth_over_R"] = 0.5 + 0.3 * std::exp(-bond / 3) + 1.0 * fr;  // falling, flattening, deep
  o["angle_bottom_deg"] = 20 + 30 * fr - 1.0 * bond - 3 * mu;
  o["angle_mid_deg"] = 25 - 20 * fr + 0.5 * bond;
  o["angle_top_deg"] = 26 + 30 * fr + 0.5 * bond + 3 * mu;
  o["angle_global_deg"] = 50 - 100 * fr + 0.3 * bond + 5 * mu;
  o["isoperimetric_ratio"] = 0.7 + 0.3 * (1 - std::exp(-fr / 0.05)) - 0.01 * bond;  // rising, flattening
  o["fluct_theta_mid_deg"] = 3 - 5 * fr + 20 * fr * bond;
  o["fluct_spatiotemporal_over_d"] = 2 - 3 * fr - 0.05 * bond;
  v.profile = [=](double d) { return d <= 0.8 * depth ? surface : 0.5 * surface; };
  return v;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(claims)

BOOST_AUTO_TEST_CASE(a_test_holds_beyond_two_sigma_and_fails_beyond_two_sigma, *boost::unit_test::label("unit")) {
  BOOST_TEST(drumdem::expect_sign(1.0, 0.4, +1) == Verdict::holds);
  BOOST_TEST(drumdem::expect_sign(1.0, 0.6, +1) == Verdict::not_resolved);
  BOOST_TEST(drumdem::expect_sign(-1.0, 0.4, +1) == Verdict::does_not_hold);
  BOOST_TEST(drumdem::expect_sign(-1.0, 0.4, -1) == Verdict::holds);
  BOOST_TEST(drumdem::expect_sign(NAN, 0.4, -1) == Verdict::not_measured);
  BOOST_TEST(drumdem::expect_sign(5.0, NAN, +1) == Verdict::not_resolved);  // no uncertainty: nothing resolved
  BOOST_TEST(drumdem::expect_within(0.3, NAN, 0.25, 0.42) == Verdict::holds);
  BOOST_TEST(drumdem::expect_within(0.9, NAN, 0.25, 0.42) == Verdict::not_resolved);
  BOOST_TEST(drumdem::expect_within(0.3, 0.1, 0.25, 0.42) == Verdict::holds);
  BOOST_TEST(drumdem::expect_within(0.5, 0.03, 0.25, 0.42) == Verdict::does_not_hold);
  BOOST_TEST(drumdem::expect_within(0.5, 0.05, 0.25, 0.42) == Verdict::not_resolved);
  BOOST_TEST(drumdem::expect_within(0.1, 0.05, 0.25, 0.42) == Verdict::does_not_hold);
  BOOST_TEST(drumdem::combine_verdicts({Verdict::holds, Verdict::not_resolved}) == Verdict::not_resolved);
  BOOST_TEST(drumdem::combine_verdicts({Verdict::not_resolved, Verdict::does_not_hold}) == Verdict::does_not_hold);
  BOOST_TEST(drumdem::combine_verdicts({Verdict::holds, Verdict::holds}) == Verdict::holds);
  BOOST_TEST(drumdem::combine_verdicts({}) == Verdict::not_measured);
}

// The slope of an exact line is exact; with uncertainties, the weighted fit's standard error
// is the textbook sigma / sqrt(sum (x - mean)^2) for equal weights.
BOOST_AUTO_TEST_CASE(a_fitted_slope_and_its_uncertainty, *boost::unit_test::label("unit")) {
  const std::vector<double> x = {0, 1, 2, 3, 4}, exact = {2, 5, 8, 11, 14};
  const auto f = drumdem::fitted_slope(x, exact, {0.1, 0.1, 0.1, 0.1, 0.1});
  BOOST_TEST_REQUIRE(f.has_value());
  BOOST_TEST(f->slope == 3.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f->r_squared == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f->uncertainty == 0.1 / std::sqrt(10.0), boost::test_tools::tolerance(1e-9));
  // Scatter beyond the uncertainties widens the slope's: 0.5 off on alternate points.
  const auto g = drumdem::fitted_slope(x, {2.5, 4.5, 8.5, 10.5, 14.5}, {0.1, 0.1, 0.1, 0.1, 0.1});
  BOOST_TEST(g->uncertainty > 5 * f->uncertainty);
  BOOST_TEST(!drumdem::fitted_slope({0, 1}, {0, 1}, {0.1, 0.1}).has_value());
}

BOOST_AUTO_TEST_CASE(every_claim_holds_on_a_grid_made_as_the_thesis_describes, *boost::unit_test::label("unit")) {
  const auto claims = claims_of(as_the_thesis_says);
  BOOST_TEST(claims.models.size() == 2u);
  BOOST_TEST(claims.rows.size() == 25u);
  for (const auto& row : claims.rows)
    for (std::size_t k = 0; k < row.per_model.size(); ++k) {
      std::string detail;
      for (const auto& t : row.per_model[k].tests)
        detail += t.what + " = " + std::to_string(t.value) + " +- " + std::to_string(t.uncertainty) + " (" +
                  drumdem::verdict_text(t.verdict) + "); ";
      BOOST_TEST(row.per_model[k].verdict == Verdict::holds, row.id << ", " << claims.models[k] << ": " << detail);
      BOOST_TEST(!row.per_model[k].tests.empty(), row.id);
    }
}

// Every test of every claim, not only one per claim: each test's "does not hold" can be reached.
BOOST_AUTO_TEST_CASE(every_test_of_every_claim_fails_on_a_grid_made_against_the_thesis,
                     *boost::unit_test::label("unit")) {
  const auto claims = claims_of(against_the_thesis);
  BOOST_TEST(claims.rows.size() == 25u);
  for (const auto& row : claims.rows)
    for (std::size_t k = 0; k < row.per_model.size(); ++k) {
      BOOST_TEST(row.per_model[k].verdict == Verdict::does_not_hold, row.id << ", " << claims.models[k]);
      BOOST_TEST(!row.per_model[k].tests.empty(), row.id);
      for (const auto& t : row.per_model[k].tests)
        BOOST_TEST(t.verdict == Verdict::does_not_hold, row.id << ", " << claims.models[k] << ": " << t.what << " = "
                                                               << t.value << " +- " << t.uncertainty << " ("
                                                               << drumdem::verdict_text(t.verdict) << ")");
    }
}

// The pipeline on real runs: 30 configurations of 400 grains, 0.4 s each. Every claim gets a
// verdict and its numbers for both laws, the figures are drawn, and --report-only writes the same
// claims again from study.json without running anything.
BOOST_AUTO_TEST_CASE(a_tiny_grid_gives_every_claim_a_verdict_with_its_numbers,
                     *boost::unit_test::label("integration")) {
  const fs::path file = write_scene("tiny-section4", tiny_grid("0.4"));
  const fs::path dir = scratch("tiny-section4");
  const Result r = run_drumdem("study " + file.string() + " --out " + dir.string() + " --jobs 2 --quiet");
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  const fs::path claims_dir = dir / "thesis-section4";
  const auto j = nlohmann::json::parse(slurp(claims_dir / "claims.json"));
  BOOST_TEST(j["models"].size() == 2u);
  BOOST_TEST_REQUIRE(j["rows"].size() == 25u);
  for (const auto& row : j["rows"]) {
    BOOST_TEST(!row["quote_fr"].get<std::string>().empty());
    BOOST_TEST_REQUIRE(row["outcomes"].size() == 2u);
    for (const auto& o : row["outcomes"]) {
      const std::string v = o["verdict"];
      BOOST_TEST((v == "holds" || v == "does not hold" || v == "not resolved"), row["id"] << ": " << v);
      bool has_a_number = false;
      for (const auto& t : o["tests"]) has_a_number = has_a_number || t["value"].is_number();
      BOOST_TEST(has_a_number, row["id"]);
    }
  }
  const std::string md = slurp(claims_dir / "report.md");
  BOOST_TEST(contains(md, "| 25 | cohesive-cracks-at-high-froude |"));
  for (const char* png : {"fig34-local-angles-vs-froude-bo0.png", "fig30-plug-flow-vs-bond.png",
                          "fig39-global-angle-vs-froude.png", "fig24-profiles-vs-rpm-bo0.png"})
    BOOST_TEST(fs::file_size(claims_dir / png) > 1000u, png);

  const std::string before = slurp(claims_dir / "claims.json");
  // Unfinished (no study.json, no static-friction point run yet): the claims are judged on the
  // points so far, the report says it is partial, and a law with nothing measured neither agrees
  // nor disagrees with the other.
  const std::string study_json = slurp(dir / "study.json");
  fs::remove(dir / "study.json");
  for (const auto& e : fs::directory_iterator(dir / "points"))
    if (contains(e.path().filename().string(), "cundall-strack")) fs::remove(e.path() / "point.json");
  const Result partial = run_drumdem("study " + file.string() + " --out " + dir.string() + " --report-only");
  BOOST_TEST_REQUIRE(partial.status == 0, partial.output);
  const std::string partial_md = slurp(claims_dir / "report.md");
  BOOST_TEST(contains(partial_md, "**A partial report**: 15 of 30 configurations have not finished"));
  BOOST_TEST(nlohmann::json::parse(slurp(claims_dir / "claims.json"))["rows"].size() == 25u);
  std::istringstream table(partial_md);
  int rows = 0;
  for (std::string line; std::getline(table, line);)
    if (line.size() > 3 && line.rfind("| ", 0) == 0 && std::isdigit(static_cast<unsigned char>(line[2]))) {
      ++rows;
      BOOST_TEST(contains(line, "| not measured |  |"), line);
    }
  BOOST_TEST(rows == 25);
  std::ofstream(dir / "study.json") << study_json;

  fs::remove(claims_dir / "claims.json");
  fs::remove_all(dir / "points");  // nothing left to run from: the report comes from study.json
  const Result again = run_drumdem("study " + file.string() + " --out " + dir.string() + " --report-only");
  BOOST_TEST_REQUIRE(again.status == 0, again.output);
  BOOST_TEST(contains(again.output, "no point run"));
  BOOST_TEST(slurp(claims_dir / "claims.json") == before);
  // A study file changed since (another run.duration) is refused, naming what differs.
  const fs::path changed = write_scene("tiny-section4-changed", tiny_grid("0.5"));
  const Result refused = run_drumdem("study " + changed.string() + " --out " + dir.string() + " --report-only");
  BOOST_TEST(refused.status != 0);
  BOOST_TEST(contains(refused.output, "its study's set is"), refused.output);
}

BOOST_AUTO_TEST_SUITE_END()
