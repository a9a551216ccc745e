#include "app/run_command.hpp"

#include <csignal>
#include <cstdio>

#include "io/checkpoint.hpp"

namespace drumdem {

namespace {

void on_stop_signal(int signal) {
  request_stop();
  std::signal(signal, SIG_DFL);  // a second Ctrl-C stops at once
}

}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  // A file-size limit (ulimit -f) is a full disk to drumdem: the write fails with EFBIG and the
  // run stops with its checkpoint kept, instead of the process being killed mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
}

int exit_status(RunStatus status) {
  switch (status) {
    case RunStatus::completed:
      return exit_ok;
    case RunStatus::interrupted:
      return exit_interrupted;
    case RunStatus::failed:
      return exit_fault;
    case RunStatus::running:
      break;
  }
  return exit_failure;
}

int run_command(const RunOptions& options) {
  const RunResult run = run_scene(options);
  print_run_end(run, options.quiet);
  return exit_status(run.status);
}

void print_run_end(const RunResult& run, bool quiet) {
  const SimulationReport& report = run.report;
  const std::filesystem::path& out = run.directory;
  // frames/ is made at the start. `rm -rf` of the directory removes frames/ first, so a write can
  // fail while the directory still stands: then, as when frames/ alone is removed, the frames
  // written so far are gone and a resume would leave a run with a hole.
  if (run.write_error && !std::filesystem::exists(out)) {
    std::fprintf(stderr,
                 "drumdem run: stopped: %s\n  the output directory %s was removed during the run: nothing is left to "
                 "resume; run it again\n",
                 run.write_error->c_str(), out.c_str());
  } else if (run.write_error && !std::filesystem::exists(out / "frames")) {
    std::fprintf(stderr,
                 "drumdem run: stopped: %s\n  the frames folder %s was removed during the run: the frames written so "
                 "far are gone; run it again (with --force)\n",
                 run.write_error->c_str(), (out / "frames").c_str());
  } else if (run.write_error && !std::filesystem::exists(checkpoint_path(out))) {
    std::fprintf(stderr,
                 "drumdem run: stopped: %s\n  no checkpoint had been written yet: run it again (with --force)\n",
                 run.write_error->c_str());
  } else if (run.write_error) {
    std::fprintf(stderr,
                 "drumdem run: stopped: %s\n  the last good checkpoint (step %llu) is %s%s; once the disk takes files "
                 "again (free space, restore the directory's permissions), continue with: %s\n",
                 run.write_error->c_str(), static_cast<unsigned long long>(run.last_checkpoint_step),
                 checkpoint_path(out).c_str(),
                 run.write_error_unrecorded ? " (run.json could not be updated to say so)" : "",
                 run.resume_command.c_str());
  } else if (run.status == RunStatus::failed) {
    std::fprintf(stderr,
                 "drumdem run: numerical fault at %s\n  frames written before it (%d) are intact in %s; the last good "
                 "checkpoint (step %llu) is %s\n",
                 report.fault->what.c_str(), report.frames, (out / "frames").c_str(),
                 static_cast<unsigned long long>(run.last_checkpoint_step), checkpoint_path(out).c_str());
  } else if (run.interrupted_while_settling) {
    std::fprintf(stderr,
                 "drumdem run: interrupted while the fill was settling (before t = 0); checkpoint written; continue "
                 "with: %s (the settling is redone from its start)\n",
                 run.resume_command.c_str());
  } else if (run.status == RunStatus::interrupted) {
    std::fprintf(stderr, "drumdem run: interrupted at step %llu (t = %g s); checkpoint written; continue with: %s\n",
                 static_cast<unsigned long long>(report.steps), run.simulated_time(), run.resume_command.c_str());
  } else if (!quiet) {
    std::fprintf(stderr, "drumdem run: %llu steps in %.2f s wall (%.3g grain-steps/s); %d frames in %s\n",
                 static_cast<unsigned long long>(report.steps), report.wall_seconds, report.grain_steps_per_second,
                 report.frames, out.c_str());
  }
}

}  // namespace drumdem
