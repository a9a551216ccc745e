#pragma once
// Figures are gnuplot scripts written next to their data and run once; the script stays, so a
// user can restyle any figure without rerunning anything.
#include <filesystem>
#include <string>

namespace drumdem {

// Writes `script` to script_path and runs gnuplot on it from its directory. Throws with
// gnuplot's exit status when it fails.
void run_gnuplot(const std::filesystem::path& script_path, const std::string& script);

// A frame drawn as disks coloured by speed inside the drum outline (thesis Figure 22).
// frame_csv is a frames/frame_NNNNNN.csv file of `grains` grains of mean radius mean_radius; the
// PNG and its .gp script go to png. Where a disk would be under two pixels across (the thesis's
// grains from about 60000 of them), every k-th grain is drawn as a dot instead, at most 250000 of them:
// gnuplot holds every point it plots (1M disks took it 1.1 GB and 20 s), and the picture is the
// same at that scale.
void snapshot_figure(const std::filesystem::path& frame_csv, const std::filesystem::path& png, double drum_radius,
                     std::size_t grains, double mean_radius, const std::string& title);

}  // namespace drumdem
