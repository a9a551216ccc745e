#pragma once
// Verlet neighbour list built with the linked-cell grid: every pair closer than
// R_i + R_j + reach + skin is listed, and the list is rebuilt only once some grain has moved
// more than skin/2 since the last build (two grains closing in then still cannot have crossed
// into interaction unseen). Between builds a step checks ~3 listed pairs per grain instead of
// ~6 cell candidates, and bins nothing.
//
// The list is kept in canonical order (by the smaller index, then the larger), so the order in
// which forces are summed does not depend on when the list was built: a run restarted from a
// checkpoint, which rebuilds at once, sums exactly as the uninterrupted run did.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/grains.hpp"
#include "physics/cell_grid.hpp"
#include "physics/parallel.hpp"

namespace drumdem {

class NeighbourList {
 public:
  // Rebuilds when needed; returns true when it did.
  bool update(const Grains& g, double reach, double max_radius, double skin, Box box) {
    return update(
        g, reach, max_radius, skin, [box] { return box; }, NoGrainUpdate{});
  }
  // The same, with before_each(i) run on every grain first, in the pass over the grains that
  // tests for a rebuild (so a scheme's update before its force needs no parallel loop of its
  // own); box_of() gives the grid's box, and is asked only when the list is rebuilt.
  template <class BoxOf, class BeforeEach>
  bool update(const Grains& g, double reach, double max_radius, double skin, BoxOf&& box_of, BeforeEach&& before_each) {
    const std::size_t n = g.size();
    bool stale = x_at_build_.size() != n || reach != reach_ || skin != skin_;
    if (stale) {
      update_grains(n, before_each);  // no loop for a NoGrainUpdate
    } else {
      const double limit2 = 0.25 * skin * skin;
      // !(d2 <= limit2) also rebuilds on NaN, so a broken state never hides behind an old list.
      stale = count_grains(n, [&](std::size_t i) {
                before_each(i);
                const double dx = g.x[i] - x_at_build_[i], dy = g.y[i] - y_at_build_[i];
                return !(dx * dx + dy * dy <= limit2);
              }) != 0;
    }
    if (stale) build(g, reach, max_radius, skin, box_of());
    return stale;
  }

  // Calls visit(i, j, slot) for every listed pair, i < j, in canonical order; slot is the pair's
  // index in the list (0 .. pairs() - 1), stable until the next build: per-contact state kept in
  // an array beside the list is indexed by it.
  template <class Visit>
  void for_each_pair(Visit&& visit) const {
    const int n = static_cast<int>(start_.size()) - 1;
    for (int i = 0; i < n; ++i)
      for (int k = start_[i]; k < start_[i + 1]; ++k) visit(i, partner_[k], static_cast<std::size_t>(k));
  }

  // The same pairs, grain by grain: visit(j, slot) for each partner j > i of grain i, in order.
  template <class Visit>
  void for_each_partner(int i, Visit&& visit) const {
    for (int k = start_[i]; k < start_[i + 1]; ++k) visit(partner_[k], static_cast<std::size_t>(k));
  }
  // visit(slot) for each pair (a, i) with a < i, in canonical order (a ascending): the pairs in
  // which grain i is the second grain, so a grain can sum its own forces in the order the
  // canonical walk would have added them.
  template <class Visit>
  void for_each_slot_as_second(int i, Visit&& visit) const {
    for (int k = second_start_[i]; k < second_start_[i + 1]; ++k) visit(static_cast<std::size_t>(second_slot_[k]));
  }

  // After a rebuild (update() returned true): moves values kept per slot of the previous list to
  // the same pairs' slots in the new one; a pair new to the list gets T{}, a pair that left it
  // takes its value with it. Both lists are in canonical order, so this is one merge walk.
  template <class T>
  void carry_over(std::vector<T>& values) const {
    std::vector<T> moved(partner_.size());
    const std::size_t before = previous_start_.empty() ? 0 : previous_start_.size() - 1;
    if (values.size() == previous_partner_.size()) {
      for (std::size_t i = 0; i + 1 < start_.size() && i < before; ++i) {
        int a = previous_start_[i];
        const int a_end = previous_start_[i + 1];
        for (int b = start_[i]; b < start_[i + 1]; ++b) {
          while (a < a_end && previous_partner_[a] < partner_[b]) ++a;
          if (a < a_end && previous_partner_[a] == partner_[b]) moved[b] = values[a];
        }
      }
    }
    values.swap(moved);
  }

  // The first slot of grain i's own pairs (i, j > i): the slots of rows before i come before it.
  std::size_t first_slot(int i) const { return static_cast<std::size_t>(start_[i]); }
  // The largest partner of i (partners are in ascending order), or -1 when i lists none.
  int last_partner(int i) const { return start_[i] == start_[i + 1] ? -1 : partner_[start_[i + 1] - 1]; }
  // The smallest slot in which i is the second grain (slots are in ascending order), or the
  // number of pairs when there is none.
  std::size_t first_slot_as_second(int i) const {
    return second_start_[i] == second_start_[i + 1] ? partner_.size()
                                                    : static_cast<std::size_t>(second_slot_[second_start_[i]]);
  }
  // How many of the pairs of rows 0 .. i-1 were in contact (closer than R_i + R_j + reach) when
  // the list was built: of what a pass over those rows costs, the contacts are most of it.
  std::size_t contacts_before(std::size_t i) const { return static_cast<std::size_t>(contacts_before_[i]); }

  // The grains were moved to other places in memory: the next update() rebuilds, and the list
  // before it holds none of their pairs (nothing is carried over from it).
  void forget() {
    x_at_build_.clear();
    start_.clear();
    partner_.clear();
  }

  std::uint64_t builds() const { return builds_; }
  std::size_t pairs() const { return partner_.size(); }
  const CellGrid& grid() const { return grid_; }

 private:
  void build(const Grains& g, double reach, double max_radius, double skin, Box box);

  CellGrid grid_;
  std::vector<int> start_;                              // partners of i are partner_[start_[i] .. start_[i+1])
  std::vector<int> partner_;                            // always > i
  std::vector<int> previous_start_, previous_partner_;  // the list before the last build
  std::vector<int> second_start_, second_slot_;         // slots of (a, i), a < i: second_slot_[second_start_[i] ..]
  std::vector<int> contacts_before_;                    // contacts_before()
  std::vector<double> x_at_build_, y_at_build_;
  std::vector<Block> bands_;  // bands of cell rows, one per thread of a build
  // Per band: the pairs found during a build, as (i << 32 | j << 1 | in contact), in the first
  // found_count_[band] places.
  std::vector<std::vector<std::int64_t>> found_;  // each holds room for every candidate of its band
  std::vector<std::size_t> found_count_;          // how many of found_[band] a build listed
  double reach_ = -1, skin_ = -1;
  std::uint64_t builds_ = 0;
};

}  // namespace drumdem
