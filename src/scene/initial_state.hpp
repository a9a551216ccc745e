#pragma once
// The grains a run starts from: the scene's explicit [[grains]], validated, or a seeded
// polydisperse fill of the drum placed without any overlap.
#include "core/grains.hpp"
#include "scene/scene.hpp"

namespace drumdem {

// Throws SceneError when explicit grains lie outside the drum or overlap the wall or each
// other by more than max_overlap_fraction of the smaller radius, or when a fill does not fit.
Grains initial_grains(const Scene& scene, double max_overlap_fraction = 0.2);

// Fill placement: a hexagonal lattice from the bottom of the drum up, spacing 2 R_max, each
// grain jittered inside its lattice cell so no two grains and no grain and the wall overlap.
// Deterministic for a given seed (std::mt19937_64 is fully specified by the standard, and the
// uniform deviates are built from its bits here, not by an implementation-defined distribution).
Grains fill_drum(const FillSpec& fill, const DrumSpec& drum, std::uint64_t seed);

// How many lattice sites a fill of this grain size has in this drum.
std::size_t fill_capacity(const FillSpec& fill, const DrumSpec& drum);

}  // namespace drumdem
