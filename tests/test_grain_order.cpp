// The grains' order in memory is invisible: a run re-sorts its grains into cell order every
// run.sort_every steps (core/grain_order.hpp), and what it computes, writes and names does not
// depend on the order it keeps them in, except for the order forces are summed in (roundoff).
#include <boost/test/unit_test.hpp>

#include "run_comparison.hpp"
#include "small_drum_pile.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/grain_order.hpp"
#include "integrators/integrators.hpp"
#include "integrators/settling.hpp"
#include "integrators/simulation.hpp"
#include "io/checkpoint.hpp"
#include "scene/initial_state.hpp"

namespace {

using namespace drumdem;

// Keeps the last frame it is handed (frames come in id order).
struct LastFrame : SimulationObserver {
  Grains last;
  void frame(const Grains& g, int, double) override { last = g; }
};

GrainOrder shuffled_order(std::size_t n, unsigned seed) {
  GrainOrder order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(seed));
  return order;
}

double largest_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(grain_order)

// Nine grains on a 3 x 3 lattice of 1-m cells over [0, 3]^2, listed column by column: cell
// order is row by row, bottom row first, west to east; two grains in one cell keep their order.
BOOST_AUTO_TEST_CASE(cell_order_goes_row_by_row_and_keeps_the_order_within_a_cell) {
  Grains g;
  for (int cx = 0; cx < 3; ++cx)
    for (int cy = 0; cy < 3; ++cy) g.add(cx + 0.5, cy + 0.5, 0, 0, 0, 0.1, 1, 0.5);
  g.add(0.7, 0.2, 0, 0, 0, 0.1, 1, 0.5);  // a second grain in the south-west cell
  const GrainOrder order = cell_order(g, 1.0, Box{0, 0, 3, 3});
  BOOST_TEST(order == GrainOrder({0, 9, 3, 6, 1, 4, 7, 2, 5, 8}), boost::test_tools::per_element());
  Grains sorted = g;
  reorder(sorted, order);
  BOOST_TEST(sorted.id == std::vector<int>({0, 9, 3, 6, 1, 4, 7, 2, 5, 8}), boost::test_tools::per_element());
  BOOST_TEST(sorted.x[1] == 0.7);
  BOOST_TEST(is_identity(cell_order(sorted, 1.0, Box{0, 0, 3, 3})));  // sorted grains stay put
  Grains copy;
  const Grains& back = in_id_order(sorted, copy);
  BOOST_TEST(back.x == g.x, boost::test_tools::per_element());
  BOOST_TEST(back.id == g.id, boost::test_tools::per_element());
  BOOST_TEST(&in_id_order(g, copy) == &g);  // already in id order: no copy
}

BOOST_AUTO_TEST_CASE(ids_that_are_not_a_permutation_are_told_apart) {
  BOOST_TEST(ids_are_a_permutation({2, 0, 1}));
  BOOST_TEST(!ids_are_a_permutation({0, 0, 1}));
  BOOST_TEST(!ids_are_a_permutation({0, 3, 1}));
  BOOST_TEST(!ids_are_a_permutation({-1, 0, 1}));
}

