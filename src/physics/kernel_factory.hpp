#pragma once
// Turns a scene into its force kernel, once, outside the time loop: each run-time choice
// (restitution 1 or not, clipping, mu = 0 or not, the friction model, rolling resistance,
// cohesion on or off) picks an effect type, and std::visit hands the caller a kernel whose
// contact law is that composition.
#include <string>
#include <variant>
#include <vector>

#include "physics/effects/cohesion.hpp"
#include "physics/effects/coulomb_friction.hpp"
#include "physics/effects/cundall_strack_friction.hpp"
#include "physics/effects/normal_damping.hpp"
#include "physics/force_kernel.hpp"
#include "scene/scene.hpp"

namespace drumdem {

using DampingChoice = std::variant<NoDamping, LinearDashpot, ClippedLinearDashpot>;
using CohesionChoice = std::variant<NoCohesion, QuadraticWellCohesion>;

// The tangential effects come as one choice: rolling resistance is offered on top of static
// friction only (the scene refuses it otherwise), which keeps the kernels compiled to those
// the scenes can ask for.
template <class Friction, class Rolling = NoRollingResistance>
struct TangentialEffects {
  Friction friction;
  Rolling rolling{};
};
using FrictionChoice = std::variant<TangentialEffects<Frictionless>, TangentialEffects<CoulombSlipFriction>,
                                    TangentialEffects<CundallStrackFriction>,
                                    TangentialEffects<CundallStrackFriction, EpsdRollingResistance>>;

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
      [&](auto damping, auto tangential, auto cohesion) -> decltype(auto) {
        using Friction = decltype(tangential.friction);
        using Rolling = decltype(tangential.rolling);
        using Grain = ContactLaw<decltype(damping), Friction, decltype(cohesion), Rolling>;
        using Wall = ContactLaw<decltype(damping), Friction, NoCohesion, Rolling>;
        auto grain_law = wrap(Grain{spring, damping, tangential.friction, cohesion, tangential.rolling});
        auto wall_law = wrap(Wall{spring, damping, tangential.friction, NoCohesion{}, tangential.rolling});
        ForceKernel<decltype(grain_law), decltype(wall_law)> kernel(grain_law, wall_law, settings);
        return visit(kernel);
      },
      choice.damping, choice.friction, choice.cohesion);
}

}  // namespace drumdem
