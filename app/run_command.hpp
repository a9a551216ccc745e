#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace drumdem {

struct RunOptions {
  std::filesystem::path scene;  // optional with resume: the scene is then the checkpoint's
  std::filesystem::path out;
  std::vector<std::string> overrides;
  bool force = false;
  bool allow_coarse_dt = false;
  bool snapshot = true;
  bool paraview = true;  // .vtp frames and frames.pvd beside the CSV frames
  bool quiet = false;
  std::filesystem::path resume;  // a run directory to continue from its checkpoint
};

// Exit statuses of `drumdem run` (and of every command that runs scenes).
enum ExitStatus : int { exit_ok = 0, exit_failure = 1, exit_refused = 2, exit_fault = 3, exit_interrupted = 4 };

// SIGINT and SIGTERM ask the running loops to stop after their current step (request_stop).
void install_stop_handlers();

// `drumdem run`: returns the process exit status. Throws SceneError for refused input.
int run_command(const RunOptions& options);

}  // namespace drumdem