// A settled pile of the small drum with static friction and rolling resistance (both carry
// springs), shuffled into a random memory order and run for 1 ms (200 steps) re-sorting every 7
// steps, against the same pile in id order never re-sorted. The first sort moves the springs of
// the shuffled pairs to their new places, about half of them with their two grains exchanged.
// What may remain is roundoff from the order of the sums: measured 0 m on positions, 1.4e-17 m/s
// on velocities and 1.8e-14 rad/s on spins (the shuffled pile never re-sorted differs from the
// pile in id order by as much: 0, 1.4e-17 and 2.0e-14). A rolling moment not turned round with
// its exchanged pair moves them by 3.8e-9 m, 1.1e-5 m/s and 0.06 rad/s; a tangential spring
// turned round, by 1.8e-7 m, 4.6e-4 m/s and 1.3 rad/s. The bounds: 1e-15 m, 1e-14 m/s and 1e-11
// rad/s (500 times the roundoff measured, a million times below a wrong history's effect).
BOOST_AUTO_TEST_CASE(a_shuffled_pile_re_sorted_every_7_steps_runs_as_the_pile_in_id_order) {
  const std::vector<Override> law = {{"contact.friction_model", "cundall-strack"}, {"rolling.friction", "0.1"}};
  std::vector<Override> settle = law;
  settle.push_back({"run.sort_every", "0"});
  const Grains pile = settled_small_drum(settle, "0.1", "10").second;

  std::vector<Override> plain = law, sorting = law;
  plain.push_back({"run.sort_every", "0"});
  sorting.push_back({"run.sort_every", "7"});
  LastFrame in_id_order_run, shuffled_run;
  Grains a = pile;
  const SimulationReport ra =
      simulate(load_scene_from_string(small_drum_scene("0.001", "1000"), plain), a, in_id_order_run);
  Grains b = pile;
  reorder(b, shuffled_order(b.size(), 11));
  const SimulationReport rb =
      simulate(load_scene_from_string(small_drum_scene("0.001", "1000"), sorting), b, shuffled_run);
  BOOST_TEST_REQUIRE(!ra.fault);
  BOOST_TEST_REQUIRE(!rb.fault);
  BOOST_TEST(ra.grain_sorts == 0u);
  BOOST_TEST(rb.grain_sorts >= 1u);  // the first sort undoes the shuffle
  BOOST_TEST_MESSAGE(rb.grain_sorts << " of 28 sorts moved grains");
  // The grains come back in id order, and so did every frame.
  BOOST_TEST(b.id == a.id, boost::test_tools::per_element());
  BOOST_TEST(shuffled_run.last.id == a.id, boost::test_tools::per_element());
  BOOST_TEST(shuffled_run.last.x == b.x);  // the last frame (t = 1 ms) is the end state
  const double dx = std::max(largest_difference(a.x, b.x), largest_difference(a.y, b.y));
  const double dv = std::max(largest_difference(a.vx, b.vx), largest_difference(a.vy, b.vy));
  const double dw = largest_difference(a.omega, b.omega);
  BOOST_TEST_MESSAGE("largest differences: " << dx << " m, " << dv << " m/s, " << dw << " rad/s");
  BOOST_TEST(dx < 1e-15);
  BOOST_TEST(dv < 1e-14);
  BOOST_TEST(dw < 1e-11);
}

