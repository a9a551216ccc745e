// The force kernel: contact detection against brute force, the third law and momentum for
// every integrator, the friction torque, the drum wall, and the neighbour-list invariants.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "core/grain_order.hpp"
#include "integrators/integrators.hpp"
#include "integrators/scene_stepper.hpp"
#include "integrators/simulation.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/parallel.hpp"
#include "scene/initial_state.hpp"
#include "test_support.hpp"

using namespace drumdem;

namespace {

// The laws these tests compile their kernels for (OnlyLaws, physics/kernel_factory.hpp): each of a
// dashpot, slip-only friction and cohesion, off and on (third_law_holds_for_every_effect), and
// static friction with a dashpot.
using KernelTestLaws = OnlyLaws<
    ContactLaw<NoDamping, Frictionless, NoCohesion>, ContactLaw<NoDamping, Frictionless, QuadraticWellCohesion>,
    ContactLaw<NoDamping, CoulombSlipFriction, NoCohesion>,
    ContactLaw<NoDamping, CoulombSlipFriction, QuadraticWellCohesion>,
    ContactLaw<LinearDashpot, Frictionless, NoCohesion>, ContactLaw<LinearDashpot, Frictionless, QuadraticWellCohesion>,
    laws::Thesis, laws::ThesisCohesive, laws::StaticFriction>;

Scene pair_scene(double restitution, double friction, double bond) {
  Scene s;
  s.gravity = 0.0;
  s.contact.stiffness = 200.0;
  s.contact.restitution = restitution;
  s.contact.friction = friction;
  if (bond > 0) s.cohesion = {bond, 5e-4};
  s.integrator.dt = 2e-6;
  return s;
}

Grains random_grains(int n, double box, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  Grains g;
  for (int i = 0; i < n; ++i)
    g.add(box * u(), box * u(), u() - 0.5, u() - 0.5, 100 * (u() - 0.5), 5e-4 * (0.5 + u()), 4e-6 * (0.5 + u()), 0.5);
  return g;
}

std::set<std::pair<int, int>> brute_force_pairs(const Grains& g, double extra) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(g.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(g.size()); ++j) {
      const double d = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]);
      if (d < g.radius[i] + g.radius[j] + extra) out.insert({i, j});
    }
  return out;
}

double max_radius(const Grains& g) { return *std::max_element(g.radius.begin(), g.radius.end()); }

// The list's contacts_before(i), for every i, is the number of pairs (a, b), a < i, closer than
// R_a + R_b + reach (what the kernel weighs its blocks by).
bool contacts_before_agree(const NeighbourList& list, const Grains& g, double reach) {
  std::vector<std::size_t> before(g.size() + 1, 0);
  for (const auto& [a, b] : brute_force_pairs(g, reach)) ++before[static_cast<std::size_t>(a) + 1];
  for (std::size_t i = 0; i < g.size(); ++i) before[i + 1] += before[i];
  for (std::size_t i = 0; i <= g.size(); ++i)
    if (list.contacts_before(i) != before[i]) {
      BOOST_TEST_MESSAGE("contacts_before(" << i << ") = " << list.contacts_before(i) << ", brute force " << before[i]);
      return false;
    }
  return before.back() > 0;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(kernel)

BOOST_AUTO_TEST_CASE(cell_grid_finds_exactly_the_brute_force_pairs) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    for (double reach : {0.0, 5e-4}) {
      const Grains g = random_grains(600, 0.02, seed);
      CellGrid grid;
      grid.build(g.x.data(), g.y.data(), g.size(), 2 * max_radius(g) + reach, {0, 0, 0.02, 0.02});
      std::set<std::pair<int, int>> found;
      int visits = 0;
      grid.for_each_candidate_pair([&](int i, int j) {
        ++visits;
        const double d = std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]);
        if (d < g.radius[i] + g.radius[j] + reach) {
          const bool fresh = found.insert({std::min(i, j), std::max(i, j)}).second;
          BOOST_TEST(fresh);  // every pair is visited once
        }
      });
      const auto expected = brute_force_pairs(g, reach);
      BOOST_TEST(expected.size() > 100u);
      BOOST_TEST((found == expected));
      BOOST_TEST(visits < 600 * 599 / 2 / 4);  // and the grid does prune
    }
  }
}

BOOST_AUTO_TEST_CASE(neighbour_list_holds_every_pair_within_reach_plus_skin) {
  for (std::uint64_t seed : {5u, 6u}) {
    const Grains g = random_grains(500, 0.02, seed);
    NeighbourList list;
    const double reach = 5e-4, skin = 1e-4;
    list.update(g, reach, max_radius(g), skin, {0, 0, 0.02, 0.02});
    std::set<std::pair<int, int>> listed;
    int previous_i = -1, previous_j = -1;
    std::size_t next_slot = 0;
    list.for_each_pair([&](int i, int j, std::size_t slot) {
      BOOST_TEST(slot == next_slot++);  // slots number the list in the order it is visited
      BOOST_TEST(i < j);
      BOOST_TEST((i > previous_i || (i == previous_i && j > previous_j)));  // canonical order
      previous_i = i;
      previous_j = j;
      listed.insert({i, j});
    });
    BOOST_TEST((listed == brute_force_pairs(g, reach + skin)));
    BOOST_TEST(next_slot == list.pairs());
    BOOST_TEST(contacts_before_agree(list, g, reach));
    BOOST_TEST(list.grid().cell_side() >= 2 * max_radius(g) + reach + skin);
    // Not rebuilt until some grain has moved more than skin / 2.
    Grains moved = g;
    moved.x[7] += 0.49 * skin;
    BOOST_TEST(!list.update(moved, reach, max_radius(g), skin, {0, 0, 0.02, 0.02}));
    moved.x[7] += 0.02 * skin;
    for (std::size_t i = 0; i < moved.size(); i += 3) moved.y[i] += 0.3 * skin;  // other contacts now
    BOOST_TEST(list.update(moved, reach, max_radius(g), skin, {0, 0, 0.02, 0.02}));
    BOOST_TEST(contacts_before_agree(list, moved, reach));  // counted afresh, not on the last build's
  }
}

