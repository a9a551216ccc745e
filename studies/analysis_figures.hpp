#pragma once
// The figures of `drumdem analyse`, each a PNG with its data as CSV and its gnuplot script:
//  snapshot.png      a frame, grains coloured by speed, the fitted surface and its normal (thesis Fig. 22, 25)
//  surface.png       the surface points of all frames and the three local fits (Fig. 33)
//  profile.png       rotating-frame velocity and its derivative against depth d/R (Fig. 23, 28)
//  theta_mid.png     theta_mid and the global angle over time (Fig. 50), from angles.csv (every angle per frame)
#include <filesystem>

#include "measure/profile.hpp"
#include "measure/run_frames.hpp"
#include "measure/surface.hpp"

namespace drumdem {

// The angles' time series, one row per frame with a fit (its time, then the global, bottom, mid
// and top angles): intermittent avalanches and slumps show here, not in the means.
void write_angles_csv(const RunFrames& run, const SurfaceAnalysis& surface, const std::filesystem::path& file);

void write_analysis_figures(const RunFrames& run, const SurfaceAnalysis& surface, const VelocityProfile& profile,
                            const std::filesystem::path& directory);

}  // namespace drumdem