// Every scheme's carried accelerations follow the grains through a re-sort: the time loop reorders
// them with the grains (integrators/simulation.cpp). Velocity leapfrog and the two predicted
// leapfrogs read them in their next step, so a re-sort that left them behind would hand each grain
// another grain's acceleration; Euler, the trapezoid and position leapfrog recompute them before
// reading them (for those three this is the re-sort test above with slip-only friction). The same
// shuffled pile re-sorted every 7 steps against the pile in id order, 1 ms, slip-only friction.
// Measured (2026-12-25): at most 3.5e-18 m, 2.3e-14 m/s and 2.0e-11 rad/s (velocity leapfrog; the
// other five 6e-20 to 4e-19 m, 1e-17 to 4e-15 m/s, 2e-14 to 3e-12 rad/s). The shuffled pile never
// re-sorted is printed beside as the floor of the sums' order. Velocity leapfrog's re-sorted
// difference is 1000 times that floor here, but it is the same for six shuffles (every shuffle is
// put into the same cell order at step 7), while the floor moves with the shuffle, from 1.4e-17 to
// 8.4e-16 m/s; and the differences come in a few fixed sizes (the trapezoid's are 3.7e-15 or
// 2.6e-14 m/s, re-sorted or not, by shuffle): which points to roundoff deciding one threshold (a
// contact's onset or friction's switch; not traced to its pair), not an error the re-sort adds.
// Checked (2026-12-25, a variant not kept): the pile put in its step-0 cell order and never
// re-sorted is as far from id order (velocity leapfrog 2.2e-14 m/s, 2.0e-11 rad/s), and the same
// cell-ordered pile re-sorted every 7 steps (8 re-sorts that moved grains) is at most 7e-18 m/s and 7e-15
// rad/s from it for every scheme: the difference is cell order's sums against id order's. A
// carried acceleration left in the old order moves them by 3e-7 m, 1e-3 m/s and 3 rad/s (the
// mutation carried-not-reordered-with-the-grains). The bounds: 1e-15 m, 1e-12 m/s and 1e-9 rad/s,
// about 40 times the largest measured.
BOOST_AUTO_TEST_CASE_TEMPLATE(every_scheme_carries_its_accelerations_through_a_re_sort, Scheme,
                              alternatives_of<AnyIntegrator>::type) {
  const Grains pile = settled_small_drum({{"run.sort_every", "0"}}, "0.1", "10").second;
  const std::vector<Override> plain = {{"integrator.scheme", Scheme::name}, {"run.sort_every", "0"}};
  const std::vector<Override> sorting = {{"integrator.scheme", Scheme::name}, {"run.sort_every", "7"}};
  NoFrames none;
  Grains a = pile;
  const SimulationReport ra = simulate(load_scene_from_string(small_drum_scene("0.001", "1000"), plain), a, none);
  Grains b = pile;
  reorder(b, shuffled_order(b.size(), 11));
  const SimulationReport rb = simulate(load_scene_from_string(small_drum_scene("0.001", "1000"), sorting), b, none);
  // The roundoff floor: the shuffled pile never re-sorted, back in id order.
  Grains c = pile;
  reorder(c, shuffled_order(c.size(), 11));
  const SimulationReport rc = simulate(load_scene_from_string(small_drum_scene("0.001", "1000"), plain), c, none);
  BOOST_TEST_REQUIRE(!ra.fault);
  BOOST_TEST_REQUIRE(!rb.fault);
  BOOST_TEST_REQUIRE(!rc.fault);
  BOOST_TEST(rb.grain_sorts >= 1u);
  BOOST_TEST(b.id == a.id, boost::test_tools::per_element());
  const double dx = std::max(largest_difference(a.x, b.x), largest_difference(a.y, b.y));
  const double dv = std::max(largest_difference(a.vx, b.vx), largest_difference(a.vy, b.vy));
  const double dw = largest_difference(a.omega, b.omega);
  BOOST_TEST_MESSAGE(Scheme::name << ": largest differences " << dx << " m, " << dv << " m/s, " << dw
                                  << " rad/s; never re-sorted " << largest_difference(a.x, c.x) << " m, "
                                  << largest_difference(a.vx, c.vx) << " m/s, " << largest_difference(a.omega, c.omega)
                                  << " rad/s");
  BOOST_TEST(dx < 1e-15);
  BOOST_TEST(dv < 1e-12);
  BOOST_TEST(dw < 1e-9);
}

// A checkpoint keeps the memory order (the ids beside the grains) and refuses ids that are not
// a permutation.
BOOST_AUTO_TEST_CASE(the_checkpoint_keeps_the_grains_memory_order_and_refuses_forged_ids) {
  Checkpoint c;
  c.scene_toml = "name = \"x\"";
  c.scheme = "position-leapfrog";
  for (int k = 0; k < 4; ++k) c.grains.add(0.1 * k, 0, 0, 0, 0, 5e-4, 4e-6, 0.5);
  reorder(c.grains, GrainOrder{2, 0, 3, 1});
  const fs::path dir = scratch("ordered-checkpoint");
  fs::create_directories(dir);
  const fs::path file = dir / "checkpoint.bin";
  write_checkpoint(file, c);
  const Checkpoint back = read_checkpoint(file);
  BOOST_TEST(back.grains.id == std::vector<int>({2, 0, 3, 1}), boost::test_tools::per_element());
  BOOST_TEST(back.grains.x == c.grains.x, boost::test_tools::per_element());

  for (const std::vector<int>& ids : {std::vector<int>{2, 0, 2, 1}, std::vector<int>{0, 1, 2, 7}}) {
    Checkpoint forged = c;
    forged.grains.id = ids;
    write_checkpoint(file, forged);
    try {
      read_checkpoint(file);
      BOOST_ERROR("a checkpoint with the ids " << ids[0] << ids[1] << ids[2] << ids[3] << " was read");
    } catch (const CheckpointError& e) {
      BOOST_TEST(contains(e.what(), "has grain ids that are not 0 to 3, each once"), e.what());
    }
  }
}

