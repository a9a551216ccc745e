#pragma once
// A CVODE reference for scenes with Cundall-Strack static friction, in which every possible
// contact's tangential spring xi is an ODE state beside the grains' (x, y, vx, vy, omega). Its
// forces are written here from MODEL.md (§2-3b: linear spring and dashpot, spring capped at
// mu |F_n|, gravity, the turning wall), not taken from the production kernel, so that it judges
// the kernel's spring update as well as the integrators.
//
// Each contact has a mode held by the driver, and within a mode the right-hand side is smooth
// (each branch extended across its boundary); CVODE's rootfinding locates every switch and the
// integration restarts there:
//   open  -> stick  when the gap closes (xi = 0: a new contact's spring starts empty);
//   stick -> slip   when the trial force -k_t xi - eta_t u reaches mu |F_n| (sign s kept);
//   slip  -> stick  when the unconstrained spring would turn back inside the cone,
//                   s (-k_t u - eta_t du/dt) < mu d|F_n|/dt, with xi set on the cone,
//                   xi = -(s mu |F_n| + eta_t u) / k_t (the continuous form of the reset rule);
//   stick, slip -> open when the gap opens (xi = 0).
// Stick: F_t = -k_t xi - eta_t u, d xi/dt = u. Slip: F_t = s mu |F_n|, d xi/dt = 0 (xi is not
// used until the contact sticks again, when it is set). The sign change of F_n (an attractive
// dashpot at the end of a damped contact) is located too: |F_n| has a kink there.
#include <vector>

#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

struct FrictionalReferenceResult {
  Grains grains;                // state at t_end
  std::vector<double> springs;  // xi of every possible contact at t_end: pairs (i < j, row by row), then the wall
  long steps = 0;               // CVODE internal steps
  int contact_changes = 0;      // open <-> closed switches located
  int stick_slip_switches = 0;  // stick <-> slip switches located
};

// Throws std::runtime_error if CVODE fails, or for a scene this reference does not model (a
// friction model other than cundall-strack, rolling resistance, cohesion, a clipped dashpot).
FrictionalReferenceResult cvode_frictional_reference(const Scene& scene, const Grains& start, double t_end,
                                                     double tolerance);

}  // namespace drumdem
