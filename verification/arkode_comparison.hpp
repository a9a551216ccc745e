#pragma once
// An independent implementation of an explicit scheme: SUNDIALS ARKODE ERKStep in fixed-step
// mode, with a one-stage Butcher table (forward Euler), on the production force kernel. Where
// the scheme is the same as drumdem's (Euler), the two must agree to round-off.
#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

// `steps` fixed steps of scene.integrator.dt with ERKStep forward Euler from `start`.
Grains arkode_forward_euler(const Scene& scene, const Grains& start, long steps);

}  // namespace drumdem
