// small_drum_steps for VelocityLeapfrogPredicted and PositionLeapfrogPredicted (tests/small_drum_steps.hpp).
#include "integrators/position_leapfrog_predicted.hpp"
#include "integrators/velocity_leapfrog_predicted.hpp"
#include "small_drum_steps_of.hpp"

template StepsTaken small_drum_steps<drumdem::VelocityLeapfrogPredicted>(const std::vector<drumdem::Override>&, bool,
                                                                         int, const std::vector<double>&);
template StepsTaken small_drum_steps<drumdem::PositionLeapfrogPredicted>(const std::vector<drumdem::Override>&, bool,
                                                                         int, const std::vector<double>&);
