#pragma once
// Reads what `drumdem run` wrote (or another tool wrote in its format): run.json (drum radius and
// rotation) and the frames listed in frames/index.csv (CSV, or binary .vtp with
// run.frame_format = "vtk"). Every file is read with bounds: a
// regular file only (no device, no FIFO), run.json and index.csv up to 256 MiB, a frame up to
// 4 GiB, a line up to 4096 bytes, finite numbers, radii > 0, and index.csv may name only files
// in frames/ itself. Throws FrameError naming the file, the line and what is wrong.
#include <filesystem>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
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

struct FrameError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

inline constexpr std::size_t max_csv_line_bytes = 4096;

// Frames with time >= skip (s) only.
RunFrames read_run(const std::filesystem::path& run_directory, double skip);
// A frame in either format drumdem writes: .vtp is binary VTK (io/vtk_frame.hpp), anything else CSV.
Frame read_frame(const std::filesystem::path& file);
Frame read_frame_csv(const std::filesystem::path& file);
Frame parse_frame_vtp(std::string_view bytes, const std::string& name);
// The same from a stream (what the fuzzer drives); name is used in messages.
Frame parse_frame_csv(std::istream& in, const std::string& name);

}  // namespace drumdem
