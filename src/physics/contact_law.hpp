#pragma once
// A contact law is the composition of one effect of each kind, chosen by the scene once,
// before the time loop. An effect the scene does not call for is an empty type whose force
// folds away at compile time: no branch per contact, no field loaded for it.
#include "physics/contact_geometry.hpp"
#include "physics/effect_traits.hpp"
#include "physics/effects/normal_spring.hpp"

namespace drumdem {

template <class Damping, class Friction, class Cohesion>
struct ContactLaw {
  using damping_type = Damping;
  using friction_type = Friction;
  using cohesion_type = Cohesion;
  // Which torques the kernel must accumulate: derived from every effect kind, so a new kind (or
  // a new effect of an old kind) that turns the grains only has to say so in its own type.
  static constexpr bool has_tangential_force = any_sets_tangential_force<NormalSpring, Damping, Friction, Cohesion>;
  static constexpr bool has_couple = any_sets_couple<NormalSpring, Damping, Friction, Cohesion>;
  static constexpr bool has_torque = has_tangential_force || has_couple;
  static_assert(!(declares_has_torque<Damping> || declares_has_torque<Friction> || declares_has_torque<Cohesion>),
                "an effect declares sets_tangential_force or sets_couple, not has_torque (physics/effect_traits.hpp)");

  NormalSpring spring;
  Damping damping;
  Friction friction;
  Cohesion cohesion;

  // Largest gap (m) at which the law still exerts a force.
  double reach() const { return cohesion.reach(); }

  ContactForce evaluate(const ContactGeometry& c) const {
    // Without cohesion the kernel only hands over overlapping pairs (reach 0): no test at all.
    if constexpr (!Cohesion::acts_apart)
      return touching(c);
    else
      return c.gap < 0.0 ? touching(c) : apart(c);
  }

  // The two branches, also usable on their own (a reference solver extends each smoothly
  // across gap = 0 and switches between them at located events).
  ContactForce touching(const ContactGeometry& c) const {
    ContactForce f;
    const double spring_force = spring.normal_force(c);
    f.normal = spring_force + damping.normal_force(c, spring_force);
    friction.add_tangential(c, f);
    return f;
  }
  ContactForce apart(const ContactGeometry& c) const {
    ContactForce f;
    f.normal = cohesion.normal_force(c);
    return f;
  }
};

}  // namespace drumdem
