#pragma once
// The steps of a scheme on the small drum, fused into the kernel's passes or not, for the thread
// tests (tests/test_threads.cpp). Declared here and compiled in tests/small_drum_steps_*.cpp, two
// schemes a file, over the thread tests' two laws alone (thread_test_laws): in one file and over
// all 24 laws, these had been the build's last and longest compile (353 s of a 967-s fresh build,
// alone on one core at the end, 2026-12-25), and 380 CPU-s in three.
#include <cstdint>
#include <vector>

#include "core/grains.hpp"
#include "physics/evaluation.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/parallel.hpp"
#include "scene/scene.hpp"
#include "test_support.hpp"

// The laws the thread tests run, as scene settings on the small drum and as the kernels compiled
// for them: a law in the settings and not in the types stops the fused-step tests (small_drum_steps
// throws); the whole-run thread tests go through the run's own steppers, which compile every law.
inline const std::vector<std::vector<drumdem::Override>> thread_test_laws = {
    {{"cohesion.bond", "10"}, {"cohesion.range", "5e-4"}},  // slip-only Coulomb with cohesion
    {{"contact.friction_model", "cundall-strack"}, {"rolling.friction", "0.1"}},
};
using ThreadTestLaws = drumdem::OnlyLaws<drumdem::laws::ThesisCohesive, drumdem::laws::StaticFrictionRolling>;
// The small drum's own law (restitution 0.9, slip-only friction 0.6).
using SmallDrumLaw = drumdem::OnlyLaws<drumdem::laws::Thesis>;

// Forwards compute() alone: compute_between then runs a scheme's updates as loops of their own.
template <class Kernel>
struct UnfusedKernel {
  Kernel& kernel;
  void compute(const drumdem::Grains& g, const drumdem::Evaluation& e, drumdem::Accelerations& a) {
    kernel.compute(g, e, a);
  }
};

struct StepsTaken {
  drumdem::Grains grains;
  std::uint64_t builds = 0;                  // of the neighbour list
  std::uint64_t flagged = 0;                 // grains the steps' own check flagged, summed over the steps
  std::uint64_t flagged_now = 0;             // the same check run on every grain after each step
  std::vector<drumdem::Block> first_blocks;  // the kernel's blocks in the first step
};

// The small drum settled for 0.05 s, then 400 steps of Scheme on `threads` threads with every loop
// threaded, its updates fused into the kernel's passes or run as loops of their own, each step
// checking its grains as a run does (integrators/simulation.cpp) with a check that any update of a
// grain may change: the parity of the last bits of its x, vx and omega. The kernel's blocks are
// cut from `shares` when given (else from equal shares), which then follow the measured times.
template <class Scheme>
StepsTaken small_drum_steps(const std::vector<drumdem::Override>& law, bool fused, int threads,
                            const std::vector<double>& shares = {});