// The list's build splits the cell rows into bands, one per thread: the room made for each
// band's candidates must be what the band visits (a short count would overrun its buffer), and
// bands that partition the rows must visit every candidate once between them.
BOOST_AUTO_TEST_CASE(candidate_pairs_counts_what_each_band_of_rows_visits) {
  const Grains g = random_grains(600, 0.02, 3);
  CellGrid grid;
  grid.build(g.x.data(), g.y.data(), g.size(), 2 * max_radius(g) + 5e-4, {0, 0, 0.02, 0.02});
  const int rows = grid.cells_y();
  BOOST_TEST_REQUIRE(rows > 4);
  const auto visits = [&](int from, int to) {
    std::size_t count = 0;
    grid.for_each_candidate_pair_from_rows(from, to, [&](int, int) { ++count; });
    return count;
  };
  const std::size_t all = visits(0, rows);
  std::size_t every = 0;
  grid.for_each_candidate_pair([&](int, int) { ++every; });
  BOOST_TEST(all == every);
  for (int from = 0; from <= rows; ++from)
    for (int to = from; to <= rows; ++to) {
      BOOST_TEST(grid.candidate_pairs(from, to) == visits(from, to), "rows " << from << " to " << to);
      if (from == 0) BOOST_TEST(visits(0, to) + visits(to, rows) == all, "split at row " << to);
    }
}

// On threads the candidate search runs band by band: the list must still be the one-thread list,
// pair for pair and slot for slot, and hold exactly the brute-force pairs, for more threads than
// cores and for a grid of one cell row (every band but one empty).
BOOST_AUTO_TEST_CASE(the_list_built_on_threads_is_the_one_thread_list) {
  Grains square = random_grains(500, 0.02, 5);
  Grains strip = random_grains(500, 0.02, 6);
  for (double& y : strip.y) y *= 0.05;  // 0 .. 1 mm: one row of cells
  const double reach = 5e-4, skin = 1e-4;
  const std::size_t threshold = parallel_grains;
  // A plain pair, not a structured binding: clang before 16 refuses a lambda that captures one.
  for (const auto& scene : {std::pair{square, Box{0, 0, 0.02, 0.02}}, std::pair{strip, Box{0, 0, 0.02, 1e-3}}}) {
    const Grains& g = scene.first;
    const Box& box = scene.second;
    const auto pairs_of = [&](int threads, int& rows) {
      use_threads(threads);
      parallel_grains = threads > 1 ? 1 : threshold;
      NeighbourList list;
      list.update(g, reach, max_radius(g), skin, box);
      parallel_grains = threshold;
      use_threads(1);
      rows = list.grid().cells_y();
      BOOST_TEST(contacts_before_agree(list, g, reach), threads << " threads");
      std::vector<std::pair<int, int>> out;
      list.for_each_pair([&](int i, int j, std::size_t slot) {
        BOOST_TEST(slot == out.size());
        out.emplace_back(i, j);
      });
      return out;
    };
    int rows = 0;
    const auto one = pairs_of(1, rows);
    const bool is_strip = box.y_max < 0.01;
    BOOST_TEST((is_strip ? rows == 1 : rows > 4), rows << " rows");
    const auto expected = brute_force_pairs(g, reach + skin);
    BOOST_TEST((std::set<std::pair<int, int>>(one.begin(), one.end()) == expected));
    BOOST_TEST(one.size() == expected.size());
#ifdef DRUMDEM_SANITIZED
    // Not 8 under ASan: libomp (LLVM 14) leaves 4320 bytes of its own thread bookkeeping unfreed
    // at exit once a process asks for more threads than cores, which LeakSanitizer reports (a
    // suppression of libomp.so would also hide a leak of ours inside any parallel region).
    const std::vector<int> thread_counts = {2, 3};
#else
    const std::vector<int> thread_counts = {2, 3, 8};
#endif
    for (const int threads : thread_counts) BOOST_TEST((pairs_of(threads, rows) == one), threads << " threads");
  }
}

// A kernel keeps its blocks of grains between list builds, and rebuilds them when the thread
// count changes: the same kernel on 3, then 2, then 3 threads without a rebuild between them
// gives the one-thread accelerations each time.
BOOST_AUTO_TEST_CASE(one_kernel_on_another_thread_count_between_builds_gives_the_same_bits) {
  const Grains g = random_grains(300, 0.01, 11);
  Scene s = pair_scene(0.5, 0.6, 10.0);
  s.grains.resize(1);
  s.grains[0].radius = max_radius(g);
  s.grains[0].mass = 4e-6;
  const std::size_t threshold = parallel_grains;
  const auto same = [](const Accelerations& a, const Accelerations& b) {
    return a.ax == b.ax && a.ay == b.ay && a.alpha == b.alpha;
  };
  with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
    Accelerations one, many;
    auto serial = kernel;
    serial.compute(g, Evaluation::trial(0.0), one);
    parallel_grains = 1;
    for (const int threads : {3, 2, 3, 2}) {
      use_threads(threads);
      kernel.compute(g, Evaluation::trial(0.0), many);
      BOOST_TEST(same(one, many), threads << " threads");
    }
    parallel_grains = threshold;
    use_threads(1);
    BOOST_TEST(kernel.neighbours().builds() == 1u);  // one build: the thread count alone changed
    return 0;
  });
}

