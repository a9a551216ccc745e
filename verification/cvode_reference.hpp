#pragma once
// Reference solutions with SUNDIALS CVODE (Adams-Moulton, fixed-point iteration) for scenes
// with a single possible contact (two grains, or one grain and the drum wall), driven by the
// production force kernel. The right-hand side never sees the contact law's switch: each
// branch (touching, in the cohesive well, beyond it) is extended smoothly across its boundary,
// CVODE's rootfinding stops at every boundary crossing, the branch is switched, and the
// integration is re-initialised there (the ARKODE/CVODE guides' recipe for discontinuities).
#include <string>

#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

struct ReferenceResult {
  Grains grains;   // state at t_end
  long steps = 0;  // CVODE internal steps
  long rhs_evaluations = 0;
  int events = 0;  // contact-state changes located
};

// Throws std::runtime_error if CVODE fails or the scene has more than one possible contact.
ReferenceResult cvode_reference(const Scene& scene, const Grains& start, double t_end, double tolerance);

// For scenes with many contacts (a chain, a cluster, a grain held on the wall), where events
// per pair are impractical: CVODE on the production kernel as it is, without events, with its
// step capped at max_step (well below the collision time) so that no contact change is
// stepped over. Its accuracy is not assumed: compare two tolerances.
ReferenceResult cvode_reference_without_events(const Scene& scene, const Grains& start, double t_end, double tolerance,
                                               double max_step);

}  // namespace drumdem
