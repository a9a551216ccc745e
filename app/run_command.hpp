#pragma once
// `drumdem run`: the command line over run_scene (app/run_scene.hpp).
#include "app/run_scene.hpp"

namespace drumdem {

// Exit statuses of `drumdem run` (and of every command that runs scenes).
enum ExitStatus : int { exit_ok = 0, exit_failure = 1, exit_refused = 2, exit_fault = 3, exit_interrupted = 4 };

// SIGINT and SIGTERM ask the running loops to stop after their current step (request_stop).
void install_stop_handlers();

// The exit status that reports a run's end: 0 completed, 3 numerical fault, 4 interrupted.
int exit_status(RunStatus status);

// How a run ended, on stderr: a numerical fault (with its diagnostic and what was kept) and an
// interruption always, a completed run's cost unless quiet.
void print_run_end(const RunResult& run, bool quiet);

// `drumdem run`: runs the scene, says how it ended on stderr, returns the process exit status.
// Throws SceneError for refused input.
int run_command(const RunOptions& options);

}  // namespace drumdem
