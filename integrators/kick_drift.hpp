#pragma once
// The two updates every scheme here is made of: a kick (velocities advance by the kernel's
// accelerations over h) and a drift (positions advance by the velocities over h); grain by grain,
// so on any number of threads (physics/parallel.hpp).
#include <cstddef>
#include <type_traits>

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

// A check of a grain at the end of a step that flags none: a step taken without the run's fault
// check (integrators/simulation.cpp), as the stability probes, the reference comparisons, the
// benchmark and the kernel's tests take it (the verification's drive and the two-grain collision
// step through the run's SceneStepper, with the check's bounds at infinity).
struct NoGrainFlagged {
  bool operator()(std::size_t) const { return false; }
};

// How many grains flagged(i) flags, on the threads; no loop at all for a NoGrainFlagged.
template <class Flagged>
std::size_t count_flagged(std::size_t n, Flagged&& flagged) {
  if constexpr (std::is_same_v<std::decay_t<Flagged>, NoGrainFlagged>)
    return 0;
  else
    return count_grains(n, flagged);
}

// for_each_grain(before), kernel.compute, for_each_grain(after), then flagged(i) on every grain:
// the same bits, with the updates and the check run inside the kernel's own passes over the
// grains where it offers that (ForceKernel; see its compute), which spares three parallel loops a
// step. before(i) and after(i) change grain i only; before(i) may read the accelerations of the
// evaluation before; flagged(i) reads grain i only, once after(i) has made its step final.
// Returns how many grains flagged(i) flagged.
template <class Kernel, class Before, class After, class Flagged = NoGrainFlagged>
std::size_t compute_between(Kernel& kernel, Grains& g, const Evaluation& evaluation, Accelerations& acc,
                            Before&& before, After&& after, Flagged&& flagged = {}) {
  if constexpr (requires { kernel.compute(g, evaluation, acc, before, after); }) {
    if constexpr (std::is_same_v<std::decay_t<Flagged>, NoGrainFlagged>) {
      kernel.compute(g, evaluation, acc, before, after);
      return 0;
    } else {
      return kernel.compute(g, evaluation, acc, before, [&](std::size_t i) {
        after(i);
        return flagged(i);
      });
    }
  } else {
    update_grains(g.size(), before);
    kernel.compute(g, evaluation, acc);
    update_grains(g.size(), after);
    return count_flagged(g.size(), flagged);
  }
}

}  // namespace drumdem
