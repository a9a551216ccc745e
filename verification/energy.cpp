// The state diagnostics of energy.hpp: mechanical energy, largest overlap, coordination.
#include "verification/energy.hpp"

#include <algorithm>
#include <cmath>

namespace drumdem {

double mechanical_energy(const Grains& g, const Scene& scene) {
  const double k = scene.contact.stiffness;
  const double fc = scene.cohesion_force(), p = scene.cohesion.range;
  double e = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    e += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) + 0.5 * g.inertia[i] * g.omega[i] * g.omega[i] +
         g.mass[i] * scene.gravity * g.y[i];
    if (scene.drum) {
      const double gap = scene.drum->radius - std::hypot(g.x[i], g.y[i]) - g.radius[i];
      if (gap < 0) e += 0.5 * k * gap * gap;
    }
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double gap = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) - g.radius[i] - g.radius[j];
      if (gap < 0) {
        // A touching pair sits at the bottom of the cohesive well, U(0) = -2/3 F_c p, plus its
        // spring; leaving that out made every new contact look like 2/3 F_c p of energy gained.
        e += 0.5 * k * gap * gap + (scene.cohesion.enabled() ? -2.0 / 3.0 * fc * p : 0.0);
      } else if (scene.cohesion.enabled() && gap < p) {
        const double u = 2 * gap / p - 1;
        e += 0.5 * fc * p * (-2.0 / 3.0 - (u * u * u / 3.0 - u));
      }
    }
  }
  return e;
}

double max_overlap_fraction(const Grains& g, const Scene& scene) {
  double worst = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (scene.drum) {
      const double gap = scene.drum->radius - std::hypot(g.x[i], g.y[i]) - g.radius[i];
      worst = std::max(worst, -gap / g.radius[i]);
    }
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double gap = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) - g.radius[i] - g.radius[j];
      if (gap < 0) worst = std::max(worst, -gap / std::min(g.radius[i], g.radius[j]));
    }
  }
  return worst;
}

double coordination(const Grains& g) {
  int contacts = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      contacts += std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) < g.radius[i] + g.radius[j];
  return 2.0 * contacts / static_cast<double>(g.size());
}

}  // namespace drumdem
