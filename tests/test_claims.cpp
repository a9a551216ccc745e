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

// A stand-in study for the tiny grid (Study::stand_ins): the given sweep at k_n x 4 and half the dt.
std::string tiny_stand_ins(const std::string& extra_set, const std::string& sweep) {
  return std::string("name = \"tiny-stand-ins\"\nscene = \"") + DRUMDEM_SOURCE_DIR + R"(/scenes/small-drum.toml"
allow_coarse_dt = true
seeds = [1]
verification = "none"

[set]
"run.duration" = 0.5
"run.transient" = 0.2
"run.fps" = 20.0
"fill.settle" = 0.1
"cohesion.range" = 5e-4
"contact.overlap_fault_fraction" = 0.3
"contact.stiffness" = 800.0
)" + extra_set +
         "\n[[sweep]]\n" + sweep + R"(
[tolerance]
angle_global_deg = 1.0
)";
}

// The tiny grid's points, made by `make`, except those `status_of` gives another status (with a
// diagnostic, and no measurements).
std::vector<nlohmann::json> grid_points(const drumdem::Study& study,
                                        const std::function<Values(double, double, double, double)>& make,
                                        const std::function<std::string(const drumdem::StudyPoint&)>& status_of,
                                        double dt) {
  std::vector<nlohmann::json> points;
  for (const auto& p : study.points) {
    const double rpm = setting(p, "drum.rpm"), omega = rpm * 2 * M_PI / 60;
    const double froude = omega * omega * 0.015 / 9.81;  // the small drum's radius
    auto j = synthetic_point(p, make(rpm, froude, setting(p, "cohesion.bond"), setting(p, "contact.friction")));
    j["dt"] = dt;
    const std::string status = status_of(p);
    if (status != "completed") {
      j["status"] = status;
      j["diagnostic"] = "a grain on the wall overlaps it by 31 % of its radius";
      j.erase("observables");
      j.erase("uncertainties");
      j.erase("profile");
    }
    points.push_back(std::move(j));
  }
  return points;
}

