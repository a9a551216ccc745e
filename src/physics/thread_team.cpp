#include "physics/thread_team.hpp"

#include <linux/futex.h>
#include <omp.h>
#include <strings.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <cstdlib>

namespace drumdem {

namespace {

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t) &&
                  std::atomic<std::uint32_t>::is_always_lock_free,
              "a futex waits on the atomic's own 32 bits");

// One spin of a wait loop: tells the core that this is a spin (a hyper-thread sibling then gets
// the pipeline, and leaving the loop is not mispredicted as a memory-order violation).
inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

std::uint32_t* futex_word(std::atomic<std::uint32_t>& a) { return reinterpret_cast<std::uint32_t*>(&a); }

}  // namespace

thread_local bool ThreadTeam::in_a_loop = false;

ThreadTeam& ThreadTeam::shared() {
  static ThreadTeam team;
  return team;
}

// A waiter counts itself among the sleepers before it checks the word in the kernel, and the
// advancer changes the word before it reads the sleepers (both sequentially consistent): either
// the advancer sees the sleeper and wakes it, or the sleeper's futex sees the new value and does
// not sleep. The futex itself re-reads the word under the kernel's lock, so no wake is lost in
// between. Advancing costs no system call while nobody sleeps.
void ThreadTeam::Signal::advance() {
  value.fetch_add(1, std::memory_order_seq_cst);
  if (sleepers.load(std::memory_order_seq_cst) > 0)
    syscall(SYS_futex, futex_word(value), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

void ThreadTeam::Signal::await_change(std::uint32_t from, int spins) {
  for (int k = 0; k < spins; ++k) {
    if (value.load(std::memory_order_acquire) != from) return;
    pause();
  }
  while (value.load(std::memory_order_acquire) == from) {
    sleepers.fetch_add(1, std::memory_order_seq_cst);
    if (value.load(std::memory_order_seq_cst) == from)
      syscall(SYS_futex, futex_word(value), FUTEX_WAIT_PRIVATE, from, nullptr, nullptr, 0);
    sleepers.fetch_sub(1, std::memory_order_relaxed);
  }
}

int ThreadTeam::workers_for(int threads) {
  threads = std::min({threads, omp_get_thread_limit(), 1024});
  if (threads == team_ && static_cast<int>(workers_.size()) == threads - 1) return threads;
  if (!workers_.empty()) {
    stopping_ = true;
    start_.advance();
    for (std::thread& w : workers_) w.join();
    workers_.clear();
    stopping_ = false;
  }
  team_ = threads;
  // Spinning pays while each thread has a core to itself; past that a spinning thread keeps the
  // one it waits for off the core, so it sleeps almost at once. OMP_WAIT_POLICY=passive (what
  // the tests set: ctest runs two at once, each threaded on both cores) sleeps at once.
  static const bool passive = [] {
    const char* policy = std::getenv("OMP_WAIT_POLICY");
    return policy != nullptr && strcasecmp(policy, "passive") == 0;
  }();
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  spins_ = passive ? 0 : threads <= cores ? 20000 : 50;
  const std::uint32_t loops_seen = start_.value.load(std::memory_order_relaxed);
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t, loops_seen] { work(t, loops_seen); });
  return threads;
}

void ThreadTeam::start_and_join(void* task, void (*call)(void*, int, int)) noexcept {
  task_ = task;
  call_ = call;
  finished_.store(0, std::memory_order_relaxed);
  const std::uint32_t done_before = done_.value.load(std::memory_order_relaxed);
  start_.advance();  // publishes task_, call_ and team_ to the workers
  in_a_loop = true;
  call(task, 0, team_);
  in_a_loop = false;
  done_.await_change(done_before, spins_);
}

void ThreadTeam::work(int thread, std::uint32_t loops_seen) {
  for (;;) {
    start_.await_change(loops_seen, spins_);
    ++loops_seen;  // the caller starts no loop before this one's workers have all finished
    if (stopping_) return;
    in_a_loop = true;
    call_(task_, thread, team_);
    in_a_loop = false;
    if (finished_.fetch_add(1, std::memory_order_acq_rel) + 1 == team_ - 1) done_.advance();
  }
}

void ThreadTeam::barrier(int threads) {
  if (threads <= 1) return;
  const std::uint32_t generation = barrier_.value.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == threads) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_.advance();
  } else {
    barrier_.await_change(generation, spins_);
  }
}

ThreadTeam::~ThreadTeam() {
  if (workers_.empty()) return;
  stopping_ = true;
  start_.advance();
  for (std::thread& w : workers_) w.join();
}

}  // namespace drumdem
