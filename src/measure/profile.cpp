#include "measure/profile.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>

#include "measure/statistics.hpp"

namespace drumdem {

VelocityProfile velocity_profile(const RunFrames& run, const SurfaceAnalysis& surface) {
  const double R = *run.drum_radius, d = surface.column_width, w = run.drum_angular_velocity;
  const double a = surface.global.slope, b = surface.global.intercept;
  const double norm = std::sqrt(1 + a * a);
  const double ux = 1 / norm, uy = a / norm;   // up the slope
  const double nx = a / norm, ny = -1 / norm;  // into the pile
  const double mx = -a * b / (1 + a * a), my = b / (1 + a * a);
  VelocityProfile p;
  const double mn = mx * nx + my * ny;
  p.wall_depth = -mn + std::sqrt(mn * mn - (mx * mx + my * my) + R * R);
  const int bins = static_cast<int>(std::floor(p.wall_depth / d + 0.5)) + 1;

  std::vector<std::vector<double>> per_frame(static_cast<std::size_t>(bins));  // per bin: one mean per frame
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0), depth_sum(static_cast<std::size_t>(bins), 0.0),
      lab_sum(static_cast<std::size_t>(bins), 0.0);
  std::vector<int> samples(static_cast<std::size_t>(bins), 0);
  for (const Frame& f : run.frames) {
    std::vector<double> frame_sum(static_cast<std::size_t>(bins), 0.0);
    std::vector<int> frame_count(static_cast<std::size_t>(bins), 0);
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double rx = f.x[i] - mx, ry = f.y[i] - my;
      if (std::abs(rx * ux + ry * uy) >= d / 2) continue;
      const double depth = rx * nx + ry * ny;
      const int bin = static_cast<int>(std::floor(depth / d + 0.5));
      if (bin < 0 || bin >= bins) continue;
      // Rotating frame: remove the drum's solid rotation w x r = w (-y, x); down-slope = -u.
      const double vx = f.vx[i] + w * f.y[i], vy = f.vy[i] - w * f.x[i];
      const double down = -(vx * ux + vy * uy);
      sum[static_cast<std::size_t>(bin)] += down;
      lab_sum[static_cast<std::size_t>(bin)] -= f.vx[i] * ux + f.vy[i] * uy;
      depth_sum[static_cast<std::size_t>(bin)] += depth;
      ++samples[static_cast<std::size_t>(bin)];
      frame_sum[static_cast<std::size_t>(bin)] += down;
      ++frame_count[static_cast<std::size_t>(bin)];
    }
    for (int k = 0; k < bins; ++k)
      if (frame_count[static_cast<std::size_t>(k)] > 0)
        per_frame[static_cast<std::size_t>(k)].push_back(frame_sum[static_cast<std::size_t>(k)] /
                                                         frame_count[static_cast<std::size_t>(k)]);
  }
  for (int k = 0; k < bins; ++k) {
    const auto count = samples[static_cast<std::size_t>(k)];
    if (count == 0) continue;
    p.samples.push_back(count);
    p.depth.push_back(depth_sum[static_cast<std::size_t>(k)] / count);
    p.velocity.push_back(sum[static_cast<std::size_t>(k)] / count);
    p.lab_velocity.push_back(lab_sum[static_cast<std::size_t>(k)] / count);
    p.velocity_uncertainty.push_back(block_standard_error(per_frame[static_cast<std::size_t>(k)]));
  }
  if (p.velocity.empty()) throw std::runtime_error("no grains in the band of the velocity profile");
  p.surface_velocity = p.velocity.front();
  p.surface_velocity_uncertainty = p.velocity_uncertainty.front();

  for (std::size_t k = 1; k < p.lab_velocity.size(); ++k)
    if (p.lab_velocity[k] <= 0 && p.lab_velocity[k - 1] > 0) {
      const double t = p.lab_velocity[k - 1] / (p.lab_velocity[k - 1] - p.lab_velocity[k]);
      p.flowing_layer_depth = p.depth[k - 1] + t * (p.depth[k] - p.depth[k - 1]);
      break;
    }

  // Derivative of the three-bin smoothed profile.
  const std::size_t m = p.velocity.size();
  std::vector<double> smooth(m);
  for (std::size_t k = 0; k < m; ++k)  // the end bins are kept as they are: no one-sided bias
    smooth[k] = (k == 0 || k + 1 == m) ? p.velocity[k] : (p.velocity[k - 1] + p.velocity[k] + p.velocity[k + 1]) / 3.0;
  for (std::size_t k = 0; k + 1 < m; ++k) {
    p.derivative_depth.push_back(0.5 * (p.depth[k] + p.depth[k + 1]));
    p.derivative.push_back((smooth[k + 1] - smooth[k]) / (p.depth[k + 1] - p.depth[k]));
  }
  if (p.flowing_layer_depth && !p.derivative.empty()) {
    std::size_t best = 0;
    for (std::size_t k = 0; k < p.derivative.size() && p.derivative_depth[k] <= *p.flowing_layer_depth; ++k)
      if (std::abs(p.derivative[k]) > std::abs(p.derivative[best])) best = k;
    // Noise in a linear profile must not read as an inflection: the deeper slope must beat
    // the surface one by 10%.
    if (best > 0 && std::abs(p.derivative[best]) > 1.1 * std::abs(p.derivative[0]))
      p.plug_flow_depth = p.derivative_depth[best];
  }
  return p;
}

double isoperimetric_ratio(const SurfaceAnalysis& surface, double R) {
  std::map<int, std::pair<double, double>> columns;  // column -> (sum x, sum y)
  std::map<int, int> counts;
  for (const auto& pt : surface.points) {
    auto& c = columns[pt.column];
    c.first += pt.x;
    c.second += pt.y;
    ++counts[pt.column];
  }
  std::vector<std::pair<double, double>> polygon;
  // Ends: the fitted line meeting the wall.
  const double a = surface.global.slope, b = surface.global.intercept;
  const double qa = 1 + a * a, qb = 2 * a * b, qc = b * b - R * R;
  const double disc = std::sqrt(std::max(0.0, qb * qb - 4 * qa * qc));
  const double x1 = (-qb - disc) / (2 * qa), x2 = (-qb + disc) / (2 * qa);
  polygon.push_back({x1, a * x1 + b});
  for (const auto& [column, s] : columns) polygon.push_back({s.first / counts[column], s.second / counts[column]});
  polygon.push_back({x2, a * x2 + b});
  // The wall's arc from the right end, down through the bottom, back to the left end.
  const double from = std::atan2(a * x2 + b, x2),
               to = std::atan2(a * x1 + b, x1) - 2 * std::numbers::pi * (std::atan2(a * x1 + b, x1) > from ? 1 : 0);
  const int steps = 720;
  for (int k = 1; k < steps; ++k) {
    const double t = from + (to - from) * k / steps;
    polygon.push_back({R * std::cos(t), R * std::sin(t)});
  }
  double area = 0, length = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const auto& p = polygon[k];
    const auto& q = polygon[(k + 1) % polygon.size()];
    area += p.first * q.second - q.first * p.second;
    length += std::hypot(q.first - p.first, q.second - p.second);
  }
  area = std::abs(area) / 2;
  return 4 * std::numbers::pi * area / (length * length);
}

}  // namespace drumdem
