// Throughput of the force kernel + integrator on the thesis drum (4000 grains), after the
// pile has formed: grain-steps per second for every integrator, without and with cohesion, and
// for each friction law; and against size (drum_size: 4k to 1M grains, from the fills, in fill order,
// shuffled, and shuffled then sorted into cell order).
// Each compiles its kernels for the laws it runs alone (OnlyLaws; physics/kernel_factory.hpp).
// The second argument of each benchmark is the kernel's thread count (physics/parallel.hpp); drum_size's
// third is the grains' memory order.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <random>
#include <stdexcept>

#include "core/grain_order.hpp"

#include "integrators/integrators.hpp"
#include "integrators/settling.hpp"
#include "integrators/simulation.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/neighbour_list.hpp"
#include "physics/parallel.hpp"
#include "scene/initial_state.hpp"

namespace {

using namespace drumdem;

struct NoFrames : SimulationObserver {
  void frame(const Grains&, int, double) override {}
};

const Scene& thesis_scene(bool cohesive) {
  static const Scene plain = load_scene(DRUMDEM_SOURCE_DIR "/scenes/thesis-drum.toml");
  static const Scene sticky = load_scene(DRUMDEM_SOURCE_DIR "/scenes/thesis-drum-cohesive.toml");
  return cohesive ? sticky : plain;
}

// How often the neighbour list was rebuilt and how many pairs it lists: what its skin trades.
template <class Kernel>
void count_list_use(benchmark::State& state, const Kernel& kernel, const Grains& grains) {
  state.counters["neighbour_builds_per_step"] =
      static_cast<double>(kernel.neighbours().builds()) / static_cast<double>(state.iterations());
  state.counters["listed_pairs_per_grain"] =
      static_cast<double>(kernel.neighbours().pairs()) / static_cast<double>(grains.size());
}

// The pile after 0.3 s of the thesis drum from its fill (the grains have fallen and the pile
// rotates); computed once per process.
const Grains& settled_pile(bool cohesive) {
  auto settle = [](bool c) {
    const Scene scene = load_scene(
        DRUMDEM_SOURCE_DIR + std::string(c ? "/scenes/thesis-drum-cohesive.toml" : "/scenes/thesis-drum.toml"),
        {{"run.duration", "0.3"}, {"run.transient", "0"}, {"run.fps", "10"}});
    Grains g = starting_grains(scene);  // the cohesive scene settles first (fill.settle)
    NoFrames none;
    const auto report = simulate(scene, g, none);
    if (report.fault) throw std::runtime_error("settling the benchmark pile failed: " + report.fault->what);
    std::fprintf(stderr, "settled %s pile: %llu steps at %.3g grain-steps/s\n", c ? "cohesive" : "cohesionless",
                 static_cast<unsigned long long>(report.steps), report.grain_steps_per_second);
    return g;
  };
  if (cohesive) {
    static const Grains sticky = settle(true);
    return sticky;
  }
  static const Grains plain = settle(false);
  return plain;
}

template <class Scheme>
void drum_steps(benchmark::State& state) {
  const bool cohesive = state.range(0) != 0;
  use_threads(static_cast<int>(state.range(1)));
  const Scene& scene = thesis_scene(cohesive);
  Grains grains = settled_pile(cohesive);
  with_force_kernel_among<OnlyLaws<laws::Thesis, laws::ThesisCohesive>>(scene, [&](auto& kernel) {
    Scheme scheme;
    scheme.start(grains, kernel, 0.0);
    double t = 0;
    for (auto _ : state) {
      scheme.step(grains, kernel, t, scene.integrator.dt);
      t += scene.integrator.dt;
    }
    count_list_use(state, kernel, grains);
    return 0;
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(grains.size()));
  state.SetLabel(std::string(Scheme::name) + (cohesive ? ", Bo = 10" : ", Bo = 0") + ", " +
                 std::to_string(state.range(1)) + " thread(s)");
}

// The friction laws on the same cohesionless pile, position leapfrog: 0 slip-only Coulomb (the
// thesis), 1 Cundall-Strack static friction, 2 static friction with rolling resistance (mu_r 0.1).
void friction_laws(benchmark::State& state) {
  Scene scene = thesis_scene(false);
  const auto law = state.range(0);
  use_threads(static_cast<int>(state.range(1)));
  if (law >= 1) {
    scene.contact.friction_model = FrictionModel::cundall_strack;
    scene.contact.overlap_fault_fraction = 0.3;
  }
  if (law == 2) scene.rolling.friction = 0.1;
  Grains grains = settled_pile(false);
  with_force_kernel_among<OnlyLaws<laws::Thesis, laws::StaticFriction, laws::StaticFrictionRolling>>(
      scene, [&](auto& kernel) {
        PositionLeapfrog scheme;
        double t = 0;
        for (auto _ : state) {
          scheme.step(grains, kernel, t, scene.integrator.dt);
          t += scene.integrator.dt;
        }
        count_list_use(state, kernel, grains);
        return 0;
      });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(grains.size()));
  state.SetLabel(std::string(law == 0   ? "slip-only Coulomb"
                             : law == 1 ? "Cundall-Strack"
                                        : "Cundall-Strack + rolling resistance") +
                 ", " + std::to_string(state.range(1)) + " thread(s)");
}

// The time loop against size: the thesis drum and its scaled-up scenes (scenes/thesis-drum-*.toml:
// 4k, 16k, 64k, 256k, 1M grains, the same grains and fill fraction) from their fills, position
// leapfrog, slip-only Coulomb. A fill is the same jittered lattice at every size, so the cost per
// grain-step compares sizes, not piles (few grains touch in a fill: the settled 4000-grain pile
// of the benchmarks above costs more per step). ns per listed pair: the wall time of a step over
// the pairs the neighbour list holds.
void drum_size(benchmark::State& state) {
  static const char* const sizes[] = {"", "-16k", "-64k", "-256k", "-1m"};
  const Scene scene =
      load_scene(DRUMDEM_SOURCE_DIR + std::string("/scenes/thesis-drum") + sizes[state.range(0)] + ".toml");
  use_threads(static_cast<int>(state.range(1)));
  Grains grains = initial_grains(scene);
  // Memory order: 0 the fill's (rows of the lattice: spatially ordered), 1 shuffled (what a long
  // run's mixing tends to), 2 shuffled and then sorted into cell order.
  const auto memory_order = state.range(2);
  if (memory_order >= 1) {
    GrainOrder shuffled(grains.size());
    std::iota(shuffled.begin(), shuffled.end(), 0);
    std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(12345));
    reorder(grains, shuffled);
  }
  double listed = 0;
  with_force_kernel_among<OnlyLaws<laws::Thesis>>(scene, [&](auto& kernel) {
    if (memory_order == 2) {  // as a run re-sorts (integrators/simulation.cpp)
      const GrainOrder order = kernel.cell_order(grains);
      reorder(grains, order);
      kernel.grains_reordered(order);
    }
    PositionLeapfrog scheme;
    // One step untimed: the first builds the neighbour list and touches every page (at 1M grains
    // that is most of what a one-second benchmark would otherwise time).
    scheme.step(grains, kernel, 0.0, scene.integrator.dt);
    double t = scene.integrator.dt;
    for (auto _ : state) {
      scheme.step(grains, kernel, t, scene.integrator.dt);
      t += scene.integrator.dt;
    }
    listed = static_cast<double>(kernel.neighbours().pairs());
    return 0;
  });
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(grains.size()));
  state.counters["grains"] = static_cast<double>(grains.size());
  state.counters["listed_pairs_per_grain"] = listed / static_cast<double>(grains.size());
  state.counters["ns_per_listed_pair"] = benchmark::Counter(listed * static_cast<double>(state.iterations()) * 1e-9,
                                                            benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(std::to_string(grains.size()) + " grains, " + std::to_string(state.range(1)) + " thread(s), " +
                 (memory_order == 0   ? "fill order"
                  : memory_order == 1 ? "shuffled"
                                      : "shuffled, then cell order"));
}

}  // namespace

