#pragma once
// Values derived from a scene and its grains that a user needs to judge a run: the dashpot
// coefficients, collision times and how many steps resolve a collision.
#include "core/grains.hpp"
#include "physics/linear_contact.hpp"
#include "scene/scene.hpp"

namespace drumdem {

struct DerivedValues {
  // For the lightest grains, whose collisions are the shortest.
  LinearContact grain_grain;
  LinearContact grain_wall;
  double dt;                   // s
  double steps_per_collision;  // shortest collision time / dt
  double froude;               // omega_d^2 R / g (0 without a drum)
  double bond;
  double cohesion_force;  // F_c, N
};

DerivedValues derive(const Scene& scene, const Grains& grains);

}  // namespace drumdem
