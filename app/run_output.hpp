#pragma once
// What a run writes while it runs: the frames (CSV, and ParaView files unless asked not to),
// their index, the checkpoint after each frame, and the progress line on stderr. It is the time
// loop's observer; the manifest (run.json) is written around it by run_scene.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "integrators/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/frame_writer.hpp"

namespace drumdem {

class RunOutput : public SimulationObserver {
 public:
  RunOutput(const std::filesystem::path& dir, std::size_t grains, bool quiet, FrameFormat format, bool paraview)
      : writer_(dir, format, paraview),
        directory_(dir),
        grains_(grains),
        quiet_(quiet),
        started_(clock::now()),
        last_index_(started_),
        last_report_(started_) {}

  void frame(const Grains& g, int frame, double time) override {
    writer_.write(g, frame, time);
    // index.csv and frames.pvd are rewritten at most once a second, and always at the end.
    if (clock::now() - last_index_ > std::chrono::seconds(1)) {
      writer_.write_indexes();
      last_index_ = clock::now();
    }
  }

  void progress(double time, std::uint64_t step, std::uint64_t total) override {
    const auto now = clock::now();
    if (quiet_ || now - last_report_ < std::chrono::seconds(2)) return;
    last_report_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    const double rate = static_cast<double>(step) / elapsed;
    const double eta = static_cast<double>(total - step) / rate;
    std::fprintf(stderr, "\r  t = %.4g s  step %llu/%llu (%.1f%%)  %.3g grain-steps/s  ETA %.0f s   ", time,
                 static_cast<unsigned long long>(step), static_cast<unsigned long long>(total),
                 100.0 * static_cast<double>(step) / static_cast<double>(total), rate * static_cast<double>(grains_),
                 eta);
    reported_ = true;
  }

  void finish() {
    writer_.write_indexes();
    if (reported_) std::fprintf(stderr, "\n");
  }

  void keep_scene(std::string toml, std::string origin, std::vector<std::string> overrides, std::string scheme) {
    pending_.scene_toml = std::move(toml);
    pending_.scene_origin = std::move(origin);
    pending_.overrides = std::move(overrides);
    pending_.scheme = std::move(scheme);
  }
  void adopt_frames(const std::vector<double>& times) { writer_.adopt(times); }

  // The frame index is rewritten with each checkpoint, so a crash leaves both consistent.
  void checkpoint(const LoopState& state) override {
    writer_.write_indexes();
    last_index_ = clock::now();
    pending_.step = state.step;
    pending_.time = state.time;
    pending_.frames_written = state.frames_written;
    pending_.force_evaluations = state.force_evaluations;
    pending_.wall_seconds = state.wall_seconds;
    pending_.energy_bound = state.energy_bound;
    pending_.grains = state.grains;
    pending_.carried = state.carried;
    pending_.history = state.history;
    pending_.largest_overlap = state.largest_overlap;
    write_checkpoint(checkpoint_path(directory_), pending_);
    last_checkpoint_step_ = state.step;
  }
  std::uint64_t last_checkpoint_step() const { return last_checkpoint_step_; }
  const FrameWriter& writer() const { return writer_; }

 private:
  using clock = std::chrono::steady_clock;
  FrameWriter writer_;
  std::filesystem::path directory_;
  Checkpoint pending_;
  std::uint64_t last_checkpoint_step_ = 0;
  std::size_t grains_;
  bool quiet_;
  bool reported_ = false;
  clock::time_point started_, last_index_, last_report_;
};

}  // namespace drumdem
