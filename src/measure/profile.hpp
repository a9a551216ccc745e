#pragma once
// The velocity profile across the flowing layer (thesis §4.1, §4.2; MODEL.md §7), and the
// pile's isoperimetric ratio (§4.4). Definitions and choices:
//  - The mean surface is the global line y = a x + b; u = (1, a)/|.| points up the slope, the
//    normal n = (a, -1)/|.| into the pile, and the profile runs along n from the point M of the
//    line closest to the drum axis (the middle of its chord) to the wall.
//  - Grains whose centre lies within d/2 of that normal line (a band one diameter wide) are
//    binned by depth s = (r - M).n in bins one diameter wide centred on 0, d, 2d, ...; each bin
//    is placed at the mean depth of its grains (the surface bin holds only grains below the
//    surface, so its centre would misplace it by about d/4 and bend a linear profile).
//  - Velocity: the rotating-frame velocity v - omega_d x r projected on -u, so that the
//    down-slope flow is positive; averaged per bin over all grains of all frames.
//  - surface_velocity: the shallowest bin holding grains (depth 0, or deeper where a curved
//    surface lies below the fitted line at its middle, as at 70 rpm), rotating frame. Flowing-layer depth (the
//    thesis's "extent of the linear region"): the first depth where the down-slope velocity in
//    the *lab* frame reaches zero, interpolated between bins: the flowing layer moves down, the
//    pile below it up with the drum (the usual definition in the rotating-drum literature). The
//    rotating-frame velocity need not reach zero: with the slip-only Coulomb friction the bulk
//    creeps against the drum (measured on the thesis drum at 30 rpm: 0.02 m/s, 13% of the wall
//    speed, still after 1.5 s), so its zero crossing is no measure.
//  - Plug flow: the derivative dv/ds by differences of the profile smoothed over three bins
//    (the end bins unsmoothed); if its largest magnitude within the flowing layer lies below the
//    surface and beats the surface slope by 10% (so that noise on a linear profile does not
//    count), the profile has an inflection there and that depth is the plug-flow depth;
//    otherwise there is no plug flow (null).
//  - Isoperimetric ratio 4 pi A / L^2 of the pile's cross-section: the polygon made of the
//    mean surface point of each kept column, closed at each end where the surface itself meets
//    the wall (the end column's point continued outwards with the shape of the least-squares
//    parabola through the mean points of that end's quarter of the kept columns, at least
//    three), and below by the wall's arc. Not where the global line meets the wall: on a
//    curved surface that point lies far from the surface's end, and the polygon gains a
//    spurious edge (a convex test pile whose exact ratio is 0.84 measured 0.67).
#include <optional>
#include <vector>

#include "measure/run_frames.hpp"
#include "measure/surface.hpp"

namespace drumdem {

struct VelocityProfile {
  std::vector<double> depth;                                // mean depth of each bin's grains, m
  std::vector<double> velocity;                             // down-slope, rotating frame, m/s
  std::vector<double> lab_velocity;                         // down-slope, lab frame, m/s
  std::vector<std::optional<double>> velocity_uncertainty;  // block standard error over frames
  std::vector<int> samples;                                 // grains counted per bin, all frames
  std::vector<double> derivative_depth, derivative;         // of the smoothed profile, 1/s
  double wall_depth = 0;                                    // depth of the wall along the normal, m
  double surface_velocity = 0;                              // m/s
  std::optional<double> surface_velocity_uncertainty;
  std::optional<double> flowing_layer_depth;  // m
  std::optional<double> plug_flow_depth;      // m
};

VelocityProfile velocity_profile(const RunFrames& run, const SurfaceAnalysis& surface);

// Isoperimetric ratio 4 pi A / L^2 of the pile under the mean surface.
double isoperimetric_ratio(const SurfaceAnalysis& surface, double drum_radius);

}  // namespace drumdem
