#pragma once
// Figures are gnuplot scripts written next to their data and run once; the script stays, so a
// user can restyle any figure without rerunning anything.
#include <filesystem>
#include <string>

#include "measure/run_frames.hpp"

namespace drumdem {

// Writes `script` to script_path and runs gnuplot on it from its directory. Throws with
// gnuplot's exit status when it fails.
void run_gnuplot(const std::filesystem::path& script_path, const std::string& script);

// The plot element drawing a frame's grains as disks coloured by speed: writes their x, y,
// radius and speed to `data` as raw little-endian doubles (gnuplot reads them in one pass, with no
// text to parse) and returns "'DATA' binary ... with circles ...", for a plot of the drum
// (900 x 860 canvas). Where a disk would be under two pixels across (the thesis's grains from
// about 60000 of them), every k-th grain is drawn as a dot instead, at most 250000 of them:
// gnuplot holds every point it plots (1M disks took it 1.1 GB and 20 s), and the picture is the
// same at that scale.
std::string grains_plot(const Frame& grains, const std::filesystem::path& data, double drum_radius, double mean_radius);

// A frame drawn inside the drum outline (thesis Figure 22). frame is a frames/frame_NNNNNN.csv or
// .vtp file; the PNG, its .gp script and the .bin data it plots go to png's folder.
void snapshot_figure(const std::filesystem::path& frame, const std::filesystem::path& png, double drum_radius,
                     double mean_radius, const std::string& title);

}  // namespace drumdem
