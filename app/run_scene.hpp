#pragma once
// The library call under `drumdem run` (and under every study point): run a scene, or resume a
// run from its checkpoint, into a directory, and say how it ended as a value. The command line
// and the study both call it; neither goes through the other.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "integrators/simulation.hpp"
#include "io/run_status.hpp"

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
  std::optional<int> threads;    // the kernel's threads; unset: run.threads, else every core
};

// A run as it ended (in this session), with what run.json records about it.
struct RunResult {
  RunStatus status = RunStatus::running;  // completed, interrupted or failed once run_scene returns
  std::filesystem::path directory;
  SimulationReport report;  // steps, frames, force evaluations, wall time, the fault
  std::uint64_t last_checkpoint_step = 0;
  std::size_t grains = 0;
  double dt = 0;  // s
  std::string scheme;
  int threads = 1;
  std::string resume_command;               // what continues an interrupted run
  bool interrupted_while_settling = false;  // stopped before t = 0: a resume settles again
  // Set when the run stopped because a frame, index or checkpoint could not be written (disk
  // full, directory read-only or removed); status is then failed and a resume continues it.
  std::optional<std::string> write_error;
  bool write_error_unrecorded = false;  // run.json could not be updated to say so either
  double simulated_time() const { return static_cast<double>(report.steps) * dt; }
};

// A dt that resolves a collision in fewer steps is refused unless allow_coarse_dt is set.
inline constexpr double min_steps_per_collision = 10.0;

// Runs (or, with options.resume, continues) the scene. Throws SceneError for input it refuses,
// before anything is written. Progress goes to stderr unless options.quiet.
RunResult run_scene(const RunOptions& options);

// The run that a run.json in dir records, when it can be read: its status and the figures above
// (the fault's diagnostic in report.fault->what).
std::optional<RunResult> recorded_run(const std::filesystem::path& dir);

}  // namespace drumdem
