#pragma once
// The head-on two-grain collision (MODEL.md §5) run through the production force kernel and
// integrators: two equal grains approach at a given speed, with no gravity, friction or
// cohesion, and the collision is integrated until they separate.
#include <string>

namespace drumdem {

struct CollisionSetup {
  std::string scheme = "position-leapfrog";
  double restitution = 0.9;
  double stiffness = 200.0;          // N/m
  double mass = 4e-6;                // kg per grain
  double radius = 5e-4;              // m
  double approach_speed = 0.2;       // m/s, relative
  double steps_per_collision = 100;  // N = t_c / dt
  // Where contact onset falls inside a step, in [0, 1): 0 = exactly at a step boundary.
  double onset_phase = 0.0;
};

struct CollisionOutcome {
  double restitution;        // measured: outgoing / incoming relative normal speed
  double expected_restitution;
  double contact_duration;   // s, number of steps with overlap at the step ends, times dt
  double expected_duration;  // t_c, s
  double peak_overlap;       // m, largest overlap seen at step ends
  double expected_peak_overlap;
  int steps;
};

CollisionOutcome collide(const CollisionSetup& setup);

}  // namespace drumdem
