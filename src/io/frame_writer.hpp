#pragma once
// Writes a run's frames, SI, lab frame, in one of two formats (run.frame_format):
//   csv (default): DIR/frames/frame_NNNNNN.csv (header id,x,y,vx,vy,omega,radius; numbers in
//     their shortest round-trip form), and, unless paraview is false, the same frame as a binary
//     .vtp beside it with the collection DIR/frames.pvd;
//   vtk: the binary .vtp frames and frames.pvd only (io/vtk_frame.hpp), for large runs.
// DIR/frames/index.csv (frame,time,file) names the frames `drumdem analyse` reads. Either way a
// frame holds the state bit for bit.
#include <filesystem>
#include <string>
#include <vector>

#include "core/exact_text.hpp"
#include "core/frame_format.hpp"

#include "core/grains.hpp"

namespace drumdem {

class FrameWriter {
 public:
  // paraview = false with csv: CSV frames and index.csv only (no .vtp, no frames.pvd).
  explicit FrameWriter(std::filesystem::path run_directory, FrameFormat format = FrameFormat::csv,
                       bool paraview = true);

  void write(const Grains& grains, int frame, double time);
  // A resumed run: frames 0..times.size()-1 are already on disk, at these times.
  void adopt(const std::vector<double>& times);
  // Rewrites index.csv and frames.pvd with every frame written so far.
  void write_indexes() const;

  int frames_written() const { return static_cast<int>(entries_.size()); }
  // The last frame written, in the run's format (what index.csv names).
  std::filesystem::path last_frame() const;

  static std::string frame_csv(const Grains& grains);

 private:
  const char* extension() const { return format_ == FrameFormat::csv ? ".csv" : ".vtp"; }

  struct Entry {
    int frame;
    double time;
    std::string name;  // without extension
  };
  std::filesystem::path directory_;
  FrameFormat format_;
  bool vtp_;  // .vtp frames and frames.pvd
  std::vector<Entry> entries_;
};

}  // namespace drumdem