// A fault names grains by id whatever order they are kept in, in the small drum's fill in id
// order and shuffled: grain 123 put across the drum wall (the kernel's wall fault), grain 40 put
// onto grain 77 (a pair fault), grains 150, 30, 90, 12 and 177 given a NaN velocity (the time
// loop's state check, which names the smallest id among the grains gone bad in that step: 12),
// and the fill's highest grain sent up so fast that one step takes it through the wall (the same
// check: it left the drum, its half-step position, where position leapfrog evaluates the forces,
// touching nothing).
BOOST_AUTO_TEST_CASE(a_fault_names_the_same_grains_whatever_their_memory_order) {
  const Scene scene = load_scene_from_string(small_drum_scene("0.001", "1000"));
  for (const int fault : {0, 1, 2, 3}) {
    Grains fill = initial_grains(scene);
    const std::size_t top = static_cast<std::size_t>(std::max_element(fill.y.begin(), fill.y.end()) - fill.y.begin());
    if (fault == 0) {
      fill.x[123] = 0.012;  // the drum's radius
    } else if (fault == 1) {
      fill.x[40] = fill.x[77] + 0.05 * fill.radius[77];
      fill.y[40] = fill.y[77];
    } else if (fault == 2) {
      for (const int k : {150, 30, 90, 12, 177}) fill.vx[k] = std::nan("");
    } else {
      const double drum = scene.drum->radius, travel = 1.5 * (drum - fill.y[top]);
      fill.vy[top] = travel / scene.integrator.dt;
      const double half_y = fill.y[top] + travel / 2;
      const double widest = *std::max_element(fill.radius.begin(), fill.radius.end());
      BOOST_TEST_REQUIRE(std::hypot(fill.x[top], half_y) < drum - fill.radius[top]);
      for (std::size_t j = 0; j < fill.size(); ++j)
        if (j != top) BOOST_TEST_REQUIRE(std::hypot(fill.x[top] - fill.x[j], half_y - fill.y[j]) > 2 * widest);
    }
    NoFrames none;
    Grains in_order = fill, shuffled = fill;
    reorder(shuffled, shuffled_order(shuffled.size(), 5));
    const SimulationReport a = simulate(scene, in_order, none);
    const SimulationReport b = simulate(scene, shuffled, none);
    BOOST_TEST_REQUIRE(a.fault.has_value());
    BOOST_TEST_REQUIRE(b.fault.has_value());
    BOOST_TEST_CONTEXT(b.fault->what) {
      BOOST_TEST(a.fault->grain == b.fault->grain);
      BOOST_TEST(std::min(a.fault->grain, a.fault->partner) == std::min(b.fault->grain, b.fault->partner));
      BOOST_TEST(std::max(a.fault->grain, a.fault->partner) == std::max(b.fault->grain, b.fault->partner));
      if (fault == 0) BOOST_TEST(contains(b.fault->what, "grain 123 overlaps the drum wall"));
      if (fault == 1)
        BOOST_TEST(
            (std::min(b.fault->grain, b.fault->partner) == 40 && std::max(b.fault->grain, b.fault->partner) == 77));
      if (fault == 2) BOOST_TEST(contains(b.fault->what, "grain 12 has a non-finite state"));
      if (fault == 3) {
        BOOST_TEST(b.fault->grain == static_cast<int>(top));
        BOOST_TEST(b.fault->step == 1u);
        BOOST_TEST(contains(b.fault->what, "grain " + std::to_string(top) + " left the drum"));
      }
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
