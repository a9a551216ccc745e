#pragma once
// The argument every force evaluation carries besides the state: the time, and what the
// evaluation is for.
namespace drumdem {

// What one force evaluation is for. State that lives with a contact (a tangential spring, a
// rolling spring) may advance only on a committed evaluation: the one each step of a scheme
// makes at the state it goes on from, with that step's dt. A scheme's start-up evaluation, a
// reference solver's trial states and any diagnostic read the forces without moving that state.
struct Evaluation {
  double time = 0;         // s
  double dt = 0;           // the step this evaluation belongs to, s; 0 when it belongs to none
  bool committed = false;  // true: per-contact state advances by this evaluation

  static Evaluation step(double time, double dt) { return {time, dt, true}; }
  static Evaluation trial(double time) { return {time, 0.0, false}; }
};

}  // namespace drumdem
