#include "integrators/scene_stepper.hpp"

#include <variant>

#include "integrators/integrators.hpp"

namespace drumdem {

// A scheme added to AnyIntegrator without its file in integrators/scene_steppers/ fails to link
// here, naming scene_stepper_of<TheScheme>.
std::unique_ptr<SceneStepper> make_scene_stepper(const Scene& scene) {
  return std::visit([&](const auto& scheme) { return scene_stepper_of<std::decay_t<decltype(scheme)>>(scene); },
                    make_integrator(scene.integrator.scheme));
}

}  // namespace drumdem
