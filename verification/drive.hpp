#pragma once
// Steps a scene's grains with the scene's integrator and force kernel (the production ones),
// calling after_step(step, grains) after each step; it returns false to stop early. With
// lead_fraction > 0, one step of lead_fraction * dt comes first (shifting the step grid
// against the events of the trajectory), then the `steps` full steps. at_end(history), if given,
// is called after the last step with the contact state the kernel holds.
// Compiled once (verification/drive.cpp): the callbacks are std::function, so that each check's
// lambda does not instantiate every scheme x force kernel again (it did: seven catalogue files
// took 4 minutes of the build's 16 of CPU, 2026-12-18), and the steps are the run's own
// SceneStepper (integrators/scene_stepper.hpp), compiled once for runs and checks alike. One call
// per step costs nothing beside the force evaluation it follows.
#include <functional>

#include "physics/contact_history.hpp"

namespace drumdem {

struct Grains;
struct Scene;

using AfterStep = std::function<bool(long step, const Grains& grains)>;
using AtEnd = std::function<void(const ContactHistory& history)>;

void drive(const Scene& scene, Grains& grains, long steps, const AfterStep& after_step, double lead_fraction = 0.0,
           const AtEnd& at_end = {});

}  // namespace drumdem
