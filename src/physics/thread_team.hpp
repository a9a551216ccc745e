#pragma once
// The threads behind every parallel loop of the kernel (physics/parallel.hpp): a team of workers
// that lives as long as the process and waits, spinning and then asleep, for the next loop.
//
// Why not OpenMP's regions: on this project's 2-core VM libgomp takes 2.8 us to start and end an
// empty region and 1.3 us for a barrier (README, Throughput: "Where the second core goes"), and a
// 4000-grain step on two threads is about 60 us and opens two regions with one barrier. A worker
// here sees a new loop by watching one word, and a barrier is one counter: well under a
// microsecond each between two cores. Nothing here decides what a thread computes (that is the
// blocks' job, parallel.hpp), so no result depends on the team.
//
// One loop at a time: a second caller (another std::thread, or a loop started from inside a
// loop) gets the whole loop on its own thread, as thread 0 of 1; every block is still done, by
// one thread, which gives the same bits.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace drumdem {

class ThreadTeam {
 public:
  // The process's team (its workers start at the first loop that asks for more than one thread).
  static ThreadTeam& shared();

  // Runs body(thread, threads) on `threads` threads, the caller as thread 0, and returns once
  // every one has returned. The team may give fewer than asked (threads is then what it gave):
  // one loop at a time, and never more than OMP_THREAD_LIMIT allows.
  template <class Body>
  void run(int threads, Body&& body) {
    if (threads <= 1 || in_a_loop) return body(0, 1);
    std::unique_lock<std::mutex> mine(running_, std::try_to_lock);
    if (!mine.owns_lock() || (threads = workers_for(threads)) <= 1) return body(0, 1);
    using Task = std::remove_reference_t<Body>;
    start_and_join(&body, [](void* task, int thread, int team) { (*static_cast<Task*>(task))(thread, team); });
  }

  // Inside run's body, called by every one of its `threads`: waits until all have reached it
  // (nothing to wait for on one thread).
  void barrier(int threads);

  ~ThreadTeam();

 private:
  ThreadTeam() = default;
  int workers_for(int threads);  // starts or stops workers so that the team has `threads`; returns it
  // noexcept: a body that throws ends the process, on the caller's thread as on a worker's (as
  // an exception leaving an OpenMP region does), rather than leave a worker inside the loop.
  void start_and_join(void* task, void (*call)(void*, int, int)) noexcept;
  void work(int thread, std::uint32_t loops_seen);

  // A word that threads wait on for a change: spin first (the next loop is usually microseconds
  // away), then sleep on a futex (a run writing a frame may be away for seconds).
  struct Signal {
    std::atomic<std::uint32_t> value{0};
    std::atomic<int> sleepers{0};
    void advance();
    void await_change(std::uint32_t from, int spins);
  };

  std::mutex running_;
  std::vector<std::thread> workers_;
  int team_ = 1;  // threads of the current loop, the caller included
  int spins_ = 0;
  void* task_ = nullptr;
  void (*call_)(void*, int, int) = nullptr;
  bool stopping_ = false;
  Signal start_;                       // advanced once per loop
  std::atomic<int> finished_{0};       // workers done with the current loop
  Signal done_;                        // advanced by the last worker to finish a loop
  std::atomic<int> arrived_{0};        // threads at the current barrier
  Signal barrier_;                     // advanced each time every thread has arrived
  static thread_local bool in_a_loop;  // this thread is running a loop's body
};

}  // namespace drumdem