// What a kernel that has evaluated `before` gives once the grains are re-sorted by `order`
// (grains_reordered), beside what a fresh kernel gives on the re-sorted grains: the dashpot
// scene of the pair tests, with the given friction model and skin (the kernel's own if none),
// on the threads in use.
struct AfterReSort {
  Accelerations kept, fresh;
  std::uint64_t builds = 0;  // of the kernel that was told of the re-sort
  std::size_t pairs_before = 0, pairs_after = 0;
};
AfterReSort after_re_sort(const Grains& before, const GrainOrder& order, FrictionModel model,
                          std::optional<double> skin_fraction = std::nullopt) {
  Grains after = before;
  reorder(after, order);
  Scene s = pair_scene(0.5, 0.6, 0.0);
  s.contact.friction_model = model;
  s.grains.resize(1);
  s.grains[0].radius = max_radius(before);
  s.grains[0].mass = 4e-6;
  AfterReSort out;
  with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
    auto settings = kernel.settings();
    if (skin_fraction) settings.skin_fraction = *skin_fraction;
    std::decay_t<decltype(kernel)> told(kernel.grain_law(), kernel.wall_law(), settings);
    auto fresh = told;
    Accelerations old_order;
    told.compute(before, Evaluation::trial(0.0), old_order);
    out.pairs_before = told.neighbours().pairs();
    told.grains_reordered(order);
    told.compute(after, Evaluation::trial(0.0), out.kept);
    fresh.compute(after, Evaluation::trial(0.0), out.fresh);
    out.builds = told.neighbours().builds();
    out.pairs_after = told.neighbours().pairs();
    return 0;
  });
  return out;
}

// A law with a dashpot reads each listed pair's m* and sqrt(m*) from what the kernel kept at
// the list's build. Re-sorting the grains rebuilds the list with as many pairs as before, but
// with other grains, of other masses, in most slots: the kernel that has evaluated the old order
// must then give, bit for bit, what a fresh kernel gives on the new one. For both dashpot laws
// (slip-only friction reads sqrt(m*) in the normal dashpot; static friction in its tangential
// one as well), on 1 and 2 threads.
BOOST_AUTO_TEST_CASE(the_pairs_masses_follow_the_grains_when_they_are_re_sorted) {
  const Grains before = random_grains(300, 0.01, 12);
  GrainOrder reversed(before.size());
  for (std::size_t k = 0; k < reversed.size(); ++k) reversed[k] = static_cast<int>(before.size() - 1 - k);
  const std::size_t threshold = parallel_grains;
  parallel_grains = 1;
  for (const FrictionModel model : {FrictionModel::coulomb_slip, FrictionModel::cundall_strack})
    for (const int threads : {1, 2}) {
      use_threads(threads);
      const AfterReSort r = after_re_sort(before, reversed, model);
      BOOST_TEST_REQUIRE(r.builds == 2u);
      BOOST_TEST_REQUIRE(r.pairs_after == r.pairs_before);  // the same count: only the grains in the slots moved
      BOOST_TEST(r.kept.ax == r.fresh.ax, friction_model_key(model) << ", " << threads << " threads");
      BOOST_TEST(r.kept.ay == r.fresh.ay, friction_model_key(model) << ", " << threads << " threads");
      BOOST_TEST(r.kept.alpha == r.fresh.alpha, friction_model_key(model) << ", " << threads << " threads");
    }
  parallel_grains = threshold;
  use_threads(1);
}

// The same for a re-sort that leaves every grain within the list's skin of where it was at the
// last build: two touching grains of unequal masses swap places, each moving by less than
// R_i + R_j, under a skin of 4 R_max (a displacement limit of 2 R_max). The displacement test
// alone would keep the old list, whose pairs still cover every contact, but whose slots of the
// two grains hold the masses of the pairs before the swap: the re-sort itself must rebuild it.
BOOST_AUTO_TEST_CASE(a_re_sort_rebuilds_the_list_even_within_its_skin) {
  const Grains before = random_grains(300, 0.01, 12);
  const double widest = max_radius(before);
  int first = -1, second = -1;  // the first touching pair of unequal masses
  for (const auto& [i, j] : brute_force_pairs(before, 0.0))
    if (before.mass[i] != before.mass[j]) {
      first = i, second = j;
      break;
    }
  BOOST_TEST_REQUIRE(first >= 0);
  GrainOrder swap(before.size());
  for (std::size_t k = 0; k < swap.size(); ++k) swap[k] = static_cast<int>(k);
  std::swap(swap[first], swap[second]);
  // Each of the two moves by their distance, under R_i + R_j <= 2 R_max.
  BOOST_TEST_REQUIRE(std::hypot(before.x[second] - before.x[first], before.y[second] - before.y[first]) < 2 * widest);
  for (const FrictionModel model : {FrictionModel::coulomb_slip, FrictionModel::cundall_strack}) {
    const AfterReSort r = after_re_sort(before, swap, model, 4.0);
    BOOST_TEST(r.builds == 2u, friction_model_key(model));
    BOOST_TEST(r.kept.ax == r.fresh.ax, friction_model_key(model));
    BOOST_TEST(r.kept.ay == r.fresh.ay, friction_model_key(model));
    BOOST_TEST(r.kept.alpha == r.fresh.alpha, friction_model_key(model));
  }
}

// Every dashpot that reads m* must say so, or the kernel hands it 0 (effect_traits.hpp).
static_assert(ContactLaw<LinearDashpot, Frictionless, NoCohesion>::needs_effective_mass);
static_assert(ContactLaw<ClippedLinearDashpot, Frictionless, NoCohesion>::needs_effective_mass);
static_assert(ContactLaw<NoDamping, CundallStrackFriction, NoCohesion>::needs_effective_mass);
static_assert(!ContactLaw<NoDamping, CoulombSlipFriction, NoCohesion>::needs_effective_mass);

