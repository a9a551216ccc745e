#pragma once
// Linked-cell contact detection (thesis §3.2): grains are binned into square cells of side at
// least the largest listing distance (2 R_max, plus the cohesion range only when cohesion is
// on, plus the neighbour list's skin), so every pair the neighbour list must hold lies in the
// same or adjacent cells. Binning is a counting
// sort, so the pair order, and with it every floating-point sum, is deterministic.
#include <cstddef>
#include <vector>

namespace drumdem {

struct Box {
  double x_min, y_min, x_max, y_max;
};

class CellGrid {
 public:
  // Bins n grains. Positions outside the box are clamped to its edge cells, which keeps
  // neighbours in neighbouring cells (clamping is monotone).
  void build(const double* x, const double* y, std::size_t n, double min_cell_side, Box box);

  // Calls visit(i, j) once for every pair of grains in the same or adjacent cells.
  template <class Visit>
  void for_each_candidate_pair(Visit&& visit) const {
    for_each_candidate_pair_from_rows(0, cells_y_, visit);
  }
  // The same for the pairs whose lower cell row lies in [row_begin, row_end): the bands of rows
  // of a partition of [0, cells_y()) visit every candidate pair once between them.
  template <class Visit>
  void for_each_candidate_pair_from_rows(int row_begin, int row_end, Visit&& visit) const {
    for (int cy = row_begin; cy < row_end; ++cy) {
      for (int cx = 0; cx < cells_x_; ++cx) {
        const int c = cy * cells_x_ + cx;
        const int begin = cell_start_[c], end = cell_start_[c + 1];
        if (begin == end) continue;
        for (int a = begin; a < end; ++a)
          for (int b = a + 1; b < end; ++b) visit(sorted_[a], sorted_[b]);
        // Half of the 8 neighbours (east, and the three above), so each pair is seen once.
        const bool east = cx + 1 < cells_x_, north = cy + 1 < cells_y_;
        if (east) visit_cells(begin, end, c + 1, visit);
        if (north) {
          const int above = c + cells_x_;
          if (cx > 0) visit_cells(begin, end, above - 1, visit);
          visit_cells(begin, end, above, visit);
          if (east) visit_cells(begin, end, above + 1, visit);
        }
      }
    }
  }

  // How many pairs for_each_candidate_pair_from_rows visits.
  std::size_t candidate_pairs(int row_begin, int row_end) const {
    std::size_t pairs = 0;
    const auto in = [&](int c) { return static_cast<std::size_t>(cell_start_[c + 1] - cell_start_[c]); };
    for (int cy = row_begin; cy < row_end; ++cy)
      for (int cx = 0; cx < cells_x_; ++cx) {
        const int c = cy * cells_x_ + cx;
        const std::size_t here = in(c);
        if (here == 0) continue;
        std::size_t around = cx + 1 < cells_x_ ? in(c + 1) : 0;
        if (cy + 1 < cells_y_) {
          const int above = c + cells_x_;
          around += (cx > 0 ? in(above - 1) : 0) + in(above) + (cx + 1 < cells_x_ ? in(above + 1) : 0);
        }
        pairs += here * (here - 1) / 2 + here * around;
      }
    return pairs;
  }
  // How many grains lie in the cell rows before `row`.
  std::size_t grains_below_row(int row) const { return static_cast<std::size_t>(cell_start_[row * cells_x_]); }
  // The grains of the last build, cell by cell (row-major), each cell's in index order.
  const std::vector<int>& grains_in_cell_order() const { return sorted_; }

  double cell_side() const { return side_; }
  int cells_x() const { return cells_x_; }
  int cells_y() const { return cells_y_; }

 private:
  template <class Visit>
  void visit_cells(int begin, int end, int other, Visit& visit) const {
    const int obegin = cell_start_[other], oend = cell_start_[other + 1];
    for (int a = begin; a < end; ++a)
      for (int b = obegin; b < oend; ++b) visit(sorted_[a], sorted_[b]);
  }

  int cells_x_ = 0, cells_y_ = 0;
  double side_ = 0;
  std::vector<int> cell_of_;
  std::vector<int> cell_start_;
  std::vector<int> sorted_;
  std::vector<int> scratch_;  // fill cursors, kept to avoid an allocation per step
};

}  // namespace drumdem
