#pragma once
// Writes a run's frames: DIR/frames/frame_NNNNNN.csv (header id,x,y,vx,vy,omega,radius, SI,
// lab frame), DIR/frames/index.csv (frame,time,file), and the same frames for ParaView:
// DIR/frames/frame_NNNNNN.vtp and the collection DIR/frames.pvd. Numbers are written in their
// shortest round-trip form, so a frame holds the state bit for bit.
#include <filesystem>
#include <string>
#include <vector>

#include "core/exact_text.hpp"

#include "core/grains.hpp"

namespace drumdem {

class FrameWriter {
 public:
  // paraview = false: CSV frames and index.csv only (no .vtp, no frames.pvd).
  explicit FrameWriter(std::filesystem::path run_directory, bool paraview = true);

  void write(const Grains& grains, int frame, double time);
  // A resumed run: frames 0..times.size()-1 are already on disk, at these times.
  void adopt(const std::vector<double>& times);
  // Rewrites index.csv and frames.pvd with every frame written so far.
  void write_indexes() const;

  int frames_written() const { return static_cast<int>(entries_.size()); }
  std::filesystem::path last_frame_csv() const;

  static std::string frame_csv(const Grains& grains);

 private:
  struct Entry {
    int frame;
    double time;
    std::string name;  // without extension
  };
  std::filesystem::path directory_;
  bool paraview_;
  std::vector<Entry> entries_;
};

}  // namespace drumdem
