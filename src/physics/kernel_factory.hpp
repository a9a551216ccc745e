#pragma once
// Turns a scene into its force kernel, once, outside the time loop: each run-time choice
// (restitution 1 or not, clipping, mu = 0 or not, cohesion on or off) picks an effect type,
// and std::visit hands the caller a kernel whose contact law is that composition.
#include <string>
#include <variant>
#include <vector>

#include "physics/effects/cohesion.hpp"
#include "physics/effects/coulomb_friction.hpp"
#include "physics/effects/normal_damping.hpp"
#include "physics/force_kernel.hpp"
#include "scene/scene.hpp"

namespace drumdem {

using DampingChoice = std::variant<NoDamping, LinearDashpot, ClippedLinearDashpot>;
using FrictionChoice = std::variant<Frictionless, CoulombSlipFriction>;
using CohesionChoice = std::variant<NoCohesion, QuadraticWellCohesion>;

struct EffectChoice {
  DampingChoice damping;
  FrictionChoice friction;
  CohesionChoice cohesion;
};

EffectChoice choose_effects(const Scene& scene);
KernelSettings kernel_settings(const Scene& scene);
// Human-readable list of the effects a scene simulates, for the run manifest.
std::vector<std::string> active_effects(const Scene& scene);

// The production kernel uses the laws as composed. A reference solver may wrap each law (for
// example to switch its branches at located events); the kernel is the same.
struct UnwrappedLaw {
  template <class Law>
  Law operator()(const Law& law) const {
    return law;
  }
};

template <class Visitor, class Wrap = UnwrappedLaw>
decltype(auto) with_force_kernel(const Scene& scene, Visitor&& visit, Wrap wrap = {}) {
  const EffectChoice choice = choose_effects(scene);
  const KernelSettings settings = kernel_settings(scene);
  const NormalSpring spring{scene.contact.stiffness};
  return std::visit(
      [&](auto damping, auto friction, auto cohesion) -> decltype(auto) {
        using Grain = ContactLaw<decltype(damping), decltype(friction), decltype(cohesion)>;
        using Wall = ContactLaw<decltype(damping), decltype(friction), NoCohesion>;
        auto grain_law = wrap(Grain{spring, damping, friction, cohesion});
        auto wall_law = wrap(Wall{spring, damping, friction, NoCohesion{}});
        ForceKernel<decltype(grain_law), decltype(wall_law)> kernel(grain_law, wall_law, settings);
        return visit(kernel);
      },
      choice.damping, choice.friction, choice.cohesion);
}

}  // namespace drumdem
