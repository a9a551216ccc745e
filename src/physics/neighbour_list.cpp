#include "physics/neighbour_list.hpp"

#include <algorithm>

#include "physics/parallel.hpp"

namespace drumdem {

void NeighbourList::build(const Grains& g, double reach, double max_radius, double skin, Box box) {
  const std::size_t n = g.size();
  reach_ = reach;
  skin_ = skin;
  ++builds_;
  x_at_build_ = g.x;
  y_at_build_ = g.y;
  const double* x = g.x.data();
  const double* y = g.y.data();
  const double* r = g.radius.data();
  grid_.build(x, y, n, 2.0 * max_radius + reach + skin, box);

  // The old list is kept for carry_over() (per-contact state follows its pair).
  previous_start_.swap(start_);
  previous_partner_.swap(partner_);
  // The candidates are searched on the threads, each over a band of cell rows holding about as
  // many grains, into its own buffer. Rows are then sorted, so the list (and every sum made from
  // it) does not depend on the bands or on the number of threads.
  const int team = team_size(n);
  const int rows = grid_.cells_y();
  bands_.clear();
  for (int band = 0, row = 0; band < team; ++band) {
    const int first = row;
    const std::size_t grains_up_to = n * static_cast<std::size_t>(band + 1) / static_cast<std::size_t>(team);
    while (row < rows && (band + 1 == team || grid_.grains_below_row(row) < grains_up_to)) ++row;
    bands_.push_back({static_cast<std::size_t>(first), static_cast<std::size_t>(row)});
  }
  found_.resize(bands_.size());
  found_count_.resize(bands_.size());
  in_blocks(team, bands_, [&](Block band, std::size_t k) {
    const int row_begin = static_cast<int>(band.begin), row_end = static_cast<int>(band.end);
    // About half of the candidates are listed, in no pattern a branch predictor could learn, so
    // each candidate is written to the next free place and the place advances only when it is
    // listed: no branch (room for every candidate is made first). A listed pair is written as
    // (a << 32 | b << 1 | in contact now), the last bit for contacts_before().
    // The buffer only grows: resizing it down to what was found and up again at the next build
    // would write zeros over the room each build (48 MB at a million grains).
    std::vector<std::int64_t>& pending = found_[k];
    const std::size_t room = grid_.candidate_pairs(row_begin, row_end) + 1;
    if (pending.size() < room) pending.resize(room);
    std::size_t found = 0;
    std::int64_t* next = pending.data();
    grid_.for_each_candidate_pair_from_rows(row_begin, row_end, [&](int i, int j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], d2 = dx * dx + dy * dy;
      const double contact = r[i] + r[j] + reach, listed = contact + skin;
      const int a = std::min(i, j), b = std::max(i, j);
      next[found] =
          (static_cast<std::int64_t>(a) << 32) | (static_cast<std::int64_t>(b) << 1) | (d2 < contact * contact ? 1 : 0);
      found += d2 < listed * listed ? 1 : 0;
    });
    found_count_[k] = found;
  });
  std::vector<int> count(n + 1, 0);
  contacts_before_.assign(n + 1, 0);
  const auto each_found = [&](auto&& take) {
    for (std::size_t k = 0; k < found_.size(); ++k)
      std::for_each(found_[k].begin(), found_[k].begin() + static_cast<std::ptrdiff_t>(found_count_[k]), take);
  };
  each_found([&](std::int64_t p) {
    ++count[static_cast<std::size_t>(p >> 32) + 1];
    contacts_before_[static_cast<std::size_t>(p >> 32) + 1] += static_cast<int>(p & 1);
  });
  start_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    start_[i + 1] = start_[i] + count[i + 1];
    contacts_before_[i + 1] += contacts_before_[i];
  }
  partner_.resize(static_cast<std::size_t>(start_[n]));
  std::vector<int>& cursor = count;  // reuse as fill cursors
  std::copy(start_.begin(), start_.end() - 1, cursor.begin());
  each_found([&](std::int64_t p) {
    const int a = static_cast<int>(p >> 32), b = static_cast<int>((p & 0xffffffff) >> 1);
    partner_[cursor[a]++] = b;
  });
  // Each grain has a handful of partners: sorting each short run (by insertion: a call to
  // std::sort per row cost more than the sorting) puts them in canonical order.
  for_each_grain(n, [&](std::size_t i) {
    int* row = partner_.data() + start_[i];
    const int length = start_[i + 1] - start_[i];
    for (int k = 1; k < length; ++k) {
      const int partner = row[k];
      int at = k;
      for (; at > 0 && row[at - 1] > partner; --at) row[at] = row[at - 1];
      row[at] = partner;
    }
  });

  // The transpose: for each grain, the slots where it is the second grain. Slots are visited in
  // ascending order, so each grain's are in canonical order.
  second_start_.assign(n + 1, 0);
  for (const int j : partner_) ++second_start_[j + 1];
  for (std::size_t i = 0; i < n; ++i) second_start_[i + 1] += second_start_[i];
  second_slot_.resize(partner_.size());
  std::copy(second_start_.begin(), second_start_.end() - 1, cursor.begin());
  for (int k = 0; k < static_cast<int>(partner_.size()); ++k) second_slot_[cursor[partner_[k]]++] = k;
}

}  // namespace drumdem
