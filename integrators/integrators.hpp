#pragma once
// The integrator catalogue. Each scheme is one header with the same shape (name,
// force_evaluations_per_step, velocity_feeding, start(), step()) and calls the one force
// kernel; adding a scheme is one header and one entry in the variant below.
#include <string>
#include <variant>
#include <vector>

#include "integrators/euler.hpp"
#include "integrators/position_leapfrog.hpp"
#include "integrators/position_leapfrog_predicted.hpp"
#include "integrators/trapezoid.hpp"
#include "integrators/velocity_leapfrog.hpp"
#include "integrators/velocity_leapfrog_predicted.hpp"

namespace drumdem {

using AnyIntegrator = std::variant<Euler, Trapezoid, VelocityLeapfrog, PositionLeapfrog, VelocityLeapfrogPredicted,
                                   PositionLeapfrogPredicted>;

std::vector<std::string> integrator_names();
// Throws SceneError naming integrator.scheme and the allowed names when unknown.
AnyIntegrator make_integrator(const std::string& scheme);

}  // namespace drumdem
