#pragma once
// Normal spring (thesis §3.3.2): F = -k_n delta along n while the grains overlap (delta < 0).
// 2D Hertz contact is linear, so k_n is constant. k_n in N/m.
#include "physics/contact_geometry.hpp"

namespace drumdem {

struct NormalSpring {
  double stiffness;  // k_n, N/m

  double normal_force(const ContactGeometry& c) const { return -stiffness * c.gap; }
};

}  // namespace drumdem