// The dashpots' forces on grains of unequal masses against an all-pairs sum written here from
// MODEL.md §2 (spring k delta plus dashpot -eta vn along n, eta = coefficient sqrt(m_i m_j /
// (m_i + m_j)); the clipped one never attractive), on 1 and 2 threads: the pair masses kept per
// slot must be each pair's own (every shipped scene has grains of one mass, where any pair's
// m* would do).
BOOST_AUTO_TEST_CASE(the_dashpots_use_each_pairs_own_masses) {
  const Grains g = random_grains(300, 0.01, 13);
  const double stiffness = 200.0, coefficient = dashpot_coefficient(0.5, stiffness);
  std::vector<double> ax(g.size(), 0.0), ay(g.size(), 0.0);
  const auto expected_for = [&](bool clipped) {
    std::fill(ax.begin(), ax.end(), 0.0);
    std::fill(ay.begin(), ay.end(), 0.0);
    for (const auto& [i, j] : brute_force_pairs(g, 0.0)) {
      const double dx = g.x[i] - g.x[j], dy = g.y[i] - g.y[j], d = std::hypot(dx, dy);
      const double nx = dx / d, ny = dy / d;
      const double vn = (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny;
      const double spring = stiffness * (g.radius[i] + g.radius[j] - d);
      double dashpot = -coefficient * std::sqrt(g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j])) * vn;
      if (clipped) dashpot = std::max(dashpot, -spring);
      const double f = spring + dashpot;
      ax[static_cast<std::size_t>(i)] += f * nx / g.mass[i];
      ay[static_cast<std::size_t>(i)] += f * ny / g.mass[i];
      ax[static_cast<std::size_t>(j)] -= f * nx / g.mass[j];
      ay[static_cast<std::size_t>(j)] -= f * ny / g.mass[j];
    }
  };
  const auto largest_gap = [&](const Accelerations& a) {
    double gap = 0, scale = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      gap = std::max({gap, std::abs(a.ax[i] - ax[i]), std::abs(a.ay[i] - ay[i])});
      scale = std::max({scale, std::abs(ax[i]), std::abs(ay[i])});
    }
    return gap / scale;
  };
  KernelSettings settings;
  settings.max_radius = max_radius(g);
  const std::size_t threshold = parallel_grains;
  parallel_grains = 1;
  for (const int threads : {1, 2}) {
    use_threads(threads);
    using Plain = ContactLaw<LinearDashpot, Frictionless, NoCohesion>;
    using Clipped = ContactLaw<ClippedLinearDashpot, Frictionless, NoCohesion>;
    Accelerations a;
    ForceKernel<Plain, Plain> plain(Plain{{stiffness}, {coefficient}, {}, {}},
                                    Plain{{stiffness}, {coefficient}, {}, {}}, settings);
    plain.compute(g, Evaluation::trial(0.0), a);
    expected_for(false);
    BOOST_TEST(largest_gap(a) < 1e-12, threads << " threads, linear dashpot: " << largest_gap(a));
    const LinearDashpot dashpot{coefficient};
    ForceKernel<Clipped, Clipped> clipped(Clipped{{stiffness}, {dashpot}, {}, {}},
                                          Clipped{{stiffness}, {dashpot}, {}, {}}, settings);
    clipped.compute(g, Evaluation::trial(0.0), a);
    expected_for(true);
    BOOST_TEST(largest_gap(a) < 1e-12, threads << " threads, clipped dashpot: " << largest_gap(a));
  }
  parallel_grains = threshold;
  use_threads(1);
}

// The blocks of a threaded evaluation hold equal costs, counted here from brute-force contacts:
// grain_cost a grain, 1 a listed pair, contact_cost a pair in contact. A block's cost is within
// one row's cost of an equal share (the split is at grains), and the blocks tile the grains, for
// teams of 2, 3, 4 and 8 (more threads than this VM's cores: OpenMP still makes the team; 2 and
// 3 under the sanitizers).
BOOST_AUTO_TEST_CASE(the_blocks_of_a_threaded_evaluation_hold_equal_costs) {
  // A 20 x 20 square lattice of equal grains: the bottom half pressed together (every lattice
  // neighbour in contact), the top half apart by half the skin (listed, not in contact).
  Grains g;
  const double r = 5e-4, skin = KernelSettings{}.skin_fraction * r;  // the kernel's own skin
  for (int row = 0; row < 20; ++row)
    for (int column = 0; column < 20; ++column) {
      const double spacing = row < 10 ? 1.98 * r : 2 * r + 0.5 * skin;
      const double y = row < 10 ? row * spacing : 10 * 1.98 * r + (row - 10) * spacing;
      g.add(column * spacing, y, 0, 0, 0, r, 4e-6, 0.5);
    }
  Scene s = pair_scene(0.5, 0.6, 0.0);
  s.grains.resize(1);
  s.grains[0].radius = max_radius(g);
  s.grains[0].mass = 4e-6;
  const std::size_t threshold = parallel_grains;
  with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
    using Kernel = std::decay_t<decltype(kernel)>;
    Accelerations acc;
    kernel.compute(g, Evaluation::trial(0.0), acc);
    const NeighbourList& list = kernel.neighbours();
    const auto contacts = brute_force_pairs(g, 0.0);
    std::vector<std::size_t> row_cost(g.size(), Kernel::grain_cost);
    list.for_each_pair([&](int i, int j, std::size_t) {
      row_cost[static_cast<std::size_t>(i)] += contacts.count({i, j}) ? Kernel::contact_cost : 1;
    });
    std::size_t total = 0, largest_row = 0;
    for (const std::size_t c : row_cost) {
      total += c;
      largest_row = std::max(largest_row, c);
    }
    BOOST_TEST_REQUIRE(list.pairs() > 700u);
    BOOST_TEST_REQUIRE(contacts.size() > 300u);
    // This pile tells the two apart: halves of equal numbers of listed pairs are not of equal cost.
    std::size_t half_of_the_pairs = 0, cost_up_to_it = 0;
    while (list.first_slot(static_cast<int>(half_of_the_pairs)) < list.pairs() / 2)
      cost_up_to_it += row_cost[half_of_the_pairs++];
    BOOST_TEST_REQUIRE(std::abs(static_cast<double>(cost_up_to_it) - static_cast<double>(total) / 2.0) >
                       3.0 * static_cast<double>(largest_row));
    parallel_grains = 1;
#ifdef DRUMDEM_SANITIZED
    const std::vector<int> teams = {2, 3};  // not 4 or 8 under ASan: libomp's leak (see above)
#else
    const std::vector<int> teams = {2, 3, 4, 8};
#endif
    for (const int threads : teams) {
      use_threads(threads);
      kernel.compute(g, Evaluation::trial(0.0), acc);
      const std::vector<Block>& blocks = kernel.blocks();
      BOOST_TEST_REQUIRE(blocks.size() == static_cast<std::size_t>(threads));
      std::size_t next = 0;
      for (const Block& b : blocks) {
        BOOST_TEST(b.begin == next);
        next = b.end;
        std::size_t cost = 0;
        for (std::size_t i = b.begin; i < b.end; ++i) cost += row_cost[i];
        const double share = static_cast<double>(total) / threads;
        BOOST_TEST(std::abs(static_cast<double>(cost) - share) <= static_cast<double>(largest_row),
                   threads << " threads: a block of cost " << cost << " against a share of " << share);
      }
      BOOST_TEST(next == g.size());
    }
    parallel_grains = threshold;
    use_threads(1);
    return 0;
  });
}

