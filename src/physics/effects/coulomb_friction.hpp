#pragma once
// Tangential friction, the thesis's model (§3.3.2): F_t = -mu |F_n| u/|u|, against the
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

  // In 2D the slip lies along the tangent t = (-n_y, n_x): u = u_t t, so u/|u| = sign(u_t) t.
  // Taking the sign spares the square root and the division of |u|, the end of each contact's
  // longest chain of dependent operations (a median 1.16x on one core for the thesis drum), and
  // keeps the force along t where |u| is as small as the velocities' roundoff and u/|u| points
  // anywhere, the normal included.
  void add_tangential(const ContactGeometry& c, ContactForce& f) const {
    const double slip = c.slip_y * c.nx - c.slip_x * c.ny;  // u . t
    if (slip != 0.0) {
      const double against_slip = std::copysign(coefficient * std::abs(f.normal), slip);  // F_t = -against_slip t
      f.tangential_x = against_slip * c.ny;
      f.tangential_y = -against_slip * c.nx;
    }
  }
};

}  // namespace drumdem
