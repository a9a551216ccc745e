#pragma once
// Linear stability of each scheme as implemented: the integrator's own step() is applied to the
// damped oscillator a = -w0^2 x - 2 beta v, and the spectral radius of the resulting
// amplification matrix (x, v and the carried acceleration) decides stability. `drumdem verify`
// checks these limits against bisection on a real persistent contact through the force kernel;
// the run loop quotes them when it suggests a smaller dt after a fault.
#include <string>
#include <vector>

#include "scene/derived.hpp"

namespace drumdem {

// Spectral radius of one step of `scheme` at w0*dt with damping ratio zeta = beta / w0.
double amplification_radius(const std::string& scheme, double w0_dt, double zeta);

// Largest w0*dt with spectral radius <= 1, by bisection on [1e-3, 4]; 0 when the scheme is
// unstable at every w0*dt >= 1e-3 (Euler and the thesis's trapezoid without damping).
double linear_stability_limit(const std::string& scheme, double zeta);

// The same for a contact spring kept as contact history (the tangential spring of static
// friction, the rolling spring): the oscillator's "position" is then the spring itself, which
// the kernel advances by the slip as the scheme's history_lead says, not by the scheme's drift.
// The amplification matrix acts on (spring, velocity, carried acceleration).
double spring_amplification_radius(const std::string& scheme, double w_dt, double zeta);
double spring_stability_limit(const std::string& scheme, double zeta);

// Each contact mode's limit for `scheme`: w dt <= limit at its damping ratio, i.e. dt <=
// stable_dt (0 where the scheme is unstable at every dt on that mode).
struct ModeLimit {
  ContactMode mode;
  double zeta = 0;        // the mode's damping ratio beta / w
  double w_dt_limit = 0;  // largest stable w dt
  double stable_dt = 0;   // s
};
std::vector<ModeLimit> mode_limits(const std::string& scheme, const std::vector<ContactMode>& modes);

// Throws SceneError naming integrator.dt, the mode, its limit and a dt to use when the scene's
// scheme is unstable at its dt on a tangential or rolling spring (drumdem run refuses such a
// scene before writing anything, unless --allow-coarse-dt).
void refuse_unstable_contact_springs(const Scene& scene, const Grains& grains);

}  // namespace drumdem