BOOST_AUTO_TEST_CASE(cells_grow_with_the_cohesion_range_only_when_cohesion_is_on) {
  Scene s = pair_scene(0.9, 0.5, 0.0);
  s.grains = {{.radius = 5e-4, .mass = 4e-6}, {.x = 1.2e-3, .radius = 5e-4, .mass = 4e-6}};
  Grains g = initial_grains(s);
  auto side = [&](const Scene& scene) {
    return with_force_kernel_among<KernelTestLaws>(scene, [&](auto& kernel) {
      Accelerations a;
      kernel.compute(g, Evaluation::trial(0.0), a);
      return kernel.neighbours().grid().cell_side();
    });
  };
  const double plain = side(s);
  s.cohesion = {10.0, 5e-4};
  const double cohesive = side(s);
  BOOST_TEST(plain < 2 * 5e-4 * 1.5);
  BOOST_TEST(cohesive >= 2 * 5e-4 + 5e-4);
}

BOOST_AUTO_TEST_CASE(third_law_holds_for_every_effect) {
  const Grains g = random_grains(300, 0.01, 11);  // dense: many overlaps and cohesive gaps
  for (double eps : {1.0, 0.5})
    for (double mu : {0.0, 0.6})
      for (double bond : {0.0, 10.0}) {
        Scene s = pair_scene(eps, mu, bond);
        s.grains.resize(1);
        s.grains[0].radius = max_radius(g);
        s.grains[0].mass = 4e-6;
        with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
          Accelerations a;
          kernel.compute(g, Evaluation::trial(0.0), a);
          double px = 0, py = 0, scale = 0;
          for (std::size_t i = 0; i < g.size(); ++i) {
            px += g.mass[i] * a.ax[i];
            py += g.mass[i] * a.ay[i];
            scale += g.mass[i] * std::hypot(a.ax[i], a.ay[i]);
          }
          BOOST_TEST(scale > 0.0);
          BOOST_TEST(std::abs(px) < 1e-13 * scale);
          BOOST_TEST(std::abs(py) < 1e-13 * scale);
          return 0;
        });
      }
}

// A visitor compiled for a few laws (OnlyLaws) gets the kernel of the scene's law when it is among
// them, and otherwise an error that names the law the scene asks for: never another law's kernel.
BOOST_AUTO_TEST_CASE(a_visitor_compiled_for_a_few_laws_runs_those_and_refuses_any_other) {
  const auto grain_law_is_thesis = [](auto& kernel) {
    return std::is_same_v<std::decay_t<decltype(kernel.grain_law())>, laws::Thesis>;
  };
  using ThesisOrStatic = OnlyLaws<laws::StaticFriction, laws::Thesis>;
  BOOST_TEST(with_force_kernel_among<ThesisOrStatic>(pair_scene(0.9, 0.6, 0.0), grain_law_is_thesis));
  Scene s = pair_scene(0.9, 0.6, 0.0);
  s.contact.friction_model = FrictionModel::cundall_strack;
  BOOST_TEST(!with_force_kernel_among<ThesisOrStatic>(s, grain_law_is_thesis));
  s.rolling.friction = 0.1;
  BOOST_CHECK_EXCEPTION(with_force_kernel_among<ThesisOrStatic>(s, grain_law_is_thesis), std::invalid_argument,
                        [](const std::invalid_argument& e) {
                          const std::string what = e.what();
                          BOOST_TEST_MESSAGE(what);
                          return what.find("damping: linear dashpot; friction: cundall-strack") != std::string::npos &&
                                 what.find("rolling: rolling resistance (EPSD") != std::string::npos;
                        });
}

