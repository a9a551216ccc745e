#include "measure/surface.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include <gsl/gsl_fit.h>

#include "measure/statistics.hpp"

namespace drumdem {

double LineFit::angle_degrees() const { return std::atan(slope) * 180.0 / std::numbers::pi; }

LineFit fit_line(const std::vector<SurfacePoint>& points, std::size_t begin, std::size_t end) {
  if (end < begin + 2) throw std::runtime_error("a surface fit needs at least two surface points");
  std::vector<double> x, y;
  for (std::size_t k = begin; k < end; ++k) {
    x.push_back(points[k].x);
    y.push_back(points[k].y);
  }
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  return {c1, c0};
}

namespace {

// The x range where the line lies inside the circle of radius r, or an empty range.
std::pair<double, double> chord(const LineFit& line, double r) {
  // x^2 + (a x + b)^2 = r^2
  const double a = line.slope, b = line.intercept;
  const double qa = 1 + a * a, qb = 2 * a * b, qc = b * b - r * r;
  const double disc = qb * qb - 4 * qa * qc;
  if (disc <= 0) return {0, -1};
  return {(-qb - std::sqrt(disc)) / (2 * qa), (-qb + std::sqrt(disc)) / (2 * qa)};
}

}  // namespace

SurfaceAnalysis analyse_surface(const RunFrames& run) {
  if (!run.drum_radius) throw std::runtime_error("the surface analysis needs a drum: this run has no [drum]");
  if (run.frames.empty()) throw std::runtime_error("no frames to analyse (all before --skip, or none written)");
  const double R = *run.drum_radius;
  const double d = run.mean_diameter();
  if (!(d > 0)) throw std::runtime_error("the frames hold no grains");
  SurfaceAnalysis out;
  out.column_width = d;
  const int columns = static_cast<int>(std::ceil(2 * R / d));

  // The highest grain of every column of every frame.
  std::vector<SurfacePoint> candidates;
  for (std::size_t f = 0; f < run.frames.size(); ++f) {
    const Frame& frame = run.frames[f];
    std::vector<int> top(static_cast<std::size_t>(columns), -1);
    for (std::size_t i = 0; i < frame.size(); ++i) {
      const int c = static_cast<int>(std::floor((frame.x[i] + R) / d));
      if (c < 0 || c >= columns) continue;
      int& best = top[static_cast<std::size_t>(c)];
      if (best < 0 || frame.y[i] > frame.y[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
    }
    for (int c = 0; c < columns; ++c)
      if (top[static_cast<std::size_t>(c)] >= 0) {
        const auto i = static_cast<std::size_t>(top[static_cast<std::size_t>(c)]);
        candidates.push_back({frame.x[i], frame.y[i], static_cast<int>(f), c});
      }
  }
  if (candidates.size() < 2) throw std::runtime_error("no grains in the surface band: nothing to fit");

  auto keep_span = [&](const LineFit& line) {
    const auto [x1, x2] = chord(line, R - d);
    out.first_column = static_cast<int>(std::ceil((x1 + d + R) / d - 0.5));
    out.last_column = static_cast<int>(std::floor((x2 - d + R) / d - 0.5));
    out.points.clear();
    for (const auto& p : candidates)
      if (p.column >= out.first_column && p.column <= out.last_column) out.points.push_back(p);
    if (out.points.size() < 8)
      throw std::runtime_error("no grains in the surface band: fewer than 8 surface points inside the span");
    std::sort(out.points.begin(), out.points.end(),
              [](const SurfacePoint& a, const SurfacePoint& b) { return a.x < b.x; });
    return fit_line(out.points, 0, out.points.size());
  };
  LineFit line = fit_line(candidates, 0, candidates.size());
  for (int pass = 0; pass < 3; ++pass) line = keep_span(line);
  out.global = line;
  const std::size_t n = out.points.size();
  out.bottom = fit_line(out.points, 0, n / 4);
  out.mid = fit_line(out.points, n / 4, n - n / 4);
  out.top = fit_line(out.points, n - n / 4, n);

  // Per frame.
  std::vector<std::vector<SurfacePoint>> by_frame(run.frames.size());
  for (const auto& p : out.points) by_frame[static_cast<std::size_t>(p.frame)].push_back(p);
  for (std::size_t frame = 0; frame < by_frame.size(); ++frame) {
    const auto& pts = by_frame[frame];
    if (pts.size() < 8) continue;
    const std::size_t m = pts.size();
    out.angle_frames.push_back(static_cast<int>(frame));
    out.global_angle_per_frame.push_back(fit_line(pts, 0, m).angle_degrees());
    out.bottom_angle_per_frame.push_back(fit_line(pts, 0, m / 4).angle_degrees());
    out.mid_angle_per_frame.push_back(fit_line(pts, m / 4, m - m / 4).angle_degrees());
    out.top_angle_per_frame.push_back(fit_line(pts, m - m / 4, m).angle_degrees());
  }

  // Spatio-temporal fluctuation over the central half of the kept columns.
  std::map<int, std::vector<double>> heights;
  for (const auto& p : out.points) heights[p.column].push_back(p.y);
  const int span = out.last_column - out.first_column + 1;
  const int from = out.first_column + span / 4, to = out.last_column - span / 4;
  std::vector<double> sigmas;
  for (const auto& [column, ys] : heights)
    if (column >= from && column <= to) sigmas.push_back(standard_deviation(ys));
  out.fluctuation_over_d = mean(sigmas) / d;
  return out;
}

}  // namespace drumdem