BENCHMARK(drum_size)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {1, 2}, {0, 1, 2}})
    ->MinTime(1.0)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);
// The neighbour list's build alone, on the settled 4000-grain pile: a build is part serial (the
// position copies, the cell binning, the count, the scatter into rows, the transpose) and part on
// the threads (the candidate search, the rows' sort).
void neighbour_build(benchmark::State& state) {
  use_threads(static_cast<int>(state.range(0)));
  const Scene& scene = thesis_scene(false);
  const Grains& grains = settled_pile(false);
  const double max_radius = scene.max_radius(), drum = scene.drum->radius;
  NeighbourList list;
  for (auto _ : state) {
    list.forget();
    list.update(grains, 0.0, max_radius, KernelSettings{}.skin_fraction * max_radius, Box{-drum, -drum, drum, drum});
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(grains.size()));
  state.SetLabel(std::to_string(state.range(0)) + " thread(s), " + std::to_string(list.pairs()) + " listed pairs");
}

BENCHMARK(neighbour_build)
    ->Arg(1)
    ->Arg(2)
    ->MinTime(0.5)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(friction_laws)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(drum_steps<drumdem::PositionLeapfrog>)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(drum_steps<drumdem::VelocityLeapfrog>)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(drum_steps<drumdem::Trapezoid>)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(drum_steps<drumdem::VelocityLeapfrogPredicted>)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(drum_steps<drumdem::PositionLeapfrogPredicted>)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(drum_steps<drumdem::Euler>)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->MinTime(1.0)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
