#include "scene/derived.hpp"

#include <algorithm>
#include <cmath>

namespace drumdem {

DerivedValues derive(const Scene& scene, const Grains& grains) {
  double lightest = grains.size() ? *std::min_element(grains.mass.begin(), grains.mass.end()) : scene.reference_mass();
  const auto& c = scene.contact;
  DerivedValues d{};
  d.grain_grain = linear_contact(c.stiffness, c.restitution, lightest / 2.0);
  d.grain_wall = linear_contact(c.stiffness, c.restitution, lightest);
  d.dt = scene.integrator.dt;
  d.steps_per_collision = d.grain_grain.collision_time() / d.dt;
  if (scene.drum) {
    const double w = scene.drum->angular_velocity();
    d.froude = w * w * scene.drum->radius / scene.gravity_for_bond();
  }
  d.bond = scene.cohesion.bond;
  d.cohesion_force = scene.cohesion_force();
  return d;
}

std::vector<ContactMode> contact_modes(const Scene& scene, const Grains& grains) {
  const DerivedValues d = derive(scene, grains);
  std::vector<ContactMode> modes{{"grain-grain normal", d.grain_grain, false}};
  if (scene.drum) modes.push_back({"grain-wall normal", d.grain_wall, false});
  const auto& c = scene.contact;
  if (c.friction_model != FrictionModel::cundall_strack || !(c.friction > 0)) return modes;
  // The lightest grain, its radius and inertia (the thesis's grains all have one mass; with a
  // density the smallest are the lightest).
  std::size_t k = 0;
  for (std::size_t i = 1; i < grains.size(); ++i)
    if (grains.mass[i] < grains.mass[k]) k = i;
  const double m = grains.size() ? grains.mass[k] : scene.reference_mass();
  const double r = grains.size() ? grains.radius[k] : scene.max_radius();
  const double inertia = grains.size() ? grains.inertia[k] : 0.5 * m * r * r;
  const double k_t = c.tangential_stiffness();
  const double pair_mass = 1.0 / (2.0 / m + 2.0 * r * r / inertia);
  const double wall_mass = 1.0 / (1.0 / m + r * r / inertia);
  modes.push_back({"grain-grain tangential", {pair_mass, k_t, c.tangential_damping_ratio * d.grain_grain.eta}, true});
  if (scene.drum)
    modes.push_back({"grain-wall tangential", {wall_mass, k_t, c.tangential_damping_ratio * d.grain_wall.eta}, true});
  if (scene.rolling.enabled()) {
    const double mu_r = scene.rolling.friction;
    auto rolling = [&](double radius, double mode_inertia) {
      const double k_r = 2.25 * c.stiffness * mu_r * mu_r * radius * radius;
      return LinearContact{mode_inertia, k_r, 2.0 * scene.rolling.damping * std::sqrt(mode_inertia * k_r)};
    };
    // R_r^2 / I_r is largest for a small grain against a large one (R_r -> R_i, I_r -> I_i): twice
    // the equal pair's; the bound keeps the limit safe for any radius ratio.
    modes.push_back({"grain-grain rolling", rolling(r, inertia), true});
    if (scene.drum) modes.push_back({"grain-wall rolling", rolling(r, inertia), true});
  }
  return modes;
}

}  // namespace drumdem
