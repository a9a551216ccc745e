#pragma once
// The stepper of one scheme over the kernel a scene calls for (integrators/scene_stepper.hpp).
// Included only by the translation units of integrators/scene_steppers/, one per scheme, each of
// which instantiates it for its scheme: that is where the schemes meet the 24 contact laws.
#include <memory>
#include <utility>

#include "integrators/scene_stepper.hpp"
#include "physics/kernel_factory.hpp"

namespace drumdem {

template <class Scheme, class Kernel>
class SchemeOverKernel final : public SceneStepper {
 public:
  explicit SchemeOverKernel(Kernel kernel) : kernel_(std::move(kernel)) {}

  const SchemeFacts& scheme() const override { return facts_; }
  void start(Grains& g, double t) override { scheme_.start(g, kernel_, t); }
  std::size_t step(Grains& g, double t, double dt, const GrainBounds& bounds) override {
    return scheme_.step(g, kernel_, t, dt, LeftOrRanAway{g, bounds});
  }
  Accelerations& carried() override { return scheme_.acc; }

  std::uint64_t evaluations() const override { return kernel_.evaluations(); }
  const std::optional<ContactFault>& fault() const override { return kernel_.fault(); }
  double overlap_fault_fraction() const override { return kernel_.settings().overlap_fault_fraction; }
  const OverlapRecord& largest_overlap() const override { return kernel_.largest_overlap(); }
  void carry_largest_overlap(const OverlapRecord& r) override { kernel_.carry_largest_overlap(r); }
  ContactHistory history() const override { return kernel_.history(); }
  void restore_history(const ContactHistory& h, std::size_t grains, std::uint64_t steps_done) override {
    kernel_.restore_history(h, grains, steps_done);
  }
  GrainOrder cell_order(const Grains& g) const override { return kernel_.cell_order(g); }
  void grains_reordered(const GrainOrder& order) override { kernel_.grains_reordered(order); }

 private:
  static constexpr SchemeFacts facts_{Scheme::name, Scheme::velocity_feeding, Scheme::force_evaluations_per_step,
                                      Scheme::force_evaluations_at_start};
  Scheme scheme_;
  Kernel kernel_;
};

// The stepper is made inside the visit and handed out through `made`, not as the visit's result:
// clang 14 does not instantiate the virtual functions of a class first built inside the lambda
// whose return type with_force_kernel(_among) deduces from it (the visitor's), and the link then misses
// every SchemeOverKernel<...>::step (CI's clang build, 2026-12-25; g++ 12 compiles both forms).
template <class Scheme>
std::unique_ptr<SceneStepper> scene_stepper_of(const Scene& scene) {
  std::unique_ptr<SceneStepper> made;
  with_force_kernel(scene, [&](auto& kernel) {
    made = std::make_unique<SchemeOverKernel<Scheme, std::decay_t<decltype(kernel)>>>(std::move(kernel));
    return 0;
  });
  return made;
}

}  // namespace drumdem
