#pragma once
// Values derived from a scene and its grains that a user needs to judge a run: the dashpot
// coefficients, collision times and how many steps resolve a collision.
#include <string>
#include <vector>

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

// One linear mode of a contact of the lightest grains, for the stability limits: the normal
// spring-dashpot, and with static friction the tangential spring (mass m_t*, 1/m_t* = 1/m_i +
// 1/m_j + R_i^2/I_i + R_j^2/I_j, wall 1/m_i + R_i^2/I_i; k_t; eta_t) and the rolling spring
// (inertia I_r = 1/(1/I_i + 1/I_j), wall I_i; k_r = 2.25 k_n mu_r^2 R_r^2; eta_r).
struct ContactMode {
  std::string name;        // "grain-grain normal", "grain-wall tangential", ...
  LinearContact contact;   // its mass (or inertia), stiffness and dashpot
  bool spring_is_history;  // true: the spring is contact history (tangential, rolling)
};
std::vector<ContactMode> contact_modes(const Scene& scene, const Grains& grains);

}  // namespace drumdem
