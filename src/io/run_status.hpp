#pragma once
// The status a run records in its run.json, from its start to its end, and the text it is
// written as (what the study, analyse and the tests read back).
#include <optional>
#include <string>
#include <string_view>

namespace drumdem {

enum class RunStatus {
  running,      // written at the start; left there by a process that was killed
  completed,    // every step done, the last frame and checkpoint written
  interrupted,  // stopped on SIGINT/SIGTERM after a checkpoint: `drumdem run --resume` continues it
  failed,       // stopped at a numerical fault; the last good checkpoint is kept
};

inline std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::running:
      return "running";
    case RunStatus::completed:
      return "completed";
    case RunStatus::interrupted:
      return "interrupted";
    case RunStatus::failed:
      return "failed";
  }
  return "unknown";
}

// The status a run.json names, or nothing for a text that is not a status.
inline std::optional<RunStatus> parse_run_status(std::string_view text) {
  for (RunStatus s : {RunStatus::running, RunStatus::completed, RunStatus::interrupted, RunStatus::failed})
    if (to_string(s) == text) return s;
  return std::nullopt;
}

}  // namespace drumdem
