// The VelocityLeapfrogPredicted scheme over each of the 24 contact laws, compiled on its own so that the schemes
// build in parallel (integrators/scene_stepper.hpp).
#include "integrators/velocity_leapfrog_predicted.hpp"
#include "integrators/scene_stepper_of.hpp"

namespace drumdem {

template std::unique_ptr<SceneStepper> scene_stepper_of<VelocityLeapfrogPredicted>(const Scene& scene);

}  // namespace drumdem
