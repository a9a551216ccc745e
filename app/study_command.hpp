#pragma once
#include <filesystem>
#include <optional>

namespace drumdem {

struct StudyOptions {
  std::filesystem::path study;
  std::filesystem::path out;
  int jobs = 1;                // points run at once in this process (threads)
  std::optional<int> threads;  // threads of each point's kernel; unset: the cores / jobs
  bool select_dt = false;      // print the recommended dt per scheme at the end
  bool quiet = false;
  bool plan = false;         // validate, print the points and the estimated cost, run nothing
  bool report_only = false;  // rewrite the report from DIR/study.json, run nothing
  bool remeasure = false;    // measure the finished runs in DIR/points again, then the report
};

// Throughput assumed by --plan, per concurrent run: the thesis drum's rate measured with two runs
// at once on the 2-core development VM (one run alone: 2.6e7, README, Throughput).
inline constexpr double planning_grain_steps_per_second = 2.2e7;
// What each thread beyond the first adds to a run of at least parallel_grains grains, for --plan:
// the 4000-grain thesis drum after 5 s of rotation, re-sorted into cell order, ran at 2.95-3.18e7
// grain-steps/s on 2 threads against 2.02e7 on 1 on the 2-core VM (README, Throughput), a gain of
// 0.46-0.57; the lower end is taken, and more threads are assumed to add as much each (not
// measured here: this machine has 2 cores).
inline constexpr double planning_gain_per_extra_thread = 0.46;

// `drumdem study`: runs (or resumes) every point of a study, analyses it, and on rank 0 writes
// study.json, points.csv, report.md and the figures. Under mpirun the points are spread over
// the ranks. Returns the exit status (4 when interrupted: rerun the same command to continue).
int study_command(const StudyOptions& options);

}  // namespace drumdem
