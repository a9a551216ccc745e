#pragma once
// Closed forms of the isolated linear spring-dashpot contact (MODEL.md §5): with
// beta = eta / (2 m*), omega0 = sqrt(k/m*), omega = sqrt(omega0^2 - beta^2),
//   delta(t) = -(v/omega) e^{-beta t} sin(omega t),  t_c = pi/omega,  e = exp(-pi beta/omega).
// Used for the derived values of every run and as the verification reference.
#include <cmath>
#include <numbers>

#include "physics/effects/normal_damping.hpp"

namespace drumdem {

struct LinearContact {
  double effective_mass;  // m*, kg
  double stiffness;       // k_n, N/m
  double eta;             // dashpot coefficient, kg/s
  double beta() const { return eta / (2.0 * effective_mass); }
  double natural_frequency() const { return std::sqrt(stiffness / effective_mass); }
  double damped_frequency() const {
    const double w0 = natural_frequency(), b = beta();
    return std::sqrt(w0 * w0 - b * b);
  }
  double collision_time() const { return std::numbers::pi / damped_frequency(); }
  double restitution() const { return std::exp(-std::numbers::pi * beta() / damped_frequency()); }
  // Gap delta(t) (negative = overlap) for approach speed v, contact starting at t = 0.
  double gap(double t, double approach_speed) const {
    const double w = damped_frequency();
    return -(approach_speed / w) * std::exp(-beta() * t) * std::sin(w * t);
  }
  double time_of_peak_overlap() const { return std::atan(damped_frequency() / beta()) / damped_frequency(); }
  // Gap rate d(delta)/dt for the same contact.
  double gap_rate(double t, double approach_speed) const {
    const double w = damped_frequency(), b = beta();
    return -(approach_speed / w) * std::exp(-b * t) * (w * std::cos(w * t) - b * std::sin(w * t));
  }
  // With the attractive force clipped (total normal force >= 0), the grains separate when
  // k delta + eta d(delta)/dt = 0, at t* = [pi - atan2(2 beta omega, omega^2 - beta^2)] / omega
  // (Schwager & Poeschel 2007), leaving with the speed they have then.
  double clipped_separation_time() const {
    const double w = damped_frequency(), b = beta();
    return (std::numbers::pi - std::atan2(2.0 * b * w, w * w - b * b)) / w;
  }
  double clipped_restitution() const { return std::abs(gap_rate(clipped_separation_time(), 1.0)); }
};

inline LinearContact linear_contact(double stiffness, double restitution, double effective_mass) {
  const double eta = restitution < 1.0 ? dashpot_coefficient(restitution, stiffness) * std::sqrt(effective_mass) : 0.0;
  return {effective_mass, stiffness, eta};
}

}  // namespace drumdem
