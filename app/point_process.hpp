#pragma once
// A study point's run in a process of its own: `drumdem run` started from the study, so that a
// point the kernel kills (out of memory), a point killed by hand or one that crashes fails
// alone; the study records why and goes on with the others.
#include <filesystem>
#include <optional>
#include <string>

#include "app/run_scene.hpp"

namespace drumdem {

struct PointProcess {
  int exit_code = -1;            // drumdem run's exit status (app/run_command.hpp), when it exited
  std::optional<int> signal;     // the signal that ended it, when it was killed
  std::string log;               // what it wrote on stderr
  std::string ended_by() const;  // "exit status N" or "signal N (SIGKILL)"
};

// Runs `drumdem run` (this executable) with the options, stderr into log_file, and waits for it.
// A stop request (Ctrl-C, SIGTERM) reaching the study is passed on to the run, once, so the run
// checkpoints and stops as `drumdem run` does.
PointProcess run_in_own_process(const RunOptions& options, const std::filesystem::path& log_file);

// What `drumdem run --as-study-point` does at its start: a stop signal delivered twice (by the
// terminal to the whole group, and by the study) is one request, and the run is asked to stop
// if its study dies first.
void become_study_point();

}  // namespace drumdem
