#include "integrators/stability.hpp"

#include <Eigen/Eigenvalues>

#include "integrators/integrators.hpp"
#include "physics/evaluation.hpp"

namespace drumdem {

namespace {
// The stand-in "force kernel" of the linear test problem.
struct OscillatorKernel {
  double w0, beta;
  void compute(const Grains& g, const Evaluation&, Accelerations& a) const {
    a.resize(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      a.ax[i] = -w0 * w0 * g.x[i] - 2.0 * beta * g.vx[i];
      a.ay[i] = 0;
      a.alpha[i] = 0;
    }
  }
};
}  // namespace

double amplification_radius(const std::string& scheme, double w0_dt, double zeta) {
  AnyIntegrator integrator = make_integrator(scheme);
  return std::visit(
      [&](auto& stepper) {
        OscillatorKernel kernel{1.0, zeta};
        Eigen::Matrix3d m;
        for (int col = 0; col < 3; ++col) {
          Grains g;
          g.add(col == 0 ? 1.0 : 0.0, 0, col == 1 ? 1.0 : 0.0, 0, 0, 1, 1, 0.5);
          stepper.acc.resize(1);
          stepper.acc.ax[0] = col == 2 ? 1.0 : 0.0;
          stepper.step(g, kernel, 0.0, w0_dt);
          m(0, col) = g.x[0];
          m(1, col) = g.vx[0];
          m(2, col) = stepper.acc.ax[0];
        }
        return m.eigenvalues().cwiseAbs().maxCoeff();
      },
      integrator);
}

double linear_stability_limit(const std::string& scheme, double zeta) {
  double lo = 1e-3, hi = 4.0;
  if (amplification_radius(scheme, lo, zeta) > 1.0 + 1e-12) return 0.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (amplification_radius(scheme, mid, zeta) <= 1.0 + 1e-12 ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace drumdem
