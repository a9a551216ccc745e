#include "physics/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace drumdem {

namespace {
// Cell coordinate of a scaled position, clamped to [0, cells-1]; NaN maps to 0 (casting NaN
// or a huge value to int would be undefined behaviour).
int clamped_cell(double scaled, int cells) {
  const double top = static_cast<double>(cells - 1);
  if (!(scaled >= 0.0)) return 0;
  return scaled < top ? static_cast<int>(scaled) : cells - 1;
}
}  // namespace

void CellGrid::build(const double* x, const double* y, std::size_t n, double min_cell_side, Box box) {
  // More cells than ~4 per grain only costs empty-cell visits; past that the cells grow,
  // which stays correct (they only need to be at least min_cell_side).
  const double width = std::max(box.x_max - box.x_min, min_cell_side);
  const double height = std::max(box.y_max - box.y_min, min_cell_side);
  const double max_cells_per_axis = 2.0 * std::sqrt(static_cast<double>(n)) + 2.0;
  side_ = std::max({min_cell_side, width / max_cells_per_axis, height / max_cells_per_axis});
  cells_x_ = std::max(1, static_cast<int>(width / side_));
  cells_y_ = std::max(1, static_cast<int>(height / side_));
  // Re-derive the side so the cells tile the box exactly and are never below the minimum.
  side_ = std::max(width / cells_x_, height / cells_y_);

  const int cells = cells_x_ * cells_y_;
  cell_start_.assign(static_cast<std::size_t>(cells) + 1, 0);
  cell_of_.resize(n);
  sorted_.resize(n);
  const double inv = 1.0 / side_;
  for (std::size_t i = 0; i < n; ++i) {
    // NaN positions land in cell 0; the run's fault check names the grain.
    const int cx = clamped_cell((x[i] - box.x_min) * inv, cells_x_);
    const int cy = clamped_cell((y[i] - box.y_min) * inv, cells_y_);
    const int c = cy * cells_x_ + cx;
    cell_of_[i] = c;
    ++cell_start_[c + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  std::vector<int>& fill = scratch_;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<int>(i);
}

}  // namespace drumdem
