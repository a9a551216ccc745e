#pragma once
// The thesis's section 4, claim by claim (issue 14): each conclusion it draws from its Figure 21
// grid, quoted, is turned into tests on a study's configurations (trends as fitted slopes with
// their uncertainties, levels against stated ranges) and judged for every friction model (and
// dt) the study ran: holds, does not hold, not resolved (the data cannot tell), or not measured
// (the study lacks the points). Written by `drumdem study` when the study file says
// claims = "thesis-section4": DIR/thesis-section4/report.md, claims.json and one figure per
// thesis figure that plots data.
//
// How a test is judged, with u its standard uncertainty (block averaging within runs, scatter
// between seeds; a fitted slope's from the weighted least-squares covariance, scaled by
// sqrt(chi^2/dof) when the points scatter more than their uncertainties):
//  - a trend ("rises", "falls"): holds when the slope has the claimed sign beyond 2u, does not
//    hold when it has the other sign beyond 2u, not resolved otherwise;
//  - a level or a range ("about a third", "constant within 1 degree"): holds inside the range,
//    does not hold when more than 2u outside it, not resolved in between.
// A quantity without an uncertainty (one seed, and a measure that has no error estimate within
// a run: the flowing-layer and plug-flow depths, the isoperimetric ratio, the fluctuations) can
// hold a range it lies in, but can resolve nothing else: its tests are "not resolved". A fitted
// slope always has one (from the residuals when its points have none).
// Three tests judge a shape, not a value, and have fixed thresholds instead: the R^2 of a straight
// line (a linear profile, a surface velocity linear in rpm: holds >= 0.95, does not hold < 0.90),
// the still layer's speed (holds <= 10 %, does not hold > 20 % of the surface velocity) and the
// Dury fit's RMS residual (holds <= 1.5 degrees, does not hold > 3); between: not resolved.
// Series: a trend along Fr (rpm) is tested at each Bo the grid sweeps rpm at (mu at the study's
// reference value, else the base scene's); along Bo at each rpm the grid sweeps Bo at (only the
// longest such series: the grid's own Bo sweeps); along mu at each Bo it sweeps mu at.
// A claim holds when each of its tests holds; it does not hold when any does not.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "studies/study_analysis.hpp"
#include "studies/study_file.hpp"

namespace drumdem {

enum class Verdict { holds, does_not_hold, not_resolved, not_measured };
std::string verdict_text(Verdict v);

Verdict expect_sign(double value, double uncertainty, int sign);
Verdict expect_within(double value, double uncertainty, double low, double high);
// does not hold > not measured > not resolved > holds; no verdicts: not measured.
Verdict combine_verdicts(const std::vector<Verdict>& verdicts);

struct FittedSlope {
  double slope = 0, uncertainty = 0, intercept = 0, r_squared = 0;
  int points = 0;
};
// Weighted least squares y = a + b x with weights 1/u^2 (unweighted, with the residuals'
// covariance, when an uncertainty is missing or zero). Nothing with fewer than 3 points.
std::optional<FittedSlope> fitted_slope(const std::vector<double>& x, const std::vector<double>& y,
                                        const std::vector<double>& u);

struct ClaimTest {
  std::string what;  // e.g. "slope of theta_bottom against Fr at Bo 0"
  double value = 0, uncertainty = 0;
  std::string unit;
  Verdict verdict = Verdict::not_measured;
};

struct ClaimOutcome {
  Verdict verdict = Verdict::not_measured;
  std::vector<ClaimTest> tests;
};

struct ClaimRow {
  std::string id, section, figures, quote_fr, quote_en, criterion;
  std::vector<ClaimOutcome> per_model;  // in ThesisClaims::models order
};

// A configuration of the stand-in study (Study::stand_ins) and what became of it.
struct StandInRecord {
  std::string model;               // the grid's model it may stand in for (the same friction law and rolling)
  std::string where;               // "rpm 70, Bo 20, mu 0.6"
  std::string numerics;            // what it runs differently: its study's [set] values the grid's lacks, and its dt
  std::string grid, stand_in;      // each configuration's status (and diagnostic), or "not in the grid"
  bool used = false;               // judged in place of the grid's configuration, which did not complete
  std::vector<ClaimTest> offsets;  // stand-in minus grid per observable, where both completed
};

struct ThesisClaims {
  std::vector<std::string> models;  // one per friction law and dt the study ran
  std::vector<ClaimRow> rows;
  std::vector<StandInRecord> stand_ins;
};

// The stand-in study and its results, when the grid has one.
struct StandIns {
  const Study* study = nullptr;
  const StudyAnalysis* analysis = nullptr;
};

// A stand-in configuration replaces the grid's of the same law, rpm, Bo and mu only when a seed of
// that one stopped at a numerical fault (not a run killed or refused a write, which running the
// study again reruns, nor one pending); its points then enter every test and figure of that model.
// Throws StudyError when a stand-in's law is not exactly one of the grid's models (load_study
// refuses such a stand-in study first).
ThesisClaims evaluate_thesis_claims(const Study& study, const StudyAnalysis& analysis, const StandIns& stand_ins = {});

// report.md (with a "Stand-ins" section when there are stand-ins), claims.json and the figures, in dir.
void write_thesis_claims(const Study& study, const StudyAnalysis& analysis, const std::filesystem::path& dir,
                         const StandIns& stand_ins = {});

}  // namespace drumdem
