#pragma once
// Tangential friction, the thesis's model (§3.3.2): F_t = -mu |F_n| t with t = u/|u| the
// direction of the tangential slip velocity u at the contact point. It acts at the contact
// point, so it also exerts a torque. It is slip-only: with u = 0 there is no force, hence no
// static friction (the thesis's conclusion names this the model's main weakness).
#include <cmath>

#include "physics/contact_geometry.hpp"

namespace drumdem {

// mu = 0: no tangential force, no torque.
struct Frictionless {
  static constexpr const char* name = "none";
  void add_tangential(const ContactGeometry&, ContactForce&) const {}
};

struct CoulombSlipFriction {
  static constexpr const char* name = "coulomb (slip-only, thesis)";
  static constexpr bool sets_tangential_force = true;
  double coefficient;  // mu, dimensionless

  void add_tangential(const ContactGeometry& c, ContactForce& f) const {
    const double slip2 = c.slip_x * c.slip_x + c.slip_y * c.slip_y;
    if (slip2 > 0.0) {
      const double scale = -coefficient * std::abs(f.normal) / std::sqrt(slip2);
      f.tangential_x = scale * c.slip_x;
      f.tangential_y = scale * c.slip_y;
    }
  }
};

}  // namespace drumdem
