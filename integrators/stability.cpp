#include "integrators/stability.hpp"

#include <sstream>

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
// The tangential (or rolling) mode: a = -w^2 xi - 2 beta v with xi a contact spring, d xi/dt = v,
// advanced as the production kernel advances its springs (before and after the force).
struct SpringOscillatorKernel {
  double w, beta;
  double spring = 0;
  void compute(const Grains& g, const Evaluation& e, Accelerations& a) {
    a.resize(g.size());
    double xi = spring + e.history_before() * g.vx[0];
    a.ax[0] = -w * w * xi - 2.0 * beta * g.vx[0];
    a.ay[0] = 0;
    a.alpha[0] = 0;
    xi += e.history_after() * g.vx[0];
    if (e.committed) spring = xi;
  }
};

template <class Radius>
double bisect_limit(Radius&& radius) {
  double lo = 1e-3, hi = 4.0;
  if (radius(lo) > 1.0 + 1e-12) return 0.0;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (radius(mid) <= 1.0 + 1e-12 ? lo : hi) = mid;
  }
  return lo;
}
}  // namespace

double spring_amplification_radius(const std::string& scheme, double w_dt, double zeta) {
  AnyIntegrator integrator = make_integrator(scheme);
  return std::visit(
      [&](auto& stepper) {
        Eigen::Matrix3d m;
        for (int col = 0; col < 3; ++col) {
          SpringOscillatorKernel kernel{1.0, zeta, col == 0 ? 1.0 : 0.0};
          Grains g;
          g.add(0, 0, col == 1 ? 1.0 : 0.0, 0, 0, 1, 1, 0.5);
          stepper.acc.resize(1);
          stepper.acc.ax[0] = col == 2 ? 1.0 : 0.0;
          stepper.step(g, kernel, 0.0, w_dt);
          m(0, col) = kernel.spring;
          m(1, col) = g.vx[0];
          m(2, col) = stepper.acc.ax[0];
        }
        return m.eigenvalues().cwiseAbs().maxCoeff();
      },
      integrator);
}

double spring_stability_limit(const std::string& scheme, double zeta) {
  return bisect_limit([&](double w_dt) { return spring_amplification_radius(scheme, w_dt, zeta); });
}

std::vector<ModeLimit> mode_limits(const std::string& scheme, const std::vector<ContactMode>& modes) {
  std::vector<ModeLimit> out;
  for (const ContactMode& m : modes) {
    const double w = m.contact.natural_frequency();
    ModeLimit l{m, m.contact.beta() / w, 0, 0};
    l.w_dt_limit =
        m.spring_is_history ? spring_stability_limit(scheme, l.zeta) : linear_stability_limit(scheme, l.zeta);
    l.stable_dt = l.w_dt_limit / w;
    out.push_back(l);
  }
  return out;
}

// The contact springs of static friction and rolling resistance add modes of their own; a dt
// beyond a scheme's limit on one of them would blow up the first lasting contact.
void refuse_unstable_contact_springs(const Scene& scene, const Grains& grains) {
  for (const ModeLimit& l : mode_limits(scene.integrator.scheme, contact_modes(scene, grains))) {
    if (!l.mode.spring_is_history || l.stable_dt <= 0 || scene.integrator.dt <= l.stable_dt) continue;
    std::ostringstream s;
    s.precision(4);
    const double w = l.mode.contact.natural_frequency();
    const bool rolling = l.mode.name.find("rolling") != std::string::npos;
    s << "integrator.dt = " << scene.integrator.dt << " s is beyond the stability limit of " << scene.integrator.scheme
      << " on the " << l.mode.name << " mode (stiffness " << l.mode.contact.stiffness << (rolling ? " N m/rad" : " N/m")
      << ", w = " << w << " rad/s, damping ratio " << l.zeta << "): w dt = " << w * scene.integrator.dt << " > "
      << l.w_dt_limit << "; allowed: integrator.dt <= " << l.stable_dt << " s (try " << l.stable_dt / 2 << " s), "
      << (rolling ? "a smaller rolling.friction"
                  : "a smaller contact.tangential_stiffness or tangential_stiffness_ratio")
      << ", or pass --allow-coarse-dt to run anyway";
    throw SceneError(s.str());
  }
}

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
  return bisect_limit([&](double w0_dt) { return amplification_radius(scheme, w0_dt, zeta); });
}

}  // namespace drumdem
