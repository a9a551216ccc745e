#pragma once
// The head-on two-grain collision (MODEL.md §5) run through the production force kernel and
// integrators: two equal grains approach at a given speed, with no gravity, friction or
// cohesion. Two problems:
//  - the full collision: from apart to apart, so the contact onset and end (where the dashpot
//    force jumps) fall inside steps at a chosen phase;
//  - the in-contact problem: the contact is active from t = 0 (gap 0-) to t_c/2, a smooth
//    problem that isolates the integrator's own order from the onset discontinuity.
#include <string>
#include <vector>

namespace drumdem {

struct CollisionSetup {
  std::string scheme = "position-leapfrog";
  double restitution = 0.9;
  double stiffness = 200.0;          // N/m
  double mass = 4e-6;                // kg per grain
  double radius = 5e-4;              // m
  double approach_speed = 0.2;       // m/s, relative
  double steps_per_collision = 100;  // N = t_c / dt (used when dt = 0)
  double dt = 0;                     // s; 0 = t_c / steps_per_collision
  // Where contact onset falls inside a step, in [0, 1): 0 = exactly at a step boundary.
  double onset_phase = 0.0;
  bool in_contact_only = false;
  bool clip_attractive = false;  // the expected restitution is then the clipped closed form
  bool record_trace = false;
};

struct CollisionOutcome {
  double dt = 0;
  // Full collision.
  double restitution = 0;  // outgoing / incoming relative normal speed
  double expected_restitution = 0;
  double contact_duration = 0;   // s, onset and end located by linear interpolation of the gap
  double expected_duration = 0;  // t_c
  double peak_overlap = 0;       // m, parabola through the three step ends around the maximum
  double expected_peak_overlap = 0;
  double gap_error_linf = 0;  // max |gap - analytic| over step ends in contact / peak overlap
  // In-contact problem, at t = t_c/2 (the nearest step end).
  double gap_error_end = 0;       // |gap - analytic| / peak overlap
  double velocity_error_end = 0;  // |d gap/dt - analytic| / approach speed
  int steps = 0;
  std::vector<double> trace_time, trace_gap;  // step ends, time from contact onset (exact)
};

CollisionOutcome collide(const CollisionSetup& setup);

}  // namespace drumdem
