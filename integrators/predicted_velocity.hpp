#pragma once
// Shared by the "-predicted" leapfrog variants: the force kernel reads the grains' velocities,
// so a scheme that wants the velocity-dependent forces to see a better velocity estimate swaps
// the estimate in (O(1) vector swaps), evaluates, and swaps the true velocities back.
#include "core/grains.hpp"
#include "physics/parallel.hpp"

namespace drumdem {

class PredictedVelocity {
 public:
  // estimate = v + a * lead, for every grain (linear and angular).
  void predict(const Grains& g, const Accelerations& a, double lead) {
    const std::size_t n = g.size();
    vx_.resize(n);
    vy_.resize(n);
    omega_.resize(n);
    for_each_grain(n, [&](std::size_t i) {
      vx_[i] = g.vx[i] + a.ax[i] * lead;
      vy_[i] = g.vy[i] + a.ay[i] * lead;
      omega_[i] = g.omega[i] + a.alpha[i] * lead;
    });
  }
  // Exchanges the estimate and the grains' velocities; call twice to restore.
  void swap_into(Grains& g) {
    g.vx.swap(vx_);
    g.vy.swap(vy_);
    g.omega.swap(omega_);
  }

 private:
  std::vector<double> vx_, vy_, omega_;
};

}  // namespace drumdem
