#pragma once
// A contact law is the composition of one effect of each kind, chosen by the scene once,
// before the time loop. An effect the scene does not call for is an empty type whose force
// folds away at compile time: no branch per contact, no field loaded for it.
#include "physics/contact_geometry.hpp"
#include "physics/effect_traits.hpp"
#include "physics/effects/normal_spring.hpp"
#include "physics/effects/rolling_resistance.hpp"

namespace drumdem {

template <class Damping, class Friction, class Cohesion, class Rolling = NoRollingResistance>
struct ContactLaw {
  using damping_type = Damping;
  using friction_type = Friction;
  using cohesion_type = Cohesion;
  using rolling_type = Rolling;
  // Which torques the kernel must accumulate: derived from every effect kind, so a new kind (or
  // a new effect of an old kind) that turns the grains only has to say so in its own type.
  static constexpr bool has_tangential_force =
      any_sets_tangential_force<NormalSpring, Damping, Friction, Cohesion, Rolling>;
  static constexpr bool has_couple = any_sets_couple<NormalSpring, Damping, Friction, Cohesion, Rolling>;
  static constexpr bool has_torque = has_tangential_force || has_couple;
  static constexpr bool needs_rolling_kinematics = drumdem::needs_rolling_kinematics<Rolling>;
  static constexpr bool needs_frame_rate = drumdem::needs_frame_rate<Friction>;
  static constexpr bool needs_effective_mass =
      drumdem::needs_effective_mass<Damping> || drumdem::needs_effective_mass<Friction> ||
      drumdem::needs_effective_mass<Cohesion> || drumdem::needs_effective_mass<Rolling>;
  static_assert(!(declares_has_torque<Damping> || declares_has_torque<Friction> || declares_has_torque<Cohesion> ||
                  declares_has_torque<Rolling>),
                "an effect declares sets_tangential_force or sets_couple, not has_torque (physics/effect_traits.hpp)");

  // What this law keeps with each contact: the state of each effect that carries one.
  struct State {
    [[no_unique_address]] contact_state_t<Friction> friction;
    [[no_unique_address]] contact_state_t<Rolling> rolling;
  };
  static constexpr bool has_state = has_contact_state<Friction> || has_contact_state<Rolling>;

  // Calls f(name, double&) for each number of a contact's state, in a fixed order (checkpoint).
  template <class S, class F>
  static void for_each_state_field(S& state, F&& f) {
    if constexpr (has_contact_state<Friction>) f(Friction::state_name, state.friction.spring);
    if constexpr (has_contact_state<Rolling>) f(Rolling::state_name, state.rolling.moment);
  }

  // The state with the pair's two grains exchanged (each effect says how its own reads).
  static State as_seen_from_partner(State s) {
    if constexpr (has_contact_state<Friction>) s.friction = Friction::as_seen_from_partner(s.friction);
    if constexpr (has_contact_state<Rolling>) s.rolling = Rolling::as_seen_from_partner(s.rolling);
    return s;
  }

  NormalSpring spring;
  Damping damping;
  Friction friction;
  Cohesion cohesion;
  [[no_unique_address]] Rolling rolling{};

  // Largest gap (m) at which the law still exerts a force.
  double reach() const { return cohesion.reach(); }

  // A law that carries no contact state.
  ContactForce evaluate(const ContactGeometry& c) const requires(!has_state) {
    State none;
    return evaluate(c, none, {});
  }

  // A law with contact state: `state` is the contact's, advanced by `advance` (nothing for an
  // evaluation that is not a committed step) and zeroed when the contact is open.
  ContactForce evaluate(const ContactGeometry& c, State& state, const HistoryAdvance& advance) const {
    // Without cohesion the kernel only hands over overlapping pairs (reach 0): no test at all.
    if constexpr (!Cohesion::acts_apart)
      return touching(c, state, advance);
    else if (c.gap < 0.0)
      return touching(c, state, advance);
    state = {};
    return apart(c);
  }

  // The two branches, also usable on their own (a reference solver extends each smoothly
  // across gap = 0 and switches between them at located events).
  ContactForce touching(const ContactGeometry& c) const requires(!has_state) {
    State none;
    return touching(c, none, {});
  }
  ContactForce touching(const ContactGeometry& c, State& state, const HistoryAdvance& advance) const {
    ContactForce f;
    const double spring_force = spring.normal_force(c);
    f.normal = spring_force + damping.normal_force(c, spring_force);
    if constexpr (has_contact_state<Friction>)
      friction.add_tangential(c, f, state.friction, advance);
    else
      friction.add_tangential(c, f);
    if constexpr (has_contact_state<Rolling>)
      rolling.add_couple(c, f, state.rolling, advance);
    else
      rolling.add_couple(c, f);
    return f;
  }
  ContactForce apart(const ContactGeometry& c) const {
    ContactForce f;
    f.normal = cohesion.normal_force(c);
    return f;
  }
};

}  // namespace drumdem
