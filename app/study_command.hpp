#pragma once
#include <filesystem>

namespace drumdem {

struct StudyOptions {
  std::filesystem::path study;
  std::filesystem::path out;
  int jobs = 1;            // points run at once in this process (threads)
  bool select_dt = false;  // print the recommended dt per scheme at the end
  bool quiet = false;
};

// `drumdem study`: runs (or resumes) every point of a study, analyses it, and on rank 0 writes
// study.json, points.csv, report.md and the figures. Under mpirun the points are spread over
// the ranks. Returns the exit status (4 when interrupted: rerun the same command to continue).
int study_command(const StudyOptions& options);

}  // namespace drumdem
