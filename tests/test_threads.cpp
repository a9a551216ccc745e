// The threaded kernel changes the wall time only: the thesis drum's frames and checkpoint, and
// every scheme's state, are the same bits on 1, 2 and 3 threads (3 on this 2-core machine: more
// threads than cores, and blocks of unequal size).
#include <boost/test/unit_test.hpp>

#include "run_comparison.hpp"
#include "small_drum_pile.hpp"
#include "small_drum_steps.hpp"

#include "integrators/integrators.hpp"
#include "integrators/settling.hpp"
#include "integrators/simulation.hpp"
#include "io/checkpoint.hpp"
#include "physics/block_shares.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/neighbour_list.hpp"
#include "physics/parallel.hpp"
#include "physics/thread_team.hpp"
#include "scene/initial_state.hpp"
#include "test_support.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>
#include <utility>

namespace {

// The 4000-grain thesis drum from its fill: 0.04 s of settling, then 0.05 s of rotation with a
// frame every 0.01 s (18000 steps): about 7100 grain pairs touch at t = 0 and 6300 at the end,
// 100 grains the wall, every pass of the kernel on its threads (4000 grains is above
// parallel_grains).
fs::path thesis_run(const std::string& scene, const std::string& sets, int threads, const std::string& name) {
  const fs::path dir = scratch(name + "-" + std::to_string(threads) + "-threads");
  const Result r =
      run_drumdem("run " + std::string(DRUMDEM_SOURCE_DIR) + "/scenes/" + scene + " --out " + dir.string() +
                  " --set fill.settle=0.04 --set run.duration=0.05 --set run.fps=100 --set run.transient=0 " + sets +
                  " --threads " + std::to_string(threads) + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  BOOST_TEST(manifest(dir)["threads"] == threads);
  return dir;
}

// The final checkpoint's every byte but its wall time: grains, carried accelerations, the contacts'
// springs, the largest overlap.
std::string state_in(const fs::path& run) {
  drumdem::Checkpoint c = drumdem::read_checkpoint(drumdem::checkpoint_path(run));
  c.wall_seconds = 0;
  return drumdem::checkpoint_bytes(c);
}

void expect_thread_count_invisible(const std::string& scene, const std::string& sets, const std::string& name) {
  const fs::path one = thesis_run(scene, sets, 1, name);
  for (const int threads : {2, 3}) {
    const fs::path many = thesis_run(scene, sets, threads, name);
    expect_same_run(one, many, 6);
    BOOST_TEST(state_in(one) == state_in(many), threads << " threads");
  }
}

// The 200-grain small drum, settled for 0.05 s (serial), then each scheme for 0.005 s from it on
// `threads` threads with every loop sent through the threaded passes (parallel_grains = 1).
drumdem::Grains small_drum_after(const std::string& scheme, const std::vector<drumdem::Override>& law, int threads) {
  using namespace drumdem;
  Grains g = settled_small_drum(law, "0.05", "100").second;
  std::vector<Override> sets = law;
  sets.push_back({"run.duration", "0.005"});
  sets.push_back({"integrator.scheme", scheme});
  sets.push_back({"run.sort_every", "7"});  // re-sorted 142 times between the threaded passes
  const Scene scene = load_scene_from_string(small_drum_scene("0.005", "1000"), sets);
  const std::size_t threshold = parallel_grains;
  parallel_grains = 1;
  use_threads(threads);
  NoFrames none;
  const SimulationReport report = simulate(scene, g, none);
  parallel_grains = threshold;
  use_threads(1);
  BOOST_TEST_REQUIRE(!report.fault);
  return g;
}

bool same_bits(const drumdem::Grains& a, const drumdem::Grains& b) {
  return a.x == b.x && a.y == b.y && a.vx == b.vx && a.vy == b.vy && a.omega == b.omega;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(threads)

BOOST_AUTO_TEST_CASE(static_friction_and_rolling_resistance_give_the_same_frames_and_history_on_1_2_and_3_threads,
                     *boost::unit_test::label("integration")) {
  expect_thread_count_invisible("thesis-drum.toml",
                                "--set contact.friction_model=cundall-strack --set rolling.friction=0.1 "
                                "--set contact.overlap_fault_fraction=0.3",
                                "static");
}

BOOST_AUTO_TEST_CASE(cohesion_with_slip_only_friction_gives_the_same_frames_on_1_2_and_3_threads,
                     *boost::unit_test::label("integration")) {
  expect_thread_count_invisible("thesis-drum-cohesive.toml", "", "cohesive");
}

// Every scheme, and each law: the few-grain cases of the verification catalogue never reach
// parallel_grains, so this sends a small drum through the threaded passes instead (blocks of
// 100 and of 66-67 grains; with history, the springs follow their pairs across the blocks).
BOOST_AUTO_TEST_CASE(every_scheme_gives_the_same_bits_on_1_2_and_3_threads_through_the_threaded_passes) {
  for (const auto& scheme : drumdem::integrator_names())
    for (const auto& law : thread_test_laws) {
      const drumdem::Grains one = small_drum_after(scheme, law, 1);
      for (const int threads : {2, 3})
        BOOST_TEST(same_bits(one, small_drum_after(scheme, law, threads)),
                   scheme << ", " << law[0].key << ", " << threads << " threads");
    }
}

// A scheme's updates before and after its force run inside the kernel's passes over the grains
// (compute_between): the same bits as the same updates run as loops of their own, on one thread
// and on blocks of threads, through neighbour-list rebuilds (the list's first build and each
// later one take different paths through the kernel's update). The check a step folds into its
// last pass sees each grain's final state, and every block's count is summed: it flags what a
// check of every grain after the step flags (about half the grains each step).
BOOST_AUTO_TEST_CASE_TEMPLATE(a_schemes_updates_fused_into_the_kernels_passes_give_the_bits_of_their_own_loops, Scheme,
                              alternatives_of<drumdem::AnyIntegrator>::type) {
  for (const auto& law : thread_test_laws)
    for (const int threads : {1, 2, 3}) {
      BOOST_TEST_CONTEXT(law[0].key << ", " << threads << " threads") {
        const StepsTaken unfused = small_drum_steps<Scheme>(law, false, threads);
        const StepsTaken fused = small_drum_steps<Scheme>(law, true, threads);
        BOOST_TEST(same_bits(unfused.grains, fused.grains));
        BOOST_TEST(fused.builds == unfused.builds);
        BOOST_TEST(fused.builds >= 3u, fused.builds << " builds");
        BOOST_TEST(fused.flagged == fused.flagged_now);
        BOOST_TEST(unfused.flagged == unfused.flagged_now);
        BOOST_TEST(fused.flagged > 400u * 200u / 4u);  // 200 grains, 400 steps, each a coin toss
        BOOST_TEST(fused.flagged < 400u * 200u * 3u / 4u);
      }
    }
}

// The kernel cuts its blocks from each thread's measured speed (physics/block_shares.hpp), so two
// runs of one scene on the same threads are cut differently: no bit may depend on the cut. Cuts
// far from even, which then follow the times through the list's rebuilds, against one thread.
BOOST_AUTO_TEST_CASE(a_cut_of_the_blocks_far_from_even_changes_no_bit) {
  using drumdem::PositionLeapfrog;
  const std::vector<std::pair<int, std::vector<double>>> cuts = {
      {2, {0.15, 0.85}}, {2, {0.85, 0.15}}, {3, {0.6, 0.1, 0.3}}};
  for (const auto& law : thread_test_laws) {
    const StepsTaken one = small_drum_steps<PositionLeapfrog>(law, true, 1);
    const StepsTaken even = small_drum_steps<PositionLeapfrog>(law, true, 2);
    for (const auto& [threads, shares] : cuts) {
      BOOST_TEST_CONTEXT(law[0].key << ", " << threads << " threads, first share " << shares[0]) {
        const StepsTaken cut = small_drum_steps<PositionLeapfrog>(law, true, threads, shares);
        BOOST_TEST(same_bits(one.grains, cut.grains));
        BOOST_TEST(cut.builds >= 3u, cut.builds << " builds");
        // The first block is cut from its share: smaller than the even cut's for a share under a
        // half, larger for one over (the cost is not spread evenly over the grains).
        BOOST_TEST_REQUIRE(cut.first_blocks.size() == static_cast<std::size_t>(threads));
        BOOST_TEST_REQUIRE(even.first_blocks.size() == 2u);
        BOOST_TEST((shares[0] < 0.5) == (cut.first_blocks[0].end < even.first_blocks[0].end),
                   cut.first_blocks[0].end << " grains in the first block, " << even.first_blocks[0].end
                                           << " in the even cut's");
        BOOST_TEST(cut.first_blocks[0].end != even.first_blocks[0].end);
      }
    }
  }
}

// The shares themselves: a block that took longer gets a smaller share, equal times leave them
// where they are, the same blocks timed over many steps (between two rebuilds of the list) pull
// the shares to the equal-time cut and not past it, and a time that cannot be a measurement
// changes nothing.
BOOST_AUTO_TEST_CASE(the_threads_shares_follow_their_blocks_times) {
  using drumdem::BlockShares;
  BlockShares s;
  s.reset(2);
  s.cut();
  const auto steps = [&](std::vector<double> seconds, int count) {
    for (int k = 0; k < count; ++k) s.follow_times(seconds);
  };
  steps({1e-5, 1e-5}, 50);
  BOOST_TEST(s.shares()[0] == 0.5, boost::test_tools::tolerance(1e-12));
  // Thread 1 runs at 0.8 of thread 0's speed: blocks cut at 0.5 and timed for 400 steps settle the
  // shares at 1/1.8 and 0.8/1.8, where those two threads take equal times.
  const std::vector<double> even = s.cut();
  steps({even[0] / 1.0, even[1] / 0.8}, 400);
  BOOST_TEST(s.shares()[0] == 1.0 / 1.8, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(s.shares()[1] == 0.8 / 1.8, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(s.shares()[0] + s.shares()[1] == 1.0, boost::test_tools::tolerance(1e-12));
  // Cut there, the two threads take equal times: nothing moves.
  const std::vector<double> settled = s.cut();
  steps({settled[0] / 1.0, settled[1] / 0.8}, 100);
  BOOST_TEST(s.shares()[0] == settled[0], boost::test_tools::tolerance(1e-9));
  const std::vector<double> before = s.shares();
  steps({0.0, 1e-5}, 1);
  steps({std::nan(""), 1e-5}, 1);
  steps({1e-5, 1e-5, 1e-5}, 1);  // another number of blocks
  BOOST_TEST((s.shares() == before));
  // One step's preemption (a thread away for 4 ms in a 30-us block) moves the share by `follow`
  // of the way at most; a thread that stays slow keeps the floor (within the 0.3 % that the
  // shares' rescaling to a sum of 1 takes off it).
  s.reset(2);
  s.cut();
  s.follow_times({4e-3, 3e-5});
  BOOST_TEST(s.shares()[0] > 0.5 * (1.0 - BlockShares::follow) - 1e-12);
  steps({1.0, 1e-9}, 2000);
  BOOST_TEST(s.shares()[0] >= 0.99 * BlockShares::least_of_equal / 2.0);
  BOOST_TEST(s.shares()[0] < 1.01 * BlockShares::least_of_equal / 2.0);
}

// The test above would pass as well if compute_between always took its fallback: a ForceKernel
// must run the updates inside compute (the evaluation already counted), a kernel without the
// overload around it.
BOOST_AUTO_TEST_CASE(a_force_kernel_runs_the_updates_inside_its_evaluation_and_a_plain_kernel_around_it) {
  using namespace drumdem;
  const Scene scene = load_scene_from_string(small_drum_scene("0.05", "100"));
  Grains g = starting_grains(scene);
  with_force_kernel_among<SmallDrumLaw>(scene, [&](auto& kernel) {
    Accelerations acc;
    std::uint64_t before_saw = 99, after_saw = 99;
    const auto before = [&](std::size_t) { before_saw = kernel.evaluations(); };
    const auto after = [&](std::size_t) { after_saw = kernel.evaluations(); };
    compute_between(kernel, g, Evaluation::trial(0.0), acc, before, after);
    BOOST_TEST(before_saw == 1u);
    BOOST_TEST(after_saw == 1u);
    UnfusedKernel<std::decay_t<decltype(kernel)>> unfused{kernel};
    compute_between(unfused, g, Evaluation::trial(0.0), acc, before, after);
    BOOST_TEST(before_saw == 1u);
    BOOST_TEST(after_saw == 2u);
    return 0;
  });
}

// The update before the force runs in the list's displacement test, ahead of that test: a grain it
// moves past half the skin rebuilds the list in the same call, not one step later.
BOOST_AUTO_TEST_CASE(the_list_tests_each_grain_after_the_update_before_the_force_has_moved_it) {
  using namespace drumdem;
  const Scene scene = load_scene_from_string(small_drum_scene("0.05", "100"));
  Grains g = starting_grains(scene);
  const double r = *std::max_element(g.radius.begin(), g.radius.end());
  const double skin = 0.2 * r;
  const Box box{-0.05, -0.05, 0.05, 0.05};
  NeighbourList list;
  std::size_t updated = 0;
  const auto nudge = [&](double dx) {
    return [&g, &updated, dx](std::size_t i) {
      ++updated;
      if (i == 7) g.x[i] += dx;
    };
  };
  BOOST_TEST(list.update(
      g, 0.0, r, skin, [&] { return box; }, nudge(0.0)));  // the first build
  BOOST_TEST(updated == g.size());
  BOOST_TEST(!list.update(
      g, 0.0, r, skin, [&] { return box; }, nudge(0.4 * skin)));
  BOOST_TEST(list.update(
      g, 0.0, r, skin, [&] { return box; }, nudge(0.2 * skin)));  // 0.6 skin from the build
  BOOST_TEST(updated == 3 * g.size());
  BOOST_TEST(list.builds() == 2u);
}

// The bit-identity tests above would pass as well if the helpers never threaded at all: these
// check that each one runs on the threads it is given, and in_block_passes's barrier: every
// block's second pass sees every block's first (TSan checks the same barrier for races).
BOOST_AUTO_TEST_CASE(the_parallel_helpers_spread_their_work_over_the_threads_they_are_given) {
  using namespace drumdem;
  const std::size_t n = 4 * parallel_grains;
  use_threads(2);
  // The loops are `omp simd`, in which no OpenMP routine may be called: the threads are told
  // apart by their std::thread ids instead of omp_get_thread_num().
  const auto threads_in = [](const std::vector<std::thread::id>& ran_on) {
    return std::set<std::thread::id>(ran_on.begin(), ran_on.end());
  };
  std::vector<std::thread::id> ran_on(n);
  for_each_grain(n, [&](std::size_t i) { ran_on[i] = std::this_thread::get_id(); });
  BOOST_TEST(threads_in(ran_on).size() == 2u);
  BOOST_TEST(!threads_in(ran_on).contains(std::thread::id{}));  // every grain was visited
  std::vector<std::thread::id> counted_on(n);
  BOOST_TEST(count_grains(n, [&](std::size_t i) {
               counted_on[i] = std::this_thread::get_id();
               return i % 3 == 0;
             }) == (n + 2) / 3);
  BOOST_TEST(threads_in(counted_on).size() == 2u);
  BOOST_TEST(!threads_in(counted_on).contains(std::thread::id{}));
  BOOST_TEST(team_size(n) == 2);
  BOOST_TEST(team_size(parallel_grains - 1) == 1);  // too few grains to repay a team

  const std::vector<Block> blocks = {{0, 10}, {10, 20}, {20, 30}, {30, 40}};
  std::vector<std::thread::id> first_on(blocks.size()), second_on(blocks.size());
  std::vector<int> firsts_seen(blocks.size(), 0);
  std::vector<std::atomic<int>> first_done(blocks.size());
  in_block_passes(
      2, blocks,
      [&](const Block&, std::size_t k) {
        // Long enough that a thread without the barrier would reach its second pass first.
        std::this_thread::sleep_for(std::chrono::milliseconds(20 * static_cast<int>(k % 2 == 0)));
        first_on[k] = std::this_thread::get_id();
        first_done[k].store(1, std::memory_order_relaxed);
      },
      [&](const Block&, std::size_t k) {
        second_on[k] = std::this_thread::get_id();
        for (const auto& done : first_done) firsts_seen[k] += done.load(std::memory_order_relaxed);
      });
  use_threads(1);
  // Two threads, two blocks each, the caller's among them, and each block's two passes on one.
  BOOST_TEST(threads_in(first_on).size() == 2u);
  BOOST_TEST(std::count(first_on.begin(), first_on.end(), std::this_thread::get_id()) == 2);
  BOOST_TEST((first_on == second_on));
  for (std::size_t k = 0; k < blocks.size(); ++k) BOOST_TEST(firsts_seen[k] == 4, "block " << k);
}

// The team behind those helpers (physics/thread_team.hpp): each loop runs its body once on each
// thread it reports, the caller as thread 0; a loop started inside a loop, or by a second caller
// while one runs, is done whole by its caller alone; the team follows a change of thread count;
// and workers that have gone to sleep (after 0.2 s without a loop) wake for the next one. A
// worker never woken would hang the loop: a watchdog then ends the test at once (ctest would wait
// 25 minutes).
BOOST_AUTO_TEST_CASE(the_thread_team_runs_each_thread_once_and_wakes_its_sleeping_workers) {
  using namespace drumdem;
  std::mutex watched;
  std::condition_variable finished;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock<std::mutex> lock(watched);
    if (!finished.wait_for(lock, std::chrono::seconds(60), [&] { return done; })) {
      // _Exit, not abort: Boost.Test catches SIGABRT and goes on to exit normally, where the
      // team's destructor would wait for the same sleeping worker.
      std::fprintf(stderr, "the thread team's test: no progress in 60 s (a worker never woken?)\n");
      std::_Exit(EXIT_FAILURE);
    }
  });
  ThreadTeam& team = ThreadTeam::shared();
  // Each loop's calls: (thread, threads) with their std::thread ids.
  struct Call {
    int thread, threads;
    std::thread::id on;
  };
  const auto one_loop = [&](int asked) {
    std::vector<Call> calls(16, Call{-1, -1, {}});
    std::atomic<int> count{0};
    team.run(asked, [&](int thread, int threads) {
      calls[static_cast<std::size_t>(thread)] = {thread, threads, std::this_thread::get_id()};
      count.fetch_add(1);
    });
    calls.resize(static_cast<std::size_t>(count.load()));
    return calls;
  };
  const auto expect_a_full_team = [&](const std::vector<Call>& calls, int threads, const std::string& what) {
    BOOST_TEST_REQUIRE(calls.size() == static_cast<std::size_t>(threads), what);
    std::set<std::thread::id> ids;
    for (std::size_t t = 0; t < calls.size(); ++t) {
      BOOST_TEST(calls[t].thread == static_cast<int>(t), what);
      BOOST_TEST(calls[t].threads == threads, what);
      ids.insert(calls[t].on);
    }
    BOOST_TEST(ids.size() == calls.size(), what << ": each call on a thread of its own");
    BOOST_TEST((calls[0].on == std::this_thread::get_id()), what << ": thread 0 is the caller");
  };
  for (const int threads : {2, 3, 2, 1}) expect_a_full_team(one_loop(threads), threads, std::to_string(threads));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // every worker asleep
  expect_a_full_team(one_loop(2), 2, "after a sleep");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::vector<Call> inner;
  team.run(2, [&](int thread, int) {
    if (thread != 0) return;
    team.run(2, [&](int t, int threads) { inner.push_back({t, threads, std::this_thread::get_id()}); });
  });
  expect_a_full_team(inner, 1, "a loop inside a loop");

  // Two callers at once, 2000 loops each: every loop complete, on however many threads it got.
  std::atomic<int> incomplete{0}, shared_loops{0};
  const auto caller = [&] {
    for (int loop = 0; loop < 2000; ++loop) {
      std::atomic<int> calls{0};
      int given = 0;
      team.run(2, [&](int thread, int threads) {
        if (thread == 0) given = threads;
        calls.fetch_add(1);
      });
      if (calls.load() != given) incomplete.fetch_add(1);
      if (given == 2) shared_loops.fetch_add(1);
    }
  };
  std::thread other(caller);
  caller();
  other.join();
  BOOST_TEST(incomplete.load() == 0);
  BOOST_TEST(shared_loops.load() > 0);  // the team did run some of them
  {
    std::lock_guard<std::mutex> lock(watched);
    done = true;
  }
  finished.notify_one();
  watchdog.join();
}

// OpenMP may give the kernel fewer threads than it asks for; the blocks it planned for the
// others must still be done (OMP_THREAD_LIMIT caps every team at one thread here, and
// DRUMDEM_PARALLEL_GRAINS=1 sends the 200-grain drum through the threaded passes).
BOOST_AUTO_TEST_CASE(fewer_threads_than_asked_still_give_the_same_frames, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("threads-small-drum", small_drum_scene("0.1", "50"));
  const fs::path one = scratch("limit-one"), capped = scratch("limit-capped");
  const std::string run = " --quiet --no-snapshot --no-paraview";
  BOOST_TEST_REQUIRE(run_drumdem("run " + scene.string() + " --out " + one.string() + " --threads 1" + run).status ==
                     0);
  const Result r = shell("DRUMDEM_PARALLEL_GRAINS=1 OMP_THREAD_LIMIT=1 \"$DRUMDEM\" run " + scene.string() + " --out " +
                         capped.string() + " --threads 3" + run);
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(one / "frames")) {
    BOOST_TEST(slurp(entry.path()) == slurp(capped / "frames" / entry.path().filename()), entry.path().filename());
    ++frames;
  }
  BOOST_TEST(frames == 6 + 1);  // frames 0..5 and index.csv
}

// A run that faults on threads names the same step, grains and overlap as on one: the per-thread
// first faults and largest overlaps are merged in the order the one-thread walk meets them. The
// small drum made too soft (k_n = 2 N/m) overlaps past the fault fraction within 0.05 s.
BOOST_AUTO_TEST_CASE(a_fault_on_threads_names_what_it_names_on_one, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("threads-soft-drum", small_drum_scene("0.2", "50"));
  const std::string run =
      " --set contact.stiffness=2 --set contact.friction_model=cundall-strack --quiet --no-snapshot --no-paraview";
  const fs::path one = scratch("fault-one");
  const Result first = run_drumdem("run " + scene.string() + " --out " + one.string() + " --threads 1" + run);
  BOOST_TEST_REQUIRE(first.status == 3, first.output);
  for (const int threads : {2, 3}) {
    const fs::path many = scratch("fault-" + std::to_string(threads));
    const Result r = shell("DRUMDEM_PARALLEL_GRAINS=1 \"$DRUMDEM\" run " + scene.string() + " --out " + many.string() +
                           " --threads " + std::to_string(threads) + run);
    BOOST_TEST_REQUIRE(r.status == 3, r.output);
    BOOST_TEST(manifest(one)["fault"].dump() == manifest(many)["fault"].dump(), threads << " threads");
    BOOST_TEST(manifest(one)["largest_overlap"].dump() == manifest(many)["largest_overlap"].dump());
    BOOST_TEST(manifest(one)["steps"] == manifest(many)["steps"]);
  }
}

BOOST_AUTO_TEST_SUITE_END()
