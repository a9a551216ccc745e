#pragma once
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "measure/profile.hpp"

namespace drumdem {

struct AnalyseOptions {
  std::vector<std::filesystem::path> runs;
  bool series = false;
  std::filesystem::path out;  // default: RUN/analysis
  double skip = -1;           // s; < 0: the scene's run.transient
};

// One run measured: measurements.json's content, the velocity profile, the drum radius.
struct RunMeasurements {
  nlohmann::ordered_json measurements;
  VelocityProfile profile;
  double drum_radius = 0;
};

// Measures the run in run_dir from skip_seconds on (< 0: its run.transient) and writes
// measurements.json and the figures to out_dir (empty: RUN/analysis).
RunMeasurements measure_run(const std::filesystem::path& run_dir, double skip_seconds,
                            const std::filesystem::path& out_dir, bool quiet);

// `drumdem analyse`: returns the exit status.
int analyse_command(const AnalyseOptions& options);

}  // namespace drumdem
