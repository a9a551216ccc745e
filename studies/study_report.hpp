#pragma once
// A study's results turned into answers: study.json (configurations, errors against the
// reference, the dt selection), points.csv (one row per run), report.md and its figures
// (work-precision on the drum and on the verification references, sensitivity of every
// observable, velocity profiles).
//
// Definitions:
//  - A configuration is a point without its seed; its value is the mean over seeds, its
//    uncertainty sqrt(sum u_i^2 / n^2 + s^2 / n) (block-averaging error of each run, and the
//    scatter between seeds when there are several).
//  - The reference is the configuration named in [reference] (the finest integrator.dt among
//    those matching, when dt is swept). Error = value - reference value, with uncertainty
//    sqrt(u^2 + u_ref^2). "within" means not shown to exceed the tolerance, |error| <= tolerance
//    + 2 u; "conclusive" means 2 u <= tolerance (otherwise the comparison is noise-limited and
//    the report says so); "resolved" means |error| > 2 u: the observable is still changing.
//  - velocity_profile: the RMS over depth bins of the difference of the rotating-frame profile
//    from the reference's; its uncertainty is the RMS of the bins' combined uncertainties.
//  - dt selection, per family (the configurations that differ only by integrator.dt): the
//    largest dt such that it and every finer dt completed and stayed within every tolerance.
//    Its cost for a thesis-length run (50 s simulated) is the measured wall time per simulated
//    second times 50, against the same at the thesis's dt of 5e-6 s (measured when that dt is
//    in the family, otherwise scaled from the family's finest dt by the number of steps).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/study_file.hpp"
#include "verification/catalogue.hpp"

namespace drumdem {

struct StudyReportSettings {
  int ranks = 1;
  int jobs = 1;
};

inline constexpr double thesis_dt = 5e-6;        // s, the thesis's timestep
inline constexpr double thesis_duration = 50.0;  // s simulated, the thesis's run length

// points: one result per study point, in index order (as run_point writes them). Returns the
// dt selection (also in study.json).
nlohmann::ordered_json write_study_report(const Study& study, const std::vector<nlohmann::json>& points,
                                          const Verification* verification, const std::filesystem::path& out,
                                          const StudyReportSettings& settings);

// The selection as a few lines of text, for the terminal.
std::string selection_summary(const nlohmann::ordered_json& selection);

}  // namespace drumdem
