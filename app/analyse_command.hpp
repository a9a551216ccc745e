#pragma once
#include <filesystem>
#include <vector>

namespace drumdem {

struct AnalyseOptions {
  std::vector<std::filesystem::path> runs;
  bool series = false;
  std::filesystem::path out;  // default: RUN/analysis
  double skip = -1;           // s; < 0: the scene's run.transient
};

// `drumdem analyse`: returns the exit status.
int analyse_command(const AnalyseOptions& options);

}  // namespace drumdem
