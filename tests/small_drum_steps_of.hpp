#pragma once
// The definition of small_drum_steps (tests/small_drum_steps.hpp), for the files that compile it.
#include <bit>
#include <type_traits>

#include "physics/kernel_factory.hpp"
#include "small_drum_pile.hpp"
#include "small_drum_steps.hpp"

template <class Scheme>
StepsTaken small_drum_steps(const std::vector<drumdem::Override>& law, bool fused, int threads,
                            const std::vector<double>& shares) {
  using namespace drumdem;
  auto settled = settled_small_drum(law, "0.05", "100");
  const Scene& scene = settled.first;
  Grains& g = settled.second;
  const std::size_t threshold = parallel_grains;
  parallel_grains = 1;
  use_threads(threads);
  StepsTaken taken;
  const auto last_bit_set = [&](std::size_t i) -> bool {
    return ((std::bit_cast<std::uint64_t>(g.x[i]) ^ std::bit_cast<std::uint64_t>(g.vx[i]) ^
             std::bit_cast<std::uint64_t>(g.omega[i])) &
            1u) != 0;
  };
  taken.builds = with_force_kernel_among<ThreadTestLaws>(scene, [&](auto& scene_kernel) {
    // A narrower skin than the kernel's own, so that the list is rebuilt a few times in 400 steps.
    KernelSettings narrow = scene_kernel.settings();
    narrow.skin_fraction = 0.2;
    std::decay_t<decltype(scene_kernel)> kernel(scene_kernel.grain_law(), scene_kernel.wall_law(), narrow);
    if (!shares.empty()) kernel.block_shares().set(shares);
    UnfusedKernel<std::decay_t<decltype(kernel)>> unfused{kernel};
    Scheme scheme;
    const double dt = scene.integrator.dt;
    const auto run = [&](auto& k) {
      scheme.start(g, k, 0.0);
      for (int step = 0; step < 400; ++step) {
        taken.flagged += scheme.step(g, k, step * dt, dt, last_bit_set);
        if (step == 0) taken.first_blocks = kernel.blocks();
        for (std::size_t i = 0; i < g.size(); ++i) taken.flagged_now += last_bit_set(i) ? 1 : 0;
      }
    };
    if (fused)
      run(kernel);
    else
      run(unfused);
    return kernel.neighbour_builds();
  });
  parallel_grains = threshold;
  use_threads(1);
  taken.grains = g;
  return taken;
}
