#pragma once
// Diagnostics of a grain state, for checks that judge many-grain runs (the hard cases). Why on
// their own: they are physical quantities of a state, not checks, and a check that reuses one
// must measure exactly the same thing.
#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

// Mechanical energy of the state (J): kinetic (translation and spin) + gravitational + spring
// (grain pairs, and the drum wall where the scene has one) + cohesive well between grain pairs
// (U(delta) = integral from delta to p of F, negative in the well). Without dissipation it is
// conserved; with it, it can only fall.
double mechanical_energy(const Grains& g, const Scene& scene);

// The largest overlap in the state, over grain pairs (divided by the smaller radius) and, where
// the scene has a drum, grain-wall contacts (divided by the grain's radius); 0 when none overlap.
double max_overlap_fraction(const Grains& g, const Scene& scene);

// Mean number of grain-grain contacts per grain: twice the overlapping pairs over the number of
// grains (wall contacts not counted).
double coordination(const Grains& g);

}  // namespace drumdem
