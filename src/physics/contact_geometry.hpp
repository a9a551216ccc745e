#pragma once
// The geometry and kinematics of one contact, computed once and passed by const& to every
// contact effect. The same value describes a grain-grain pair and a grain-wall contact, so the
// wall goes through exactly the same contact laws (MODEL.md §2).
#include <algorithm>

namespace drumdem {

struct ContactGeometry {
  double gap;              // delta: surface-to-surface distance, m (< 0 when overlapping)
  double nx, ny;           // unit normal from the partner towards grain i
  double normal_velocity;  // d(delta)/dt = (v_i - v_partner) . n, m/s
  double slip_x, slip_y;   // tangential part of the contact-point velocity of i relative to the partner, m/s
  // Filled for a pair only for a law that reads it (ContactLaw::needs_effective_mass), always
  // for the wall. m* = m_i m_j / (m_i + m_j) for a pair, m_i for the wall; the dashpots read only
  // its root, so that is all a contact carries (and the kernel keeps per listed pair).
  double root_effective_mass = 0;  // sqrt(m*), kg^1/2
  // Filled only for a law with rolling resistance (ContactLaw::needs_rolling_kinematics):
  double rolling_rate = 0;     // omega_i - omega_partner (wall: omega_i - omega_d), rad/s
  double rolling_radius = 0;   // R_i R_j / (R_i + R_j) (wall: R_i), m
  double rolling_inertia = 0;  // of the relative rotation: 1 / (1/I_i + 1/I_j) (wall: I_i), kg m^2
  // Filled only for a law whose state lives along the tangent (ContactLaw::needs_frame_rate):
  double frame_rate = 0;  // d(angle of n)/dt: (v_i - v_j) . t / d for a pair, -v_i . t / |x_i| for the wall, rad/s
};

// How far one evaluation moves the springs a contact carries: seconds of slip taken before its
// force is computed and after (both 0 for an evaluation that is not a committed step; see
// physics/evaluation.hpp).
// A contact whose spring is exactly zero is taken as formed since the last committed evaluation
// (a closed contact's state is zeroed). An older contact whose spring is still exactly 0 (it has
// had exactly zero slip, e.g. two equal grains spinning alike) is read as new too: its spring then
// starts from since_onset() instead of `before`, a one-off O(dt u) difference, as large as the
// onset error this reading removes elsewhere. The rule depends on the state alone, so a resumed
// run reads every contact as the straight run does.
struct HistoryAdvance {
  double before = 0;        // s
  double after = 0;         // s
  double onset_window = 0;  // s, the longest a new contact can have been closed
  double velocity_lag = 0;  // s the velocities this evaluation sees lag behind its positions
  // The slip along the tangent of the instant the velocities belong to, velocity_lag earlier
  // than the positions: t turns at frame_rate, so t(then) = t + velocity_lag frame_rate n and
  // the slip gains velocity_lag frame_rate v_n. A spring fed the mid-interval velocity on the
  // end-of-interval tangent would err by O(dt) wherever the contact frame turns.
  double slip_on_velocity_tangent(const ContactGeometry& c, double slip) const {
    return slip + velocity_lag * c.frame_rate * c.normal_velocity;
  }
  // Seconds since a new contact's surfaces met: gap / (d gap/dt) while approaching, at most the window.
  double since_onset(const ContactGeometry& c) const {
    return c.normal_velocity < 0.0 ? std::min(onset_window, c.gap / c.normal_velocity) : onset_window;
  }
};

// What a contact law returns: the force on grain i, split along the normal (positive =
// repulsive, pushes i along +n) and in the tangent plane; the partner gets the opposite. The
// tangential force acts at the contact point, so it also turns both grains by -R (n x F_t). An
// effect may add a torque of its own, a couple that needs no force (rolling resistance):
// +couple on i and -couple on the partner grain (a wall takes it without turning).
struct ContactForce {
  double normal = 0;        // N
  double tangential_x = 0;  // N
  double tangential_y = 0;  // N
  double couple = 0;        // N m, counter-clockwise positive, on grain i
};

}  // namespace drumdem
