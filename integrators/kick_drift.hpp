#pragma once
// The two updates every scheme here is made of: a kick (velocities advance by the kernel's
// accelerations over h) and a drift (positions advance by the velocities over h); grain by grain,
// so on any number of threads (physics/parallel.hpp).
#include <cstddef>

#include "core/grains.hpp"
#include "physics/evaluation.hpp"
#include "physics/parallel.hpp"

namespace drumdem {

[[gnu::always_inline]] inline void kick_grain(Grains& g, const Accelerations& a, std::size_t i, double h) {
  g.vx[i] += a.ax[i] * h;
  g.vy[i] += a.ay[i] * h;
  g.omega[i] += a.alpha[i] * h;
}

[[gnu::always_inline]] inline void drift_grain(Grains& g, std::size_t i, double h) {
  g.x[i] += g.vx[i] * h;
  g.y[i] += g.vy[i] * h;
}

inline void kick(Grains& g, const Accelerations& a, double h) {
  for_each_grain(g.size(), [&](std::size_t i) { kick_grain(g, a, i, h); });
}

inline void drift(Grains& g, double h) {
  for_each_grain(g.size(), [&](std::size_t i) { drift_grain(g, i, h); });
}

// for_each_grain(before), kernel.compute, for_each_grain(after): the same bits, with the two
// updates run inside the kernel's own passes over the grains where it offers that (ForceKernel;
// see its compute), which spares two parallel loops a step. before(i) and after(i) change grain
// i only; before(i) may read the accelerations of the evaluation before.
template <class Kernel, class Before, class After>
void compute_between(Kernel& kernel, Grains& g, const Evaluation& evaluation, Accelerations& acc, Before&& before,
                     After&& after) {
  if constexpr (requires { kernel.compute(g, evaluation, acc, before, after); }) {
    kernel.compute(g, evaluation, acc, before, after);
  } else {
    for_each_grain(g.size(), before);
    kernel.compute(g, evaluation, acc);
    for_each_grain(g.size(), after);
  }
}

// A before or after that does nothing.
inline void no_update(std::size_t) {}

}  // namespace drumdem
