// small_drum_steps for VelocityLeapfrog and PositionLeapfrog (tests/small_drum_steps.hpp).
#include "integrators/position_leapfrog.hpp"
#include "integrators/velocity_leapfrog.hpp"
#include "small_drum_steps_of.hpp"

template StepsTaken small_drum_steps<drumdem::VelocityLeapfrog>(const std::vector<drumdem::Override>&, bool, int,
                                                                const std::vector<double>&);
template StepsTaken small_drum_steps<drumdem::PositionLeapfrog>(const std::vector<drumdem::Override>&, bool, int,
                                                                const std::vector<double>&);