BOOST_AUTO_TEST_CASE(friction_torque_sign) {
  // i at +x spinning counter-clockwise against j at -x, overlapping: the slip of i's contact
  // point is along -y, so friction on i points +y and its torque slows the spin; j, pushed
  // along -y at its contact point on its +x side, is spun clockwise too.
  Scene s = pair_scene(1.0, 0.5, 0.0);
  const double r = 5e-4, overlap = 1e-5, m = 4e-6;
  s.grains = {{.x = (2 * r - overlap) / 2, .omega = 40.0, .radius = r, .mass = m},
              {.x = -(2 * r - overlap) / 2, .radius = r, .mass = m}};
  Grains g = initial_grains(s);
  with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
    Accelerations a;
    kernel.compute(g, Evaluation::trial(0.0), a);
    const double fn = 200.0 * overlap;
    const double inertia = 0.5 * m * r * r;
    BOOST_TEST(a.ax[0] == fn / m, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(a.ay[0] == 0.5 * fn / m, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(a.ay[1] == -0.5 * fn / m, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(a.alpha[0] == -r * 0.5 * fn / inertia, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(a.alpha[1] == -r * 0.5 * fn / inertia, boost::test_tools::tolerance(1e-9));
    return 0;
  });
}

// A torque of its own, for testing the kernel's couple path: no effect of the thesis has one.
struct ConstantCouple {
  static constexpr const char* name = "test couple";
  static constexpr bool sets_couple = true;
  double couple;  // N m on grain i
  void add_tangential(const ContactGeometry&, ContactForce& f) const { f.couple = couple; }
};

static_assert(!ContactLaw<LinearDashpot, Frictionless, QuadraticWellCohesion>::has_torque,
              "a law without tangential force or couple must skip the torque accumulation");
static_assert(ContactLaw<NoDamping, CoulombSlipFriction, NoCohesion>::has_tangential_force);
static_assert(!ContactLaw<NoDamping, CoulombSlipFriction, NoCohesion>::has_couple);
static_assert(ContactLaw<NoDamping, ConstantCouple, NoCohesion>::has_torque);
static_assert(!ContactLaw<NoDamping, ConstantCouple, NoCohesion>::has_tangential_force);

BOOST_AUTO_TEST_CASE(an_effects_couple_turns_the_pair_oppositely_and_a_wall_grain_alone) {
  const double r = 5e-4, m = 4e-6, overlap = 1e-5, couple = 3e-9;
  Grains g;
  g.add(0.0, -0.01 + r - overlap, 0, 0, 0, r, m, 0.5);  // on the wall, and overlapping the next
  g.add(0.0, -0.01 + 3 * r - 2 * overlap, 0, 0, 0, 1.5 * r, 2 * m, 0.5);
  using Law = ContactLaw<NoDamping, ConstantCouple, NoCohesion>;
  KernelSettings settings;
  settings.wall = DrumWall{0.01, 0.0};
  settings.max_radius = 1.5 * r;
  ForceKernel<Law, Law> kernel(Law{.spring = {200.0}, .damping = {}, .friction = {couple}, .cohesion = {}},
                               Law{.spring = {200.0}, .damping = {}, .friction = {2 * couple}, .cohesion = {}},
                               settings);
  Accelerations a;
  kernel.compute(g, Evaluation::trial(0.0), a);
  // Grain 0 is i of the pair (+couple) and touches the wall (+2 couple); grain 1 gets -couple.
  BOOST_TEST(a.alpha[0] == 3 * couple * g.inverse_inertia[0], boost::test_tools::tolerance(1e-12));
  BOOST_TEST(a.alpha[1] == -couple * g.inverse_inertia[1], boost::test_tools::tolerance(1e-12));
  BOOST_TEST(a.ax[0] == 0.0);  // a couple exerts no force
  BOOST_TEST(a.ax[1] == 0.0);
}

// A viscous tangential force, -c slip, for testing that the kernel hands the wall's speed at the
// evaluation's time to the laws: no effect of the thesis is proportional to the slip.
struct ViscousSlip {
  static constexpr const char* name = "test viscous slip";
  static constexpr bool sets_tangential_force = true;
  double c;  // N s/m
  void add_tangential(const ContactGeometry& g, ContactForce& f) const {
    f.tangential_x = -c * g.slip_x;
    f.tangential_y = -c * g.slip_y;
  }
};

// drum.spin_up: the wall's speed grows linearly from 0 at t = 0 to omega_d at t = spin_up, so a
// grain at rest on the wall feels no slip at t = 0, half the full-speed slip at t = spin_up / 2,
// and the full-speed slip from t = spin_up on (exactly as a wall without spin-up).
BOOST_AUTO_TEST_CASE(a_spinning_up_wall_drags_a_grain_at_its_speed_at_the_evaluation_time) {
  const double r = 5e-4, m = 4e-6, R = 0.01, omega = 3.0, spin_up = 0.4;
  Grains g;
  g.add(0.0, -R + r - 1e-5, 0, 0, 0, r, m, 0.5);  // at rest at the bottom, pressed into the wall
  using Law = ContactLaw<NoDamping, ViscousSlip, NoCohesion>;
  const auto tangential_at = [&](double time, double ramp) {
    KernelSettings settings;
    settings.wall = DrumWall{R, omega, ramp};
    settings.max_radius = r;
    ForceKernel<Law, Law> kernel(Law{.spring = {200.0}, .damping = {}, .friction = {1e-3}, .cohesion = {}},
                                 Law{.spring = {200.0}, .damping = {}, .friction = {1e-3}, .cohesion = {}}, settings);
    Accelerations a;
    kernel.compute(g, Evaluation::trial(time), a);
    return a.ax[0];
  };
  const double full = tangential_at(0.0, 0.0);
  BOOST_TEST(full == 1e-3 * omega * R / m, boost::test_tools::tolerance(1e-12));  // -c slip, slip = -omega R
  BOOST_TEST(tangential_at(0.0, spin_up) == 0.0);
  BOOST_TEST(tangential_at(0.1, spin_up) == 0.25 * full, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(tangential_at(0.2, spin_up) == 0.5 * full, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(tangential_at(spin_up, spin_up) == full);
  BOOST_TEST(tangential_at(5.0, spin_up) == full);
}

// Forwards to the real kernel and keeps every evaluation it was asked for.
template <class Kernel>
struct RecordingKernel {
  Kernel& kernel;
  std::vector<Evaluation> evaluations;
  void compute(const Grains& g, const Evaluation& e, Accelerations& a) {
    evaluations.push_back(e);
    kernel.compute(g, e, a);
  }
};

using all_integrators = alternatives_of<AnyIntegrator>::type;

BOOST_AUTO_TEST_CASE_TEMPLATE(start_up_evaluations_are_trials_and_each_step_commits_its_own, Scheme, all_integrators) {
  Scene s = pair_scene(0.7, 0.4, 0.0);
  s.grains = {{.x = -6e-4, .vx = 0.1, .radius = 5e-4, .mass = 4e-6},
              {.x = 6e-4, .vx = -0.1, .radius = 5e-4, .mass = 4e-6}};
  Grains g = initial_grains(s);
  const double dt = s.integrator.dt;
  with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
    RecordingKernel<std::decay_t<decltype(kernel)>> recorder{kernel, {}};
    Scheme scheme;
    scheme.start(g, recorder, 0.0);
    BOOST_TEST(recorder.evaluations.size() == static_cast<std::size_t>(Scheme::force_evaluations_at_start));
    for (const Evaluation& e : recorder.evaluations) BOOST_TEST(!e.committed);
    for (int step = 0; step < 5; ++step) {
      recorder.evaluations.clear();
      const double t = step * dt;
      scheme.step(g, recorder, t, dt);
      BOOST_TEST(recorder.evaluations.size() == static_cast<std::size_t>(Scheme::force_evaluations_per_step));
      for (const Evaluation& e : recorder.evaluations) {
        BOOST_TEST(e.committed);
        BOOST_TEST(e.dt == dt);
        BOOST_TEST((e.time >= t && e.time <= t + dt));
      }
    }
    return 0;
  });
}

BOOST_AUTO_TEST_CASE_TEMPLATE(momentum_is_conserved_for_a_free_pair, Scheme, all_integrators) {
  // An oblique, spinning, cohesive, frictional, damped collision of unequal grains.
  Scene s = pair_scene(0.7, 0.4, 5.0);
  s.grains = {{.x = -6e-4, .y = 1e-4, .vx = 0.15, .omega = 20.0, .radius = 5e-4, .mass = 4e-6},
              {.x = 6e-4, .y = -1e-4, .vx = -0.1, .vy = 0.02, .omega = -5.0, .radius = 4.5e-4, .mass = 3e-6}};
  Grains g = initial_grains(s);
  auto momentum = [&] {
    return std::pair{g.mass[0] * g.vx[0] + g.mass[1] * g.vx[1], g.mass[0] * g.vy[0] + g.mass[1] * g.vy[1]};
  };
  const auto [px0, py0] = momentum();
  s.integrator.scheme = Scheme::name;
  const auto stepper = make_scene_stepper(s);
  stepper->start(g, 0.0);
  for (int step = 0; step < 3000; ++step) stepper->step(g, step * s.integrator.dt, s.integrator.dt, {});
  BOOST_TEST(stepper->evaluations() >= 3000u);
  const auto [px, py] = momentum();
  BOOST_TEST(std::abs(g.vx[0] - 0.15) > 1e-3);  // they did interact
  BOOST_TEST(std::abs(px - px0) < 1e-12 * std::abs(px0));
  BOOST_TEST(std::abs(py - py0) < 1e-18);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(declared_force_evaluations_are_what_the_kernel_counts, Scheme, all_integrators) {
  Scene s = pair_scene(0.7, 0.4, 0.0);
  s.grains = {{.x = -6e-4, .vx = 0.1, .radius = 5e-4, .mass = 4e-6},
              {.x = 6e-4, .vx = -0.1, .radius = 5e-4, .mass = 4e-6}};
  Grains g = initial_grains(s);
  s.integrator.scheme = Scheme::name;
  const auto stepper = make_scene_stepper(s);
  BOOST_TEST(stepper->scheme().name == std::string(Scheme::name));
  stepper->start(g, 0.0);
  BOOST_TEST(stepper->evaluations() == static_cast<std::uint64_t>(Scheme::force_evaluations_at_start));
  for (int step = 0; step < 250; ++step) stepper->step(g, step * s.integrator.dt, s.integrator.dt, {});
  BOOST_TEST(stepper->evaluations() ==
             static_cast<std::uint64_t>(Scheme::force_evaluations_at_start + 250 * Scheme::force_evaluations_per_step));
  BOOST_TEST(stepper->scheme().force_evaluations_at_start == Scheme::force_evaluations_at_start);
  BOOST_TEST(stepper->scheme().force_evaluations_per_step == Scheme::force_evaluations_per_step);
  BOOST_TEST(stepper->scheme().velocity_feeding == std::string(Scheme::velocity_feeding));
}

BOOST_AUTO_TEST_CASE(grain_on_the_rotating_wall_is_dragged_along) {
  Scene s = pair_scene(0.5, 0.6, 0.0);
  s.gravity = 9.81;
  s.drum = DrumSpec{0.05, 30.0};
  s.grains = {{.y = -0.05 + 5e-4 + 1e-6, .radius = 5e-4, .mass = 4e-6}};
  s.integrator.dt = 5e-6;
  s.integrator.scheme = PositionLeapfrog::name;
  Grains g = initial_grains(s);
  const auto stepper = make_scene_stepper(s);
  for (int step = 0; step < 10000; ++step) stepper->step(g, step * s.integrator.dt, s.integrator.dt, {});
  // Counter-clockwise rotation drags the grain towards +x and up the wall.
  BOOST_TEST(g.x[0] > 1e-3);
  BOOST_TEST(g.y[0] > -0.05 + 5e-4);
  BOOST_TEST(g.vx[0] > 0.0);
  BOOST_TEST(std::hypot(g.x[0], g.y[0]) > 0.05 - 5e-4 - 2e-5);  // still on the wall
}

// Two skins must give the same trajectory bit for bit, and must have been two different lists:
// a skin setting the kernel ignored would pass the comparison with one list built the same way
// twice, so the builds are counted.
BOOST_AUTO_TEST_CASE(neighbour_skin_does_not_change_a_single_bit) {
  Scene s = pair_scene(0.9, 0.6, 10.0);
  s.gravity = 9.81;
  s.drum = DrumSpec{0.01, 60.0};
  s.fill = FillSpec{150, 5e-4, 0.1, 4e-6, 0, 0.5};
  s.integrator.dt = 5e-6;
  struct Outcome {
    Grains grains;
    Accelerations carried;  // the scheme's acceleration, carried into the next step
    std::uint64_t builds;
  };
  auto run = [&](double skin_fraction) {
    Outcome out{initial_grains(s), {}, 0};
    with_force_kernel_among<KernelTestLaws>(s, [&](auto& kernel) {
      auto settings = kernel.settings();
      settings.skin_fraction = skin_fraction;
      std::decay_t<decltype(kernel)> tuned(kernel.grain_law(), kernel.wall_law(), settings);
      VelocityLeapfrog scheme;
      scheme.start(out.grains, tuned, 0.0);
      for (int step = 0; step < 4000; ++step) scheme.step(out.grains, tuned, step * s.integrator.dt, s.integrator.dt);
      out.carried = scheme.acc;
      out.builds = tuned.neighbours().builds();
      return 0;
    });
    return out;
  };
  const Outcome thin = run(0.05), thick = run(0.5);
  BOOST_TEST_MESSAGE("neighbour-list builds: " << thin.builds << " with skin 0.05 R, " << thick.builds
                                               << " with 0.5 R");
  BOOST_TEST(thin.builds > 2 * thick.builds);
  const Grains &a = thin.grains, &b = thick.grains;
  BOOST_TEST_REQUIRE(a.size() == b.size());
  BOOST_TEST(a.x == b.x);
  BOOST_TEST(a.y == b.y);
  BOOST_TEST(a.vx == b.vx);
  BOOST_TEST(a.vy == b.vy);
  BOOST_TEST(a.omega == b.omega);
  BOOST_TEST(a.radius == b.radius);
  BOOST_TEST(a.mass == b.mass);
  BOOST_TEST(a.inertia == b.inertia);
  BOOST_TEST(a.inverse_mass == b.inverse_mass);
  BOOST_TEST(a.inverse_inertia == b.inverse_inertia);
  BOOST_TEST(thin.carried.ax == thick.carried.ax);
  BOOST_TEST(thin.carried.ay == thick.carried.ay);
  BOOST_TEST(thin.carried.alpha == thick.carried.alpha);
}

// The runaway bound counts the elastic energy every grain holds in its starting overlaps, from a
// cell grid (linear in n). Checked against the all-pairs sum on a dense random set: 600 grains,
// and 10000, above the 4096 grains where a closed-form guess used to stand in.
BOOST_AUTO_TEST_CASE(the_runaway_bound_holds_the_energy_of_every_starting_overlap) {
  for (const int n : {600, 10000}) {
    const double box = 0.02 * std::sqrt(n / 600.0);
    Scene s = pair_scene(0.9, 0.6, 0.0);
    s.drum = DrumSpec{box / 2, 0.0};
    const Grains square = random_grains(n, box, 7);
    Grains g;  // the square's grains whose centres lie in the drum: some press its wall
    for (std::size_t i = 0; i < square.size(); ++i) {
      const double x = square.x[i] - box / 2, y = square.y[i] - box / 2;
      if (std::hypot(x, y) < box / 2)
        g.add(x, y, square.vx[i], square.vy[i], square.omega[i], square.radius[i], square.mass[i], 0.5);
    }
    std::vector<double> stored(g.size(), 0.0);
    for (std::size_t i = 0; i < g.size(); ++i)
      for (std::size_t j = i + 1; j < g.size(); ++j) {
        const double overlap = g.radius[i] + g.radius[j] - std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]);
        if (overlap > 0) {
          stored[i] += 0.5 * s.contact.stiffness * overlap * overlap;
          stored[j] += 0.5 * s.contact.stiffness * overlap * overlap;
        }
      }
    int on_wall = 0;
    double elastic = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double overlap = std::hypot(g.x[i], g.y[i]) + g.radius[i] - s.drum->radius;
      if (overlap > 0) {
        stored[i] += 0.5 * s.contact.stiffness * overlap * overlap;
        ++on_wall;
      }
      elastic = std::max(elastic, stored[i] / g.mass[i]);
    }
    BOOST_TEST_REQUIRE(on_wall > 0);
    Scene soft = s;
    soft.contact.stiffness = 0.0;  // the same bound without its elastic term
    const double measured = (runaway_energy_bound(s, g) - runaway_energy_bound(soft, g)) / runaway_energy_factor;
    BOOST_TEST(measured == elastic, boost::test_tools::tolerance(1e-12));
  }
}

