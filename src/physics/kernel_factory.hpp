#pragma once
// Turns a scene into its force kernel, once, outside the time loop: each run-time choice
// (restitution 1 or not, clipping, mu = 0 or not, the friction model, rolling resistance,
// cohesion on or off) picks an effect type, and std::visit hands the caller a kernel whose
// contact law is that composition.
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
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

// Which grain laws (ContactLaw<Damping, Friction, Cohesion, Rolling>; the wall's follows) a visitor
// is compiled for. A run, a study and the verification take every law a scene can ask for.
struct EveryLaw {
  template <class GrainLaw>
  static constexpr bool offers = true;
};
// A test or a benchmark runs a few laws, and each law it compiles costs a kernel's compile time
// (tens of CPU-seconds): with_force_kernel_among<OnlyLaws<...>> compiles those alone and refuses
// a scene that asks for another.
template <class FirstLaw, class... OtherLaws>
struct OnlyLaws {
  using first = FirstLaw;
  template <class GrainLaw>
  static constexpr bool offers = std::is_same_v<GrainLaw, FirstLaw> || (std::is_same_v<GrainLaw, OtherLaws> || ...);
};

// The laws tests and benchmarks name most, each with a dashpot (restitution < 1, not clipped).
namespace laws {
using Thesis = ContactLaw<LinearDashpot, CoulombSlipFriction, NoCohesion>;  // slip-only Coulomb
using ThesisCohesive = ContactLaw<LinearDashpot, CoulombSlipFriction, QuadraticWellCohesion>;
using StaticFriction = ContactLaw<LinearDashpot, CundallStrackFriction, NoCohesion>;  // Cundall-Strack
using StaticFrictionRolling = ContactLaw<LinearDashpot, CundallStrackFriction, NoCohesion, EpsdRollingResistance>;
}  // namespace laws

// A law by its effects' names: "damping: linear dashpot; friction: none; cohesion: none; rolling: none".
template <class Law>
std::string law_name() {
  return std::string("damping: ") + Law::damping_type::name + "; friction: " + Law::friction_type::name +
         "; cohesion: " + Law::cohesion_type::name + "; rolling: " + Law::rolling_type::name;
}

template <class GrainLaw>
using WallLawOf = ContactLaw<typename GrainLaw::damping_type, typename GrainLaw::friction_type, NoCohesion,
                             typename GrainLaw::rolling_type>;

// The grain law of one alternative of each choice: what with_force_kernel_among compiles, and what
// an OnlyLaws is asked whether it offers.
template <class Damping, class Tangential, class Cohesion>
using GrainLawOf = ContactLaw<Damping, decltype(Tangential::friction), Cohesion, decltype(Tangential::rolling)>;

template <class Offered, class Visitor, class Wrap = UnwrappedLaw>
decltype(auto) with_force_kernel_among(const Scene& scene, Visitor&& visit, Wrap wrap = {}) {
  const EffectChoice choice = choose_effects(scene);
  const KernelSettings settings = kernel_settings(scene);
  const NormalSpring spring{scene.contact.stiffness};
  const auto build_and_visit = [&](auto damping, auto tangential, auto cohesion) -> decltype(auto) {
    using Grain = GrainLawOf<decltype(damping), decltype(tangential), decltype(cohesion)>;
    auto grain_law = wrap(Grain{spring, damping, tangential.friction, cohesion, tangential.rolling});
    auto wall_law = wrap(WallLawOf<Grain>{spring, damping, tangential.friction, NoCohesion{}, tangential.rolling});
    ForceKernel<decltype(grain_law), decltype(wall_law)> kernel(grain_law, wall_law, settings);
    return visit(kernel);
  };
  if constexpr (std::is_same_v<Offered, EveryLaw>) {
    return std::visit(build_and_visit, choice.damping, choice.friction, choice.cohesion);
  } else {
    // Every alternative returns what the first offered law's kernel gets back from the visitor;
    // the others only throw, and compile no kernel.
    using First = typename Offered::first;
    using FirstGrain = std::remove_cvref_t<std::invoke_result_t<Wrap&, const First&>>;
    using FirstWall = std::remove_cvref_t<std::invoke_result_t<Wrap&, const WallLawOf<First>&>>;
    using Result = decltype(visit(std::declval<ForceKernel<FirstGrain, FirstWall>&>()));
    return std::visit(
        [&](auto damping, auto tangential, auto cohesion) -> Result {
          using Grain = GrainLawOf<decltype(damping), decltype(tangential), decltype(cohesion)>;
          if constexpr (Offered::template offers<Grain>) {
            // As std::visit requires of the unrestricted visit: one type from every law's kernel.
            static_assert(std::is_same_v<decltype(build_and_visit(damping, tangential, cohesion)), Result>,
                          "the visitor returns another type for this law's kernel than for the first one's");
            return build_and_visit(damping, tangential, cohesion);
          } else {
            throw std::invalid_argument(
                "this program compiles a few contact laws only, and the scene asks for another (" + law_name<Grain>() +
                "); add it to the program's OnlyLaws");
          }
        },
        choice.damping, choice.friction, choice.cohesion);
  }
}

template <class Visitor, class Wrap = UnwrappedLaw>
decltype(auto) with_force_kernel(const Scene& scene, Visitor&& visit, Wrap wrap = {}) {
  return with_force_kernel_among<EveryLaw>(scene, std::forward<Visitor>(visit), wrap);
}

}  // namespace drumdem
