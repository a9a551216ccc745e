#include "physics/kernel_factory.hpp"

namespace drumdem {

EffectChoice choose_effects(const Scene& scene) {
  EffectChoice choice{NoDamping{}, TangentialEffects<Frictionless>{}, NoCohesion{}};
  const auto& c = scene.contact;
  if (c.restitution < 1.0) {
    const LinearDashpot dashpot{dashpot_coefficient(c.restitution, c.stiffness)};
    if (c.clip_attractive)
      choice.damping = ClippedLinearDashpot{dashpot};
    else
      choice.damping = dashpot;
  }
  if (c.friction > 0.0) {
    if (c.friction_model == FrictionModel::coulomb_slip) {
      choice.friction = TangentialEffects<CoulombSlipFriction>{{c.friction}};
    } else {
      const double dashpot = c.restitution < 1.0 ? dashpot_coefficient(c.restitution, c.stiffness) : 0.0;
      const CundallStrackFriction spring{c.friction, c.tangential_stiffness(), c.tangential_damping_ratio * dashpot};
      if (scene.rolling.enabled())
        choice.friction = TangentialEffects<CundallStrackFriction, EpsdRollingResistance>{
            spring,
            {scene.rolling.friction, 2.25 * c.stiffness * scene.rolling.friction * scene.rolling.friction,
             scene.rolling.damping}};
      else
        choice.friction = TangentialEffects<CundallStrackFriction>{spring};
    }
  }
  if (scene.cohesion.enabled()) choice.cohesion = QuadraticWellCohesion{scene.cohesion_force(), scene.cohesion.range};
  return choice;
}

KernelSettings kernel_settings(const Scene& scene) {
  KernelSettings s;
  if (scene.drum) s.wall = DrumWall{scene.drum->radius, scene.drum->angular_velocity(), scene.drum->spin_up};
  s.gravity = Gravity{scene.gravity};
  s.max_radius = scene.max_radius();
  s.overlap_fault_fraction = scene.contact.overlap_fault_fraction;
  return s;
}

std::vector<std::string> active_effects(const Scene& scene) {
  const EffectChoice choice = choose_effects(scene);
  std::vector<std::string> out{"normal spring"};
  auto name_of = [](const auto& effect) { return std::string(std::decay_t<decltype(effect)>::name); };
  const std::string damping = std::visit(name_of, choice.damping);
  const std::string friction =
      std::visit([&](const auto& t) { return std::string(std::decay_t<decltype(t.friction)>::name); }, choice.friction);
  const std::string rolling =
      std::visit([&](const auto& t) { return std::string(std::decay_t<decltype(t.rolling)>::name); }, choice.friction);
  const std::string cohesion = std::visit(name_of, choice.cohesion);
  if (damping != "none") out.push_back("normal damping: " + damping);
  if (friction != "none") out.push_back("friction: " + friction);
  if (rolling != "none") out.push_back(rolling);
  if (cohesion != "none") out.push_back("cohesion: " + cohesion);
  if (scene.gravity > 0) out.push_back("gravity");
  if (scene.drum) out.push_back("rotating drum wall");
  return out;
}

}  // namespace drumdem
