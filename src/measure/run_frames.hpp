#pragma once
// Reads what `drumdem run` wrote: run.json (drum radius and rotation) and the CSV frames listed
// in frames/index.csv. Throws std::runtime_error naming the file and what is wrong.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace drumdem {

struct Frame {
  int index = 0;
  double time = 0;  // s
  std::vector<double> x, y, vx, vy, omega, radius;
  std::size_t size() const { return x.size(); }
};

struct RunFrames {
  std::optional<double> drum_radius;  // m; none for a drum-less run
  double drum_angular_velocity = 0;   // rad/s
  double froude = 0, bond = 0;
  std::string status;  // run.json's status (io/run_status.hpp), kept as text: an unknown one is reported as written
  std::vector<Frame> frames;
  double mean_diameter() const;  // over the first frame's grains, m
};

// Frames with time >= skip (s) only.
RunFrames read_run(const std::filesystem::path& run_directory, double skip);
Frame read_frame_csv(const std::filesystem::path& file);

}  // namespace drumdem
