#pragma once
// The free surface of the pile and its angles (thesis §4 and §4.3, MODEL.md §7).
//
// Definitions, including the choices where the thesis is loose:
//  - Columns one mean grain diameter d wide tile [-R, R]; in each column of each frame the
//    grain with the largest centre height is a surface point (its centre).
//  - The surface span (the thesis: "columns inside the pile's surface span"): a line is fitted
//    through all points, it meets the circle of radius R - d at x1 < x2, and only columns whose
//    centre lies in [x1 + d, x2 - d] are kept (next to the wall the highest grain sits on the
//    wall, not on the free surface); the line is refitted and the span found again, twice.
//  - Global dynamic angle: least-squares line y = a x + b through the kept points of all
//    frames (GSL), angle = atan(a) in degrees.
//  - Local angles: the kept points of all frames sorted by x, split by count into the first
//    quarter, the central half and the last quarter, one least-squares line each.
//  - theta_mid per frame: the same central-half fit on one frame's points; its standard
//    deviation over frames is the temporal fluctuation. The global and the other local angles
//    are fitted per frame the same way; a frame with fewer than 8 kept points has none.
//  - Spatio-temporal fluctuation: for each kept column the standard deviation over frames of
//    its surface height; the mean over the central 50% of kept columns, divided by d.
#include <vector>

#include "measure/run_frames.hpp"

namespace drumdem {

struct SurfacePoint {
  double x, y;
  int frame;  // position in RunFrames::frames
  int column;
};

struct LineFit {
  double slope = 0, intercept = 0;
  double angle_degrees() const;
};

// Least-squares line through points [begin, end) (GSL). Throws with fewer than 2 points.
LineFit fit_line(const std::vector<SurfacePoint>& points, std::size_t begin, std::size_t end);

struct SurfaceAnalysis {
  double column_width = 0;                 // d, m
  int first_column = 0, last_column = -1;  // kept span, inclusive
  std::vector<SurfacePoint> points;        // kept points of all frames, sorted by x
  LineFit global, bottom, mid, top;
  std::vector<double> global_angle_per_frame, bottom_angle_per_frame, mid_angle_per_frame,
      top_angle_per_frame;        // degrees
  std::vector<int> angle_frames;  // the frame (position in RunFrames::frames) of each per-frame angle
  double fluctuation_over_d = 0;  // spatio-temporal <sigma> / d
};

// Throws std::runtime_error for a drum-less run or frames without grains in the surface band.
SurfaceAnalysis analyse_surface(const RunFrames& run);

}  // namespace drumdem
