#include "scene/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "physics/cell_grid.hpp"

namespace drumdem {

namespace {

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

struct Site {
  double x, y;
};

std::vector<Site> lattice_sites(const FillSpec& fill, const DrumSpec& drum, std::size_t wanted) {
  const double r_max = fill.radius * (1.0 + fill.spread);
  const double spacing = 2.0 * r_max * (1.0 + 1e-6);
  const double row_height = spacing * std::sqrt(3.0) / 2.0;
  // A grain of radius r jittered by at most spacing/2 - r stays inside if its site does.
  const double inner = drum.radius - spacing / 2.0;
  std::vector<Site> sites;
  if (inner <= 0) return sites;
  for (int row = 0;; ++row) {
    const double y = -inner + row * row_height;
    if (y > inner) break;
    const double half_width = std::sqrt(std::max(0.0, inner * inner - y * y));
    const double offset = (row % 2) ? spacing / 2.0 : 0.0;
    const int reach = static_cast<int>(half_width / spacing) + 1;
    std::vector<Site> row_sites;
    for (int k = -reach; k <= reach; ++k) {
      const double x = offset + k * spacing;
      if (x * x + y * y <= inner * inner) row_sites.push_back({x, y});
    }
    // The last, partly used row is filled from the centre out so the pile starts level.
    std::sort(row_sites.begin(), row_sites.end(), [](const Site& a, const Site& b) {
      return std::abs(a.x) != std::abs(b.x) ? std::abs(a.x) < std::abs(b.x) : a.x < b.x;
    });
    sites.insert(sites.end(), row_sites.begin(), row_sites.end());
    if (sites.size() >= wanted) break;
  }
  return sites;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void validate_explicit(const Scene& scene, const Grains& g, double max_fraction) {
  if (scene.drum) {
    const double R = scene.drum->radius;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double d = std::hypot(g.x[i], g.y[i]);
      if (d >= R)
        throw SceneError("grains[" + std::to_string(i) + "] at (" + num(g.x[i]) + ", " + num(g.y[i]) +
                         ") is outside the drum: |r| = " + num(d) + " m, drum.radius = " + num(R) + " m");
      const double gap = R - d - g.radius[i];
      if (gap < -max_fraction * g.radius[i])
        throw SceneError("grains[" + std::to_string(i) + "] overlaps the drum wall by " +
                         num(-gap / g.radius[i] * 100) + "% of its radius; allowed: at most " +
                         num(max_fraction * 100) + "%");
    }
  }
  CellGrid grid;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  if (g.size()) {
    x0 = *std::min_element(g.x.begin(), g.x.end());
    x1 = *std::max_element(g.x.begin(), g.x.end());
    y0 = *std::min_element(g.y.begin(), g.y.end());
    y1 = *std::max_element(g.y.begin(), g.y.end());
  }
  grid.build(g.x.data(), g.y.data(), g.size(), 2.0 * scene.max_radius(), {x0, y0, x1, y1});
  grid.for_each_candidate_pair([&](int i, int j) {
    const double d = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]);
    const double gap = d - g.radius[i] - g.radius[j];
    const double smaller = std::min(g.radius[i], g.radius[j]);
    if (gap < -max_fraction * smaller) {
      const int a = std::min(i, j), b = std::max(i, j);
      throw SceneError("grains[" + std::to_string(a) + "] and grains[" + std::to_string(b) + "] overlap by " +
                       num(-gap / smaller * 100) + "% of the smaller radius; allowed: at most " +
                       num(max_fraction * 100) + "%");
    }
  });
}

}  // namespace

std::size_t fill_capacity(const FillSpec& fill, const DrumSpec& drum) {
  return lattice_sites(fill, drum, std::numeric_limits<std::size_t>::max()).size();
}

Grains fill_drum(const FillSpec& fill, const DrumSpec& drum, std::uint64_t seed) {
  const auto wanted = static_cast<std::size_t>(fill.count);
  const auto sites = lattice_sites(fill, drum, wanted);
  if (sites.size() < wanted)
    throw SceneError("fill.count = " + std::to_string(fill.count) +
                     ": the grains do not fit in the drum (drum.radius = " + num(drum.radius) +
                     " m, fill.radius = " + num(fill.radius) + " m, spread " + num(fill.spread) +
                     "); allowed: at most " + std::to_string(fill_capacity(fill, drum)) + " grains of this size");
  std::mt19937_64 rng(seed);
  const double r_max = fill.radius * (1.0 + fill.spread);
  const double spacing = 2.0 * r_max * (1.0 + 1e-6);
  Grains g;
  for (std::size_t k = 0; k < wanted; ++k) {
    const double r = fill.radius * (1.0 + fill.spread * (2.0 * uniform01(rng) - 1.0));
    const double m = fill.mass > 0 ? fill.mass : fill.density * std::numbers::pi * r * r;
    // |jitter| <= 0.99 (spacing/2 - r): neighbours and the wall stay clear.
    const double slack = 0.7 * (spacing / 2.0 - r);
    const double jx = slack * (2.0 * uniform01(rng) - 1.0);
    const double jy = slack * (2.0 * uniform01(rng) - 1.0);
    g.add(sites[k].x + jx, sites[k].y + jy, 0.0, 0.0, 0.0, r, m, fill.inertia_factor);
  }
  return g;
}

Grains initial_grains(const Scene& scene, double max_overlap_fraction) {
  if (scene.fill) return fill_drum(*scene.fill, *scene.drum, scene.run.seed);
  Grains g;
  for (const auto& e : scene.grains) g.add(e.x, e.y, e.vx, e.vy, e.omega, e.radius, e.mass, e.inertia_factor);
  validate_explicit(scene, g, max_overlap_fraction);
  return g;
}

}  // namespace drumdem
