#pragma once
// What an effect may declare about itself, so the kernel loads and stores only what the scene's
// effects use. Every flag defaults to false, so an effect that exerts no torque declares nothing:
//   static constexpr bool sets_tangential_force  it writes ContactForce::tangential_x/y, which
//                                                turns both grains by -R (n x F_t);
//   static constexpr bool sets_couple            it writes ContactForce::couple, a torque of its
//                                                own (+ on grain i, - on its partner).
// A contact law's flags are the OR over its effects (physics/contact_law.hpp); a law with none
// set skips the torque accumulation altogether.
namespace drumdem {

template <class Effect>
inline constexpr bool sets_tangential_force = requires {
  requires Effect::sets_tangential_force;
};

template <class Effect>
inline constexpr bool sets_couple = requires {
  requires Effect::sets_couple;
};

template <class... Effects>
inline constexpr bool any_sets_tangential_force = (sets_tangential_force<Effects> || ...);

template <class... Effects>
inline constexpr bool any_sets_couple = (sets_couple<Effects> || ...);

// The flags default to false, so a misspelt or outdated one would silently drop a torque: the
// old single flag `has_torque` is refused on an effect (a contact law derives it).
template <class Effect>
inline constexpr bool declares_has_torque = requires {
  Effect::has_torque;
};

}  // namespace drumdem
