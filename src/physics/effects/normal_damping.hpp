#pragma once
// Normal damping (thesis §3.3.2): the linear dashpot F = -eta d(delta)/dt along n, with
//   eta = -2 ln(eps) sqrt(m* k_n / (ln^2 eps + pi^2)),
// evaluated per contact with that contact's effective mass m*, so that an isolated linear
// contact lasting until delta returns to 0 restitutes exactly eps (MODEL.md §5).
// Each damping type takes the spring force so that the clipped variant can cap the sum.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "physics/contact_geometry.hpp"

namespace drumdem {

// eps = 1: no dashpot at all (the type carries no data and its force folds to 0).
struct NoDamping {
  static constexpr const char* name = "none";
  double normal_force(const ContactGeometry&, double) const { return 0.0; }
};

// eta / sqrt(m*), in sqrt(N kg / m) / kg ... i.e. eta = coefficient * sqrt(m*).
inline double dashpot_coefficient(double restitution, double stiffness) {
  const double l = std::log(restitution);
  return -2.0 * l * std::sqrt(stiffness / (l * l + std::numbers::pi * std::numbers::pi));
}

struct LinearDashpot {
  static constexpr const char* name = "linear dashpot";
  static constexpr bool needs_effective_mass = true;
  double coefficient;  // eta / sqrt(m*), from dashpot_coefficient()

  double eta(double effective_mass) const { return coefficient * std::sqrt(effective_mass); }
  double normal_force(const ContactGeometry& c, double) const {
    return -coefficient * c.root_effective_mass * c.normal_velocity;
  }
};

// Option (off by default, not the thesis's): the total normal force spring + dashpot is
// never attractive. Grains then separate before delta returns to 0 and the restitution is
// larger than eps (Schwager & Poeschel 2007); `drumdem verify` measures by how much.
struct ClippedLinearDashpot {
  static constexpr const char* name = "linear dashpot, attraction clipped";
  static constexpr bool needs_effective_mass = true;
  LinearDashpot dashpot;

  double normal_force(const ContactGeometry& c, double spring_force) const {
    return std::max(dashpot.normal_force(c, spring_force), -spring_force);
  }
};

}  // namespace drumdem
