#pragma once
// What an effect may declare about itself, so the kernel loads and stores only what the scene's
// effects use. Every flag defaults to false, so an effect that exerts no torque declares nothing:
//   static constexpr bool sets_tangential_force  it writes ContactForce::tangential_x/y, which
//                                                turns both grains by -R (n x F_t);
//   static constexpr bool sets_couple            it writes ContactForce::couple, a torque of its
//                                                own (+ on grain i, - on its partner);
//   static constexpr bool needs_rolling_kinematics  it reads ContactGeometry::rolling_*;
//   static constexpr bool needs_frame_rate       it reads ContactGeometry::frame_rate;
//   static constexpr bool needs_effective_mass   it reads ContactGeometry::root_effective_mass
//                                                (a dashpot);
//   struct State { double ...; } and state_name  it carries state with each contact (a spring):
//                                                the kernel keeps one State per listed pair and
//                                                one per grain for the wall, hands it to the
//                                                effect, keeps the change only on a committed
//                                                evaluation, zeroes it when the contact opens
//                                                and checkpoints it under state_name; with it
//   static State as_seen_from_partner(State)     the same contact's state with the two grains'
//                                                roles exchanged (a run that re-sorts its grains
//                                                can make the second grain the first).
// A contact law's flags are the OR over its effects (physics/contact_law.hpp); a law with none
// set skips the torque accumulation and the history arrays altogether.
namespace drumdem {

template <class Effect>
inline constexpr bool sets_tangential_force = requires {
  requires Effect::sets_tangential_force;
};

template <class Effect>
inline constexpr bool sets_couple = requires {
  requires Effect::sets_couple;
};

template <class Effect>
inline constexpr bool needs_rolling_kinematics = requires {
  requires Effect::needs_rolling_kinematics;
};

template <class Effect>
inline constexpr bool needs_frame_rate = requires {
  requires Effect::needs_frame_rate;
};

template <class Effect>
inline constexpr bool needs_effective_mass = requires {
  requires Effect::needs_effective_mass;
};

template <class Effect>
inline constexpr bool has_contact_state = requires {
  typename Effect::State;
};

// The state an effect carries with a contact; an empty type for an effect that carries none.
struct NoContactState {};
template <class Effect>
struct contact_state_of {
  using type = NoContactState;
};
template <class Effect>
requires has_contact_state<Effect>
struct contact_state_of<Effect> {
  using type = typename Effect::State;
};
template <class Effect>
using contact_state_t = typename contact_state_of<Effect>::type;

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
