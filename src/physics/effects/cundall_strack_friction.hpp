#pragma once
// Static friction (Cundall & Strack 1979; MODEL.md §3b): each contact carries a tangential
// spring xi (m) along t = (-n_y, n_x), 0 when the contact forms, with d xi/dt = u_t, the slip
// along t. The trial force F* = -k_t xi - eta_t u_t is capped at mu |F_n|; past the cap the
// contact slides at F_t = mu |F_n| sign(F*) and the spring is reset to match it,
// xi = -(F_t + eta_t u_t) / k_t (Luding 2008 eq. 20, LAMMPS linear_history: the dashpot stays
// on while sliding; LIGGGHTS drops it, which is not what is implemented here). A grain under a
// tangential load below mu F_n holds still, which the slip-only law cannot do. In 2D the scalar
// along the turning tangent is already the rotated spring. A new contact's spring starts at the
// slip times the time since its surfaces met (physics/contact_geometry.hpp, HistoryAdvance).
// The spring is fed the slip on the tangent of the instant the scheme's velocities belong to.
#include <cmath>

#include "physics/contact_geometry.hpp"

namespace drumdem {

struct CundallStrackFriction {
  static constexpr const char* name = "cundall-strack (tangential spring, Coulomb cap)";
  static constexpr bool sets_tangential_force = true;
  static constexpr bool needs_frame_rate = true;      // the spring is fed the slip on the velocities' tangent
  static constexpr bool needs_effective_mass = true;  // its dashpot
  struct State {
    double spring = 0;  // xi, m
  };
  static constexpr const char* state_name = "tangential_spring";
  // From the partner's side n and t both turn round and so does the slip of one grain relative
  // to the other: xi along t is the same number.
  static State as_seen_from_partner(State s) { return s; }

  double coefficient;          // mu, dimensionless
  double stiffness;            // k_t, N/m
  double damping_coefficient;  // eta_t / sqrt(m*), so eta_t = (eta_t/eta_n) eta_n per contact

  void add_tangential(const ContactGeometry& c, ContactForce& f, State& s, const HistoryAdvance& h) const {
    const double tx = -c.ny, ty = c.nx;
    const double slip = c.slip_x * tx + c.slip_y * ty;
    // What d xi/dt is at the instant the velocities belong to (HistoryAdvance); the dashpot
    // takes the slip as seen, like the normal dashpot.
    const double feed = h.slip_on_velocity_tangent(c, slip);
    if (s.spring == 0.0)  // formed since the last committed evaluation (HistoryAdvance)
      s.spring = h.since_onset(c) * feed;
    else
      s.spring += h.before * feed;
    const double eta = damping_coefficient * c.root_effective_mass;
    double force = -stiffness * s.spring - eta * slip;
    const double cap = coefficient * std::abs(f.normal);
    if (std::abs(force) > cap) {
      force = std::copysign(cap, force);
      s.spring = -(force + eta * slip) / stiffness;
    }
    s.spring += h.after * feed;
    f.tangential_x = force * tx;
    f.tangential_y = force * ty;
  }

  // Elastic energy the spring holds, J.
  double stored_energy(const State& s) const { return 0.5 * stiffness * s.spring * s.spring; }
};

}  // namespace drumdem
