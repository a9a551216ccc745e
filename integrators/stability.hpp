#pragma once
// Linear stability of each scheme as implemented: the integrator's own step() is applied to the
// damped oscillator a = -w0^2 x - 2 beta v, and the spectral radius of the resulting
// amplification matrix (x, v and the carried acceleration) decides stability. `drumdem verify`
// checks these limits against bisection on a real persistent contact through the force kernel;
// the run loop quotes them when it suggests a smaller dt after a fault.
#include <string>

namespace drumdem {

// Spectral radius of one step of `scheme` at w0*dt with damping ratio zeta = beta / w0.
double amplification_radius(const std::string& scheme, double w0_dt, double zeta);

// Largest w0*dt with spectral radius <= 1, by bisection on [1e-3, 4]; 0 when the scheme is
// unstable at every w0*dt >= 1e-3 (Euler and the thesis's trapezoid without damping).
double linear_stability_limit(const std::string& scheme, double zeta);

}  // namespace drumdem
