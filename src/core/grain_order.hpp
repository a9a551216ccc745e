#pragma once
// The order grains are kept in memory. A grain's place in the arrays is not its identity: a run
// may re-sort its grains into cell order (neighbours next to each other in memory, so the pair
// loop reads nearby cache lines and the threads' blocks share few pairs), and a grain's `id`
// (core/grains.hpp) is what frames, checkpoints and diagnostics name it by.
#include <cstddef>
#include <vector>

#include "core/grains.hpp"
#include "physics/cell_grid.hpp"

namespace drumdem {

// order[k]: the index, before the reordering, of the grain that goes to place k.
using GrainOrder = std::vector<int>;

// Row-major order of square cells of the given side over the box (the grid's own binning),
// grains of one cell in their present order: deterministic, and the identity for grains
// already in that order.
GrainOrder cell_order(const Grains& g, double cell_side, Box box);

// values[k] <- values[order[k]], for one per-grain array.
template <class T>
void reorder(std::vector<T>& values, const GrainOrder& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = values[static_cast<std::size_t>(order[k])];
  values.swap(scratch);
}

void reorder(Grains& g, const GrainOrder& order);
void reorder(Accelerations& a, const GrainOrder& order);

// Whether order is the identity (a sort that moved nothing).
bool is_identity(const GrainOrder& order);

// The order that puts the grains back in id order (order[k]: the place of the grain whose id is
// k); the ids must be a permutation of 0 .. n-1.
GrainOrder id_order(const Grains& g);
// The grains in id order: g itself when they already are, else `copy` made so.
const Grains& in_id_order(const Grains& g, Grains& copy);
// Whether the ids are 0 .. n-1, each once (what a checkpoint's reader checks).
bool ids_are_a_permutation(const std::vector<int>& ids);

}  // namespace drumdem