// Two passes over one block meet its pairs in another order than the walk; merged, they give the
// walk's first fault (by grain, then partner) and its largest overlap (the first met on a tie).
BOOST_AUTO_TEST_CASE(events_merged_canonically_are_what_the_walk_meets_first) {
  ContactEvents crossing, walked;
  crossing.fault_at(5, 90, -1e-4, 5e-4);
  walked.fault_at(5, 9, -1e-4, 5e-4);
  crossing.largest = {0.3, 2, 80, 0.0};
  walked.largest = {0.3, 2, 7, 0.0};
  ContactEvents merged = crossing;
  merged.merge_canonically(walked);
  BOOST_TEST_REQUIRE(merged.fault.has_value());
  BOOST_TEST(merged.fault->partner == 9);
  BOOST_TEST(merged.largest.partner == 7);
  ContactEvents other_way = walked;
  other_way.merge_canonically(crossing);
  BOOST_TEST(other_way.fault->partner == 9);
  BOOST_TEST(other_way.largest.partner == 7);
  ContactEvents later;
  later.fault_at(6, 7, -1e-4, 5e-4);  // a later row, whatever its partner
  later.largest = {0.4, 9, 10, 0.0};  // larger wins whatever its place
  merged.merge_canonically(later);
  BOOST_TEST(merged.fault->grain == 5);
  BOOST_TEST(merged.largest.grain == 9);
  ContactEvents none;
  merged.merge_canonically(none);
  BOOST_TEST(merged.fault->partner == 9);
}

BOOST_AUTO_TEST_SUITE_END()
