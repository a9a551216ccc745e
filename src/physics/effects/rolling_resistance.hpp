#pragma once
// Rolling resistance, the elastic-plastic spring-dashpot model (Ai, Chen, Rotter & Ooi 2011,
// type C "EPSD"; MODEL.md §3b): a couple M_r = M_k + M_d on grain i (-M_r on a partner grain,
// the wall takes it without turning), no force. The spring moment follows the relative rotation
// rate w_r, dM_k/dt = -k_r w_r with k_r = 2.25 k_n mu_r^2 R_r^2, and is capped at
// mu_r R_r |F_n| (fully mobilised: held at the cap); the dashpot M_d = -eta_r w_r,
// eta_r = 2 zeta_r sqrt(I_r k_r), is off while the spring is fully mobilised. I_r is the inertia
// of the relative rotation, 1/(1/I_i + 1/I_j) (wall: I_i), so zeta_r is that mode's damping
// ratio. A disk on a slope then stays at rest while tan(theta) <= mu_r.
#include <cmath>

#include "physics/contact_geometry.hpp"

namespace drumdem {

// mu_r = 0: no couple, no state.
struct NoRollingResistance {
  static constexpr const char* name = "none";
  void add_couple(const ContactGeometry&, ContactForce&) const {}
};

struct EpsdRollingResistance {
  static constexpr const char* name = "rolling resistance (EPSD spring-dashpot, Ai et al. 2011)";
  static constexpr bool sets_couple = true;
  static constexpr bool needs_rolling_kinematics = true;
  struct State {
    double moment = 0;  // M_k, N m
  };
  static constexpr const char* state_name = "rolling_moment";
  // The moment is the one on the first grain, driven by omega_first - omega_second: from the
  // partner's side it changes sign.
  static State as_seen_from_partner(State s) { return {-s.moment}; }

  double coefficient;      // mu_r, dimensionless
  double stiffness_scale;  // 2.25 k_n mu_r^2, N/m: k_r = stiffness_scale R_r^2 (N m/rad)
  double damping_ratio;    // zeta_r

  double stiffness(const ContactGeometry& c) const { return stiffness_scale * c.rolling_radius * c.rolling_radius; }

  void add_couple(const ContactGeometry& c, ContactForce& f, State& s, const HistoryAdvance& h) const {
    const double k = stiffness(c);
    if (s.moment == 0.0)  // formed since the last committed evaluation (HistoryAdvance)
      s.moment = -h.since_onset(c) * k * c.rolling_rate;
    else
      s.moment -= h.before * k * c.rolling_rate;
    const double cap = coefficient * c.rolling_radius * std::abs(f.normal);
    double damping = -2.0 * damping_ratio * std::sqrt(c.rolling_inertia * k) * c.rolling_rate;
    if (std::abs(s.moment) >= cap) {
      s.moment = std::copysign(cap, s.moment);
      damping = 0.0;
    }
    f.couple += s.moment + damping;
    s.moment -= h.after * k * c.rolling_rate;
  }

  // Elastic energy the spring holds, J (k_r from the contact's geometry).
  double stored_energy(const ContactGeometry& c, const State& s) const {
    const double k = stiffness(c);
    return k > 0 ? 0.5 * s.moment * s.moment / k : 0.0;
  }
};

}  // namespace drumdem
