#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace drumdem {

struct RunOptions {
  std::filesystem::path scene;
  std::filesystem::path out;
  std::vector<std::string> overrides;
  bool force = false;
  bool allow_coarse_dt = false;
  bool snapshot = true;
  bool quiet = false;
};

// `drumdem run`: returns the process exit status.
int run_command(const RunOptions& options);

}  // namespace drumdem
