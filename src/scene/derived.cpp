#include "scene/derived.hpp"

#include <algorithm>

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

}  // namespace drumdem
