#include "measure/profile.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include <gsl/gsl_multifit.h>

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

namespace {

struct Point {
  double x, y;
};

// Least-squares polynomial of degree min(2, points - 1) in t = x - origin (GSL); coefficients
// of 1, t, t^2, the missing ones zero.
std::array<double, 3> fit_parabola(const std::vector<Point>& points, double origin) {
  const std::size_t n = points.size(), terms = std::min<std::size_t>(3, n);
  std::array<double, 3> coefficients{0, 0, 0};
  gsl_matrix* design = gsl_matrix_alloc(n, terms);
  gsl_vector* y = gsl_vector_alloc(n);
  gsl_vector* c = gsl_vector_alloc(terms);
  gsl_matrix* covariance = gsl_matrix_alloc(terms, terms);
  gsl_multifit_linear_workspace* work = gsl_multifit_linear_alloc(n, terms);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = points[k].x - origin;
    for (std::size_t j = 0; j < terms; ++j) gsl_matrix_set(design, k, j, std::pow(t, static_cast<double>(j)));
    gsl_vector_set(y, k, points[k].y);
  }
  double chi_squared = 0;
  gsl_multifit_linear(design, y, c, covariance, &chi_squared, work);
  for (std::size_t j = 0; j < terms; ++j) coefficients[j] = gsl_vector_get(c, j);
  gsl_multifit_linear_free(work);
  gsl_matrix_free(covariance);
  gsl_vector_free(c);
  gsl_vector_free(y);
  gsl_matrix_free(design);
  return coefficients;
}

// Where the surface, continued from its end column `from` outwards (direction -1 or +1 in x)
// with the shape of the parabola fitted to that end, meets the wall. The continuation starts
// inside the drum and is outside at x = +-R, so bisection always brackets the crossing.
Point surface_meets_wall(const std::vector<Point>& end_columns, int direction, double R) {
  const Point from = end_columns.front();
  const auto p = fit_parabola(end_columns, from.x);
  auto at = [&](double t) { return Point{from.x + t, from.y + p[1] * t + p[2] * t * t}; };
  auto outside = [&](double t) {
    const Point q = at(t);
    return q.x * q.x + q.y * q.y >= R * R;
  };
  double inside_t = 0, outside_t = direction * R - from.x;
  for (int k = 0; k < 200 && std::abs(outside_t - inside_t) > 1e-15 * R; ++k) {
    const double t = 0.5 * (inside_t + outside_t);
    (outside(t) ? outside_t : inside_t) = t;
  }
  const Point q = at(outside_t);
  const double scale = R / std::hypot(q.x, q.y);  // on the circle to round-off
  return {q.x * scale, q.y * scale};
}

}  // namespace

double isoperimetric_ratio(const SurfaceAnalysis& surface, double R) {
  std::map<int, std::pair<double, double>> columns;  // column -> (sum x, sum y)
  std::map<int, int> counts;
  std::set<int> frames;
  for (const auto& pt : surface.points) {
    auto& c = columns[pt.column];
    c.first += pt.x;
    c.second += pt.y;
    ++counts[pt.column];
    frames.insert(pt.frame);
  }
  // The pile ends where it is in at least half of the frames. A kept column beyond the pile's
  // foot is empty in most frames; its mean height is then that of what sat there now and then
  // (a cohesive clump carried by the wall), and the end's parabola, fitted through such a hump,
  // can meet the wall centimetres above the surface (a Bo 20 run measured 0.53 for 0.88).
  auto sparse = [&](const auto& column) { return 2 * counts[column.first] < static_cast<int>(frames.size()); };
  auto first = columns.begin();
  auto last = columns.end();
  while (first != last && sparse(*first)) ++first;
  while (last != first && sparse(*std::prev(last))) --last;
  std::vector<Point> heights;  // mean surface point of each kept column, by x
  for (auto c = first; c != last; ++c)
    heights.push_back({c->second.first / counts[c->first], c->second.second / counts[c->first]});
  if (heights.empty()) throw std::runtime_error("no surface points: no isoperimetric ratio");
  // Each end is closed where the pile's own surface meets the wall, not where the global line
  // does: on a curved surface the two are centimetres apart. The surface stops a diameter or
  // more short of the wall (the kept span), so the end quarter's parabola carries it there; a
  // line through the same columns misses the end's curvature (on the test piles of
  // tests/test_measure.cpp it errs by -0.009 convex and +0.008 S-shaped, the parabola by -0.003,
  // mostly the grain centres' depth below the surface, and -0.0006).
  const std::size_t end_size = std::min(heights.size(), std::max<std::size_t>(3, heights.size() / 4));
  const std::vector<Point> left(heights.begin(), heights.begin() + static_cast<long>(end_size));
  const std::vector<Point> right(heights.rbegin(), heights.rbegin() + static_cast<long>(end_size));
  std::vector<Point> polygon;
  const Point start = surface_meets_wall(left, -1, R), end = surface_meets_wall(right, +1, R);
  polygon.push_back(start);
  polygon.insert(polygon.end(), heights.begin(), heights.end());
  polygon.push_back(end);
  // The wall's arc from the right end, down through the bottom, back to the left end.
  const double from = std::atan2(end.y, end.x),
               to = std::atan2(start.y, start.x) - 2 * std::numbers::pi * (std::atan2(start.y, start.x) > from ? 1 : 0);
  const int steps = 720;
  for (int k = 1; k < steps; ++k) {
    const double t = from + (to - from) * k / steps;
    polygon.push_back({R * std::cos(t), R * std::sin(t)});
  }
  double area = 0, length = 0;
  for (std::size_t k = 0; k < polygon.size(); ++k) {
    const Point& p = polygon[k];
    const Point& q = polygon[(k + 1) % polygon.size()];
    area += p.x * q.y - q.x * p.y;
    length += std::hypot(q.x - p.x, q.y - p.y);
  }
  area = std::abs(area) / 2;
  return 4 * std::numbers::pi * area / (length * length);
}

}  // namespace drumdem
