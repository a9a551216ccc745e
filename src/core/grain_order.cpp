#include "core/grain_order.hpp"

namespace drumdem {

GrainOrder cell_order(const Grains& g, double cell_side, Box box) {
  CellGrid grid;
  grid.build(g.x.data(), g.y.data(), g.size(), cell_side, box);
  return grid.grains_in_cell_order();
}

void reorder(Grains& g, const GrainOrder& order) {
  std::vector<double> scratch;
  g.for_each_number_array([&](std::vector<double>& a) { reorder(a, order, scratch); });
  std::vector<int> ids;
  reorder(g.id, order, ids);
}

void reorder(Accelerations& a, const GrainOrder& order) {
  if (a.ax.size() != order.size()) return;  // nothing carried yet
  std::vector<double> scratch;
  for (auto* v : {&a.ax, &a.ay, &a.alpha}) reorder(*v, order, scratch);
}

bool is_identity(const GrainOrder& order) {
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != static_cast<int>(k)) return false;
  return true;
}

GrainOrder id_order(const Grains& g) {
  GrainOrder order(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) order[static_cast<std::size_t>(g.id[i])] = static_cast<int>(i);
  return order;
}

const Grains& in_id_order(const Grains& g, Grains& copy) {
  if (is_identity(g.id)) return g;
  copy = g;
  reorder(copy, id_order(g));
  return copy;
}

bool ids_are_a_permutation(const std::vector<int>& ids) {
  std::vector<char> seen(ids.size(), 0);
  for (const int id : ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= ids.size() || seen[static_cast<std::size_t>(id)]) return false;
    seen[static_cast<std::size_t>(id)] = 1;
  }
  return true;
}

}  // namespace drumdem
