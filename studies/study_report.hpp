#pragma once
// A study's results turned into answers: study.json (configurations, errors against the
// reference, the dt selection), points.csv (one row per run), report.md and its figures
// (work-precision on the drum and on the verification references, sensitivity of every
// observable, velocity profiles). What the numbers mean is defined in studies/study_analysis.hpp.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/study_analysis.hpp"
#include "studies/study_file.hpp"
#include "verification/catalogue.hpp"

namespace drumdem {

struct StudyReportSettings {
  // How the points' runs were made; 0: not one setting (points that ran differently, or do not
  // record it: run_setup in each point.json).
  int ranks = 1;
  int jobs = 1;
  int threads = 0;          // the kernel threads each run was given (a scene below 1024 grains uses one)
  std::size_t pending = 0;  // points not run yet: a partial report of an unfinished study
};

// points: one result per study point, in index order (as run_point writes them); stand_in_points
// the same for the study's stand-ins (Study::stand_ins), pending where they have not run, for its
// claims report. Returns the dt selection (also in study.json).
nlohmann::ordered_json write_study_report(const Study& study, const std::vector<nlohmann::json>& points,
                                          const Verification* verification, const std::filesystem::path& out,
                                          const StudyReportSettings& settings,
                                          const std::vector<nlohmann::json>* stand_in_points = nullptr);

// The selection as a few lines of text, for the terminal.
std::string selection_summary(const nlohmann::ordered_json& selection);

}  // namespace drumdem
