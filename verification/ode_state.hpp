#pragma once
// The grains as the first-order ODE state the SUNDIALS solvers integrate: per grain
// (x, y, vx, vy, omega), and its derivative (vx, vy, ax, ay, alpha) from the force kernel.
#include <cstddef>

#include "core/grains.hpp"

namespace drumdem {

inline constexpr int ode_values_per_grain = 5;

inline void grains_to_state(const Grains& g, double* state) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    double* s = state + ode_values_per_grain * i;
    s[0] = g.x[i];
    s[1] = g.y[i];
    s[2] = g.vx[i];
    s[3] = g.vy[i];
    s[4] = g.omega[i];
  }
}

inline void state_to_grains(const double* state, Grains& g) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double* s = state + ode_values_per_grain * i;
    g.x[i] = s[0];
    g.y[i] = s[1];
    g.vx[i] = s[2];
    g.vy[i] = s[3];
    g.omega[i] = s[4];
  }
}

// d(state)/dt = (v, a): the grains must hold the state the accelerations were computed from.
inline void state_derivative(const Grains& g, const Accelerations& a, double* derivative) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    double* d = derivative + ode_values_per_grain * i;
    d[0] = g.vx[i];
    d[1] = g.vy[i];
    d[2] = a.ax[i];
    d[3] = a.ay[i];
    d[4] = a.alpha[i];
  }
}

}  // namespace drumdem