bool is_at(const drumdem::StudyPoint& p, const char* law, double rpm, double bond) {
  std::string label;
  for (const auto& [k, v] : p.settings)
    if (k == "contact.friction_model") label = v.label;
  return label == law && setting(p, "drum.rpm") == rpm && setting(p, "cohesion.bond") == bond &&
         setting(p, "contact.friction") == 0.6;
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

// A grid whose static-friction points at Bo 10 and 70 and 100 rpm stopped at a fault cannot judge
// the Fr trends at Bo 10; stand-ins at those configurations (made alike) give back every verdict of
// the whole grid. A stand-in where the grid's point completed is not used but gives its offset;
// one where the grid's point is only pending is not used either; a stand-in of a law the grid
// does not run is refused.
BOOST_AUTO_TEST_CASE(stand_ins_take_the_place_of_the_grids_configurations_that_stopped_and_only_those,
                     *boost::unit_test::label("unit")) {
  const fs::path file = fs::path(DRUMDEM_SOURCE_DIR) / "studies" / "tiny.toml";
  const drumdem::Study study = drumdem::load_study_from_string(tiny_grid("0.5"), file);
  const auto whole = claims_of(as_the_thesis_says);
  const auto stopped = [](const drumdem::StudyPoint& p) {
    return is_at(p, "cundall-strack", 70, 10) || is_at(p, "cundall-strack", 100, 10) ? "failed" : "completed";
  };
  const auto points = grid_points(study, as_the_thesis_says, stopped, 2e-5);
  const auto analysis = drumdem::analyse_study(study, points);
  const auto with_holes = drumdem::evaluate_thesis_claims(study, analysis);
  int changed = 0;  // the holes matter: otherwise this test could not tell stand-ins from none
  for (std::size_t r = 0; r < whole.rows.size(); ++r)
    changed += with_holes.rows[r].per_model[1].verdict != whole.rows[r].per_model[1].verdict;
  BOOST_TEST_REQUIRE(changed > 0);

  const drumdem::Study stand_in_study =
      drumdem::load_study_from_string(tiny_stand_ins("", R"("contact.friction_model" = ["cundall-strack"]
"integrator.dt" = [1e-5]
"drum.rpm" = [30.0, 70.0, 100.0]
"cohesion.bond" = [10.0]
"contact.friction" = [0.6]
)"),
                                      fs::path(DRUMDEM_SOURCE_DIR) / "studies" / "tiny-stand-ins.toml");
  // Made as the grid's, with the global angle 0.4 degrees higher at 30 rpm: an offset to find.
  const auto shifted = [](double rpm, double fr, double bond, double mu) {
    Values v = as_the_thesis_says(rpm, fr, bond, mu);
    if (rpm == 30) v.observables["angle_global_deg"] += 0.4;
    return v;
  };
  const auto stand_in_points = grid_points(
      stand_in_study, shifted, [](const drumdem::StudyPoint&) { return "completed"; }, 1e-5);
  const auto stand_in_analysis = drumdem::analyse_study(stand_in_study, stand_in_points);
  const auto filled = drumdem::evaluate_thesis_claims(study, analysis, {&stand_in_study, &stand_in_analysis});
  for (std::size_t r = 0; r < whole.rows.size(); ++r)
    for (std::size_t k = 0; k < 2; ++k)
      BOOST_TEST(filled.rows[r].per_model[k].verdict == whole.rows[r].per_model[k].verdict,
                 whole.rows[r].id << ", " << whole.models[k]);
  BOOST_TEST_REQUIRE(filled.stand_ins.size() == 3u);
  for (const auto& record : filled.stand_ins) {
    BOOST_TEST(record.model == "cundall-strack, dt 2e-5");
    BOOST_TEST(record.numerics == "contact.stiffness = 800, dt 1e-5");
    const bool at_30 = record.where == "rpm 30, Bo 10, mu 0.6";
    BOOST_TEST(record.used == !at_30, record.where);
    BOOST_TEST(record.grid == (at_30 ? "completed" : "failed: a grain on the wall overlaps it by 31 % of its radius"));
    BOOST_TEST(record.offsets.empty() == !at_30, record.where);
    for (const auto& offset : record.offsets) {
      const double grid_value =
          as_the_thesis_says(30, std::pow(M_PI, 2) * 0.015 / 9.81, 10, 0.6).observables.at(offset.what);
      const double expected = offset.what == "angle_global_deg" ? 0.4 : 0.0;
      BOOST_TEST(offset.value == expected, boost::test_tools::tolerance(1e-9));
      const double u = 0.002 * std::abs(grid_value) + 0.005;
      BOOST_TEST(offset.uncertainty == std::hypot(u, 0.002 * std::abs(grid_value + expected) + 0.005),
                 boost::test_tools::tolerance(1e-9));
    }
  }

  // The report on disk says which were used, and that the figures draw them.
  const fs::path dir = scratch("stand-ins-report");
  drumdem::write_thesis_claims(study, analysis, dir, {&stand_in_study, &stand_in_analysis});
  const std::string md = slurp(dir / "report.md");
  BOOST_TEST(contains(md, "2 of the grid's configurations that stopped at a fault are judged on a stand-in"));
  BOOST_TEST(contains(md,
                      "| cundall-strack, dt 2e-5 | rpm 70, Bo 10, mu 0.6 | contact.stiffness = 800, dt 1e-5 | failed: "
                      "a grain on the wall overlaps it by 31 % of its radius | completed | **yes** |  |"),
             md);
  BOOST_TEST(contains(md, "The 2 stand-in configuration(s) used"));
  BOOST_TEST(nlohmann::json::parse(slurp(dir / "claims.json"))["stand_ins"]["configurations"].size() == 3u);

  // A stand-in that stopped too is no stand-in.
  const auto stand_ins_stopped = grid_points(
      stand_in_study, shifted,
      [](const drumdem::StudyPoint& p) { return is_at(p, "cundall-strack", 70, 10) ? "failed" : "completed"; }, 1e-5);
  const auto stopped_analysis = drumdem::analyse_study(stand_in_study, stand_ins_stopped);
  for (const auto& record :
       drumdem::evaluate_thesis_claims(study, analysis, {&stand_in_study, &stopped_analysis}).stand_ins)
    BOOST_TEST(record.used == (record.where == "rpm 100, Bo 10, mu 0.6"), record.where);

  // A grid run killed (point.json's retry: the next run of the study reruns it) is no fault either.
  auto killed = points;
  for (auto& j : killed)
    if (j["status"] == "failed") j["retry"] = true;
  const auto killed_analysis = drumdem::analyse_study(study, killed);
  for (const auto& record :
       drumdem::evaluate_thesis_claims(study, killed_analysis, {&stand_in_study, &stand_in_analysis}).stand_ins)
    BOOST_TEST(!record.used, record.where);

  // The grid's point at 100 rpm, Bo 10 not run yet: its stand-in waits, unused.
  const auto pending = grid_points(
      study, as_the_thesis_says,
      [](const drumdem::StudyPoint& p) { return is_at(p, "cundall-strack", 100, 10) ? "pending" : "completed"; }, 2e-5);
  const auto pending_analysis = drumdem::analyse_study(study, pending);
  const auto waiting = drumdem::evaluate_thesis_claims(study, pending_analysis, {&stand_in_study, &stand_in_analysis});
  for (const auto& record : waiting.stand_ins) BOOST_TEST(!record.used, record.where);

  // Static friction with rolling resistance is no model of this grid.
  const drumdem::Study rolling = drumdem::load_study_from_string(
      tiny_stand_ins("\"contact.friction_model\" = \"cundall-strack\"\n\"rolling.friction\" = 0.1\n",
                     R"("integrator.dt" = [1e-5]
"drum.rpm" = [70.0]
"cohesion.bond" = [10.0]
"contact.friction" = [0.6]
)"),
      fs::path(DRUMDEM_SOURCE_DIR) / "studies" / "tiny-stand-ins.toml");
  const auto rolling_points = grid_points(
      rolling, as_the_thesis_says, [](const drumdem::StudyPoint&) { return "completed"; }, 1e-5);
  const auto rolling_analysis = drumdem::analyse_study(rolling, rolling_points);
  BOOST_CHECK_EXCEPTION(drumdem::evaluate_thesis_claims(study, analysis, {&rolling, &rolling_analysis}),
                        drumdem::StudyError, [](const drumdem::StudyError& e) {
                          BOOST_TEST_MESSAGE(e.what());
                          return contains(e.what(), "runs cundall-strack + rolling 0.1, which") &&
                                 contains(e.what(), "does not");
                        });
}

// `drumdem study` on a grid that names stand-ins: --plan lists them first, the run makes them in
// DIR/stand-ins before the grid's points, and the claims report lists each with its offset where
// both completed; --report-only reads them again, a missing one as not run yet. Refused: stand-ins
// without claims, a stand-in file that is not there, one that names stand-ins itself, one on
// another scene, one standing in for no grid configuration, two for one.
BOOST_AUTO_TEST_CASE(a_study_runs_its_stand_ins_first_and_its_claims_report_lists_them,
                     *boost::unit_test::label("integration")) {
  const std::string one_point = R"("contact.friction_model" = ["coulomb"]
"integrator.dt" = [1e-5]
"drum.rpm" = [30.0]
"cohesion.bond" = [0.0]
"contact.friction" = [0.6]
)";
  const fs::path stand_ins = write_scene("mini-stand-ins", tiny_stand_ins("", one_point));
  std::string grid = tiny_grid("0.5");
  grid = grid.substr(0, grid.find("[[sweep]]")) + "[[sweep]]\n" +
         R"("contact.friction_model" = ["coulomb"]
"integrator.dt" = [2e-5]
"drum.rpm" = [30.0]
"cohesion.bond" = [0.0]
"contact.friction" = [0.6]

[tolerance]
angle_global_deg = 1.0
)";
  grid.insert(grid.find("claims = "), "stand_ins = \"" + stand_ins.filename().string() + "\"\n");
  const fs::path file = write_scene("mini-section4", grid);
  const fs::path dir = scratch("mini-section4");

  const Result plan = run_drumdem("study " + file.string() + " --out " + dir.string() + " --plan");
  BOOST_TEST_REQUIRE(plan.status == 0, plan.output);
  BOOST_TEST(plan.output.find("first the stand-ins") < plan.output.find("then the grid"), plan.output);
  BOOST_TEST(contains(plan.output, "drumdem study --plan: in all, 2 points, about "), plan.output);

  const Result r = run_drumdem("study " + file.string() + " --out " + dir.string() + " --quiet");
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  BOOST_TEST(fs::exists(dir / "stand-ins" / "report.md"));
  const fs::path stand_in_point =
      dir / "stand-ins" / "points" / "p0000_bond-0_friction-0.6_friction_model-coulomb_rpm-30_dt-1e-05_seed-1";
  BOOST_TEST_REQUIRE(fs::exists(stand_in_point / "point.json"));
  const bool stand_in_first =
      fs::last_write_time(stand_in_point / "point.json") <=
      fs::last_write_time(dir / "points" / "p0000_bond-0_friction-0.6_friction_model-coulomb_rpm-30_dt-2e-05_seed-1" /
                          "point.json");
  BOOST_TEST(stand_in_first);
  const auto j = nlohmann::json::parse(slurp(dir / "thesis-section4" / "claims.json"));
  BOOST_TEST_REQUIRE(j["stand_ins"]["configurations"].size() == 1u);
  const auto& record = j["stand_ins"]["configurations"][0];
  BOOST_TEST(record["model"] == "coulomb, dt 2e-5");
  BOOST_TEST(record["numerics"] == "contact.stiffness = 800, dt 1e-5");
  BOOST_TEST(record["grid"] == "completed");
  BOOST_TEST(record["used"] == false);
  BOOST_TEST(record["offsets"].size() >= 4u);  // the angles at least
  const std::string md = slurp(dir / "thesis-section4" / "report.md");
  BOOST_TEST(contains(md, "## Stand-ins (mini-stand-ins.toml)"));
  BOOST_TEST(contains(md,
                      "| coulomb, dt 2e-5 | rpm 30, Bo 0, mu 0.6 | contact.stiffness = 800, dt 1e-5 | completed | "
                      "completed | no | angle_global_deg "),
             md);

  // Finished, the stand-ins are read from their study.json, as the grid is; unfinished, from their
  // points, a missing one as not run yet.
  fs::remove_all(dir / "stand-ins" / "points");
  const Result again = run_drumdem("study " + file.string() + " --out " + dir.string() + " --report-only");
  BOOST_TEST_REQUIRE(again.status == 0, again.output);
  BOOST_TEST(
      contains(slurp(dir / "thesis-section4" / "report.md"), "| completed | completed | no | angle_global_deg "));
  fs::remove(dir / "stand-ins" / "study.json");
  const Result partial = run_drumdem("study " + file.string() + " --out " + dir.string() + " --report-only");
  BOOST_TEST_REQUIRE(partial.status == 0, partial.output);
  BOOST_TEST(contains(slurp(dir / "thesis-section4" / "report.md"), "| completed | pending: not run yet | no |  |"));

  const auto refused = [&](const std::string& name, const std::string& text, const std::string& expected) {
    const Result bad = run_drumdem("study " + write_scene(name, text).string() + " --out " + dir.string() + " --plan");
    BOOST_TEST(bad.status == 2, name);
    BOOST_TEST(contains(bad.output, expected), name << ": " << bad.output);
  };
  std::string no_claims = grid;
  no_claims.erase(no_claims.find("claims = "), std::string("claims = \"thesis-section4\"\n").size());
  refused("no-claims", no_claims, "stand-ins serve the claims report; allowed only with claims = \"thesis-section4\"");
  std::string missing = grid;
  missing.replace(missing.find("mini-stand-ins.toml"), 19, "nowhere.toml");
  refused("missing", missing, "nowhere.toml': no such file; allowed: a study file");
  std::string nested = tiny_stand_ins("", one_point);
  nested.insert(nested.find("seeds = "), "stand_ins = \"mini-stand-ins.toml\"\n");
  write_scene("mini-nested-stand-ins", nested);
  std::string names_nested = grid;
  names_nested.replace(names_nested.find("mini-stand-ins.toml"), 19, "mini-nested-stand-ins.toml");
  refused("names-nested", names_nested, "a stand-in study names no stand-ins of its own");
  // Checked when the study is loaded, not when its report is written hours later.
  const auto named = [&](const std::string& name, const std::string& sweep) {
    write_scene(name, tiny_stand_ins("", sweep));
    std::string text = grid;
    text.replace(text.find("mini-stand-ins.toml"), 19, name + ".toml");
    return text;
  };
  refused(
      "stands-in-for-nothing", named("mini-stand-ins-at-70", R"("contact.friction_model" = ["coulomb"]
"integrator.dt" = [1e-5]
"drum.rpm" = [70.0]
"cohesion.bond" = [0.0]
"contact.friction" = [0.6]
)"),
      "(cohesion.bond=0, contact.friction=0.6, contact.friction_model=\"coulomb\", drum.rpm=70, integrator.dt=1e-05, "
      "run.seed=1) stands in for no configuration of the grid");
  refused("two-for-one", named("mini-stand-ins-two-dts", R"("contact.friction_model" = ["coulomb"]
"integrator.dt" = [1e-5, 5e-6]
"drum.rpm" = [30.0]
"cohesion.bond" = [0.0]
"contact.friction" = [0.6]
)"),
          "both stand in for point 0 of the grid");
  std::string other_scene = tiny_stand_ins("", one_point);
  other_scene.replace(other_scene.find("small-drum.toml"), 15, "thesis-drum.toml");
  write_scene("mini-other-scene", other_scene);
  std::string names_other = grid;
  names_other.replace(names_other.find("mini-stand-ins.toml"), 19, "mini-other-scene.toml");
  refused("names-other-scene", names_other, "allowed: the same scene file");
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
