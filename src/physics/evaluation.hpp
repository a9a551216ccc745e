#pragma once
// The argument every force evaluation carries besides the state: the time, and what the
// evaluation is for.
namespace drumdem {

// What one force evaluation is for. State that lives with a contact (a tangential spring, a
// rolling spring) may advance only on a committed evaluation: the one each step of a scheme
// makes at the state it goes on from, with that step's dt. A scheme's start-up evaluation, a
// reference solver's trial states and any diagnostic read the forces without moving that state.
//
// A contact's spring is a position-like variable (d xi/dt = u_t, the slip). A committed
// evaluation advances it by history_lead * dt * u before its force is computed and by the rest
// of dt * u after, with u the slip this evaluation sees: each scheme picks the split that puts
// the slip at the middle of the interval the spring spans (its header says which, and the order
// that gives). A scheme whose velocities lag its positions (velocity_lag, a fraction of dt: the
// leapfrogs' half step) has the spring fed that slip on the tangent of the velocities' instant. A contact that formed
// since the last committed evaluation starts its spring at u times the time since its surfaces met (at most
// onset_window()), not at zero: a spring started a whole step late would make every collision first order.
struct Evaluation {
  double time = 0;          // s
  double dt = 0;            // the step this evaluation belongs to, s; 0 when it belongs to none
  bool committed = false;   // true: per-contact state advances by this evaluation
  double history_lead = 0;  // fraction of dt the contact springs advance before the force
  double elapsed = 0;       // s from the state the step started at to this evaluation's state
  double velocity_lag = 0;  // fraction of dt the velocities seen lag behind the positions seen

  static Evaluation step(double time, double dt, double history_lead, double elapsed, double velocity_lag) {
    return {time, dt, true, history_lead, elapsed, velocity_lag};
  }
  static Evaluation trial(double time) { return {time, 0.0, false, 0.0, 0.0, 0.0}; }

  // Seconds of slip the springs take before and after this evaluation's force (0 for a trial).
  double history_before() const { return committed ? history_lead * dt : 0.0; }
  double history_after() const { return committed ? (1.0 - history_lead) * dt : 0.0; }
  // The longest a contact new at this evaluation can have been closed: since the previous
  // committed evaluation (dt), or since the start of the run on the first one.
  double onset_window(bool first_committed) const { return committed ? (first_committed ? elapsed : dt) : 0.0; }
  double velocity_lag_seconds() const { return committed ? velocity_lag * dt : 0.0; }
};

}  // namespace drumdem
