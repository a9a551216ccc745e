#pragma once
// The threads of the force kernel and of the integrators' per-grain updates (the team of
// physics/thread_team.hpp; OpenMP only for its thread count and `omp simd`). Every parallel loop
// splits grains (or a grain's pairs) into contiguous blocks, and every sum is made by one thread
// in a fixed order (a grain sums its own forces; see physics/force_kernel.hpp), so no result
// depends on the number of threads: 1, 2, 3 or 8 threads give the same bits.
#include <omp.h>

#include <algorithm>

#include <cstddef>
#include <type_traits>
#include <vector>

#include "physics/thread_team.hpp"

namespace drumdem {

// Below this many grains a step is too short for a team of threads to repay its start and its
// barriers (measured in bench/drum_throughput; the README's thread table), so it runs on one.
// A variable only so that the tests can send the verification catalogue's few-grain cases through
// the threaded path (DRUMDEM_PARALLEL_GRAINS in app/main.cpp does the same for a command).
inline std::size_t parallel_grains = 1024;

// Whether a loop over `grains` runs on the process's threads.
inline bool parallel_for(std::size_t grains) { return grains >= parallel_grains && omp_get_max_threads() > 1; }

// The threads a parallel region over `grains` asks for.
inline int team_size(std::size_t grains) { return parallel_for(grains) ? omp_get_max_threads() : 1; }

struct Block {
  std::size_t begin, end;
};

// A per-grain update that does nothing: a scheme with no update before its force, or a kernel
// called without a scheme's updates.
struct NoGrainUpdate {
  void operator()(std::size_t) const {}
};

// Whether update(i) also says something of grain i (returns bool): a check folded into an
// update, so that the check costs no pass over the grains of its own.
template <class Update>
constexpr bool reports_grains = std::is_same_v<std::invoke_result_t<Update&, std::size_t>, bool>;

// Runs update(i) for i in [block.begin, block.end) and returns how many of them returned true
// (0 when update returns nothing).
template <class Update>
std::size_t update_block(Block block, Update&& update) {
  if constexpr (reports_grains<Update>) {
    std::size_t count = 0;
#pragma omp simd reduction(+ : count)
    for (std::size_t i = block.begin; i < block.end; ++i) count += update(i) ? 1 : 0;
    return count;
  } else {
#pragma omp simd
    for (std::size_t i = block.begin; i < block.end; ++i) update(i);
    return 0;
  }
}
// The part of [0, n) that thread `thread` of `threads` takes in a loop split evenly.
inline Block share_of(std::size_t n, int thread, int threads) {
  const auto t = static_cast<std::size_t>(thread), team = static_cast<std::size_t>(threads);
  return {n * t / team, n * (t + 1) / team};
}

// Runs each_share(share, thread) on the team's threads, [0, n) split evenly between them.
template <class EachShare>
void in_even_shares(std::size_t n, EachShare&& each_share) {
  ThreadTeam::shared().run(team_size(n),
                           [&](int thread, int threads) { each_share(share_of(n, thread, threads), thread); });
}

// Calls each_grain(i) for i in [0, n), on the process's threads when n is large enough. A loop too
// small for threads never wakes the team: a 20-grain verification case would pay its start and
// join every step.
template <class EachGrain>
void for_each_grain(std::size_t n, EachGrain&& each_grain) {
  const auto each = [&](std::size_t i) { each_grain(i); };
  if (parallel_for(n))
    in_even_shares(n, [&](Block share, int) { update_block(share, each); });
  else
    update_block(Block{0, n}, each);
}

// How many i in [0, n) satisfy is_counted(i), on the process's threads when n is large enough
// (an integer sum: the same whatever the threads).
template <class IsCounted>
std::size_t count_grains(std::size_t n, IsCounted&& is_counted) {
  const auto counted = [&](std::size_t i) -> bool { return is_counted(i); };
  if (!parallel_for(n)) return update_block(Block{0, n}, counted);
  // One count per thread, each on a cache line of its own. The vector is allocated per call: one
  // small heap allocation (not timed here) against the tens of microseconds of a loop worth
  // threads.
  struct alignas(64) Count {
    std::size_t value = 0;
  };
  std::vector<Count> counts(static_cast<std::size_t>(team_size(n)));
  in_even_shares(n, [&](Block share, int thread) {
    counts[static_cast<std::size_t>(thread)].value = update_block(share, counted);
  });
  std::size_t count = 0;
  for (const Count& c : counts) count += c.value;
  return count;
}

// update(i) for every grain, on the process's threads when there are enough grains; returns how
// many returned true (update_block). A NoGrainUpdate opens no loop at all.
template <class Update>
std::size_t update_grains(std::size_t n, Update&& update) {
  if constexpr (std::is_same_v<std::decay_t<Update>, NoGrainUpdate>) {
    return 0;
  } else if constexpr (reports_grains<Update>) {
    return count_grains(n, update);
  } else {
    for_each_grain(n, update);
    return 0;
  }
}

// Inside a loop of the team: each(blocks[k], k) for the blocks of thread `thread` of `threads`,
// every threads-th one from its own number. The team may give fewer threads than asked
// (OMP_THREAD_LIMIT, a loop already running): every block is still done, by one thread, and a
// result indexed by k is still merged in order.
template <class Each>
void this_threads_blocks(const std::vector<Block>& blocks, int thread, int threads, Each&& each) {
  for (auto k = static_cast<std::size_t>(thread); k < blocks.size(); k += static_cast<std::size_t>(threads))
    each(blocks[k], k);
}

// Runs first(blocks[k], k) for every k, a barrier, then second(blocks[k], k) for every k, on up to
// `team` threads; a thread does the same blocks in both passes.
template <class First, class Second>
void in_block_passes(int team, const std::vector<Block>& blocks, First&& first, Second&& second) {
  ThreadTeam& threads_of = ThreadTeam::shared();
  threads_of.run(team, [&](int thread, int threads) {
    this_threads_blocks(blocks, thread, threads, first);
    threads_of.barrier(threads);
    this_threads_blocks(blocks, thread, threads, second);
  });
}

// Runs each(blocks[k], k) for every k on up to `team` threads.
template <class Each>
void in_blocks(int team, const std::vector<Block>& blocks, Each&& each) {
  ThreadTeam::shared().run(team, [&](int thread, int threads) { this_threads_blocks(blocks, thread, threads, each); });
}

// The threads every later parallel region of this process uses (drumdem run --threads).
inline void use_threads(int threads) { omp_set_num_threads(threads); }
// The cores this process may run on: the default thread count.
inline int available_cores() { return omp_get_num_procs(); }

}  // namespace drumdem
