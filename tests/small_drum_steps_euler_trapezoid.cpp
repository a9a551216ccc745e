// small_drum_steps for Euler and Trapezoid (tests/small_drum_steps.hpp).
#include "integrators/euler.hpp"
#include "integrators/trapezoid.hpp"
#include "small_drum_steps_of.hpp"

template StepsTaken small_drum_steps<drumdem::Euler>(const std::vector<drumdem::Override>&, bool, int,
                                                     const std::vector<double>&);
template StepsTaken small_drum_steps<drumdem::Trapezoid>(const std::vector<drumdem::Override>&, bool, int,
                                                         const std::vector<double>&);
