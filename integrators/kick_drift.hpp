#pragma once
// The two updates every scheme here is made of: a kick (velocities advance by the kernel's
// accelerations over h) and a drift (positions advance by the velocities over h); grain by grain,
// so on any number of threads (physics/parallel.hpp).
#include "core/grains.hpp"
#include "physics/parallel.hpp"

namespace drumdem {

inline void kick(Grains& g, const Accelerations& a, double h) {
  for_each_grain(g.size(), [&](std::size_t i) {
    g.vx[i] += a.ax[i] * h;
    g.vy[i] += a.ay[i] * h;
    g.omega[i] += a.alpha[i] * h;
  });
}

inline void drift(Grains& g, double h) {
  for_each_grain(g.size(), [&](std::size_t i) {
    g.x[i] += g.vx[i] * h;
    g.y[i] += g.vy[i] * h;
  });
}

}  // namespace drumdem
