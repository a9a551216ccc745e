#pragma once
// Each thread's share of the force kernel's work, following how long each thread took.
//
// The kernel cuts the grains into one block per thread, of equal cost by the neighbour list's
// counts (ForceKernel::split_into_blocks). Equal cost is not equal time: the wall's contacts are
// not in the cost, and this VM's host slows one of its two cores by about a fifth for minutes at a
// time (README, Throughput), while the other thread waits for it at the end of every step. So the
// cut follows the clock: a block that took longer than the others gets a smaller share at the
// next cut. Which grains a block holds changes no result (each grain sums its own forces, in the
// walk's order, whatever the blocks: physics/force_kernel.hpp), so the shares decide speed only.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace drumdem {

class BlockShares {
 public:
  // The weight of the newest step: the shares follow a change of speed within about 1/follow
  // steps, and a thread preempted for a few milliseconds in one step costs it a twentieth of its
  // share, won back over the next steps.
  static constexpr double follow = 0.05;
  // No share falls below this fraction of an equal one, so every thread keeps a block whose time
  // can still be measured.
  static constexpr double least_of_equal = 0.1;

  // `threads` equal shares.
  void reset(std::size_t threads) { share_.assign(threads, 1.0 / static_cast<double>(threads)); }
  // Given shares (each positive; scaled to sum to 1).
  void set(std::vector<double> shares);
  const std::vector<double>& shares() const { return share_; }

  // The shares to cut the blocks from now, kept as the shares of the blocks that the next steps
  // time (the blocks are cut only when the neighbour list is rebuilt, every few tens of steps).
  const std::vector<double>& cut() {
    cut_ = share_;
    return cut_;
  }

  // After a step whose block k, cut from share k at the last cut(), took seconds[k]: each share
  // moves `follow` of the way to the share that would have made every block take the same time,
  // had each thread kept its speed (share per second). Judged against the cut, not the current
  // shares: the same blocks timed for many steps pull the shares to the same place, not past it.
  // A step with a time that is not positive and finite, or with another number of blocks than
  // the cut, changes nothing.
  void follow_times(const std::vector<double>& seconds);

 private:
  std::vector<double> share_, cut_;
};

inline void BlockShares::set(std::vector<double> shares) {
  double total = 0.0;
  for (const double s : shares) total += s;
  for (double& s : shares) s /= total;
  share_ = std::move(shares);
}

inline void BlockShares::follow_times(const std::vector<double>& seconds) {
  if (seconds.size() != cut_.size() || cut_.size() != share_.size() || share_.size() < 2) return;
  double speed = 0.0;
  for (std::size_t k = 0; k < seconds.size(); ++k) {
    if (!(seconds[k] > 0.0 && std::isfinite(seconds[k]))) return;
    speed += cut_[k] / seconds[k];
  }
  const double least = least_of_equal / static_cast<double>(share_.size());
  double total = 0.0;
  for (std::size_t k = 0; k < share_.size(); ++k) {
    const double even_time = cut_[k] / seconds[k] / speed;
    share_[k] = std::max(least, share_[k] + follow * (even_time - share_[k]));
    total += share_[k];
  }
  for (double& s : share_) s /= total;
}

}  // namespace drumdem
