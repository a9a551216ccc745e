// Each contact effect against hand-computed values, and the laws every effect must obey.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <numbers>

#include "physics/contact_law.hpp"
#include "physics/effects/cohesion.hpp"
#include "physics/effects/coulomb_friction.hpp"
#include "physics/effects/drum_wall.hpp"
#include "physics/effects/normal_damping.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/linear_contact.hpp"

using namespace drumdem;

namespace {
ContactGeometry overlap_of(double gap, double normal_velocity = 0.0, double meff = 2e-6) {
  return {.gap = gap,
          .nx = 1.0,
          .ny = 0.0,
          .normal_velocity = normal_velocity,
          .slip_x = 0.0,
          .slip_y = 0.0,
          .effective_mass = meff};
}
}  // namespace

BOOST_AUTO_TEST_SUITE(effects)

BOOST_AUTO_TEST_CASE(normal_spring_is_linear_and_repulsive) {
  const NormalSpring spring{200.0};
  BOOST_TEST(spring.normal_force(overlap_of(-1e-5)) == 2e-3, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(spring.normal_force(overlap_of(-2e-5)) == 4e-3, boost::test_tools::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(dashpot_coefficient_restitutes_the_requested_epsilon) {
  // eta from the thesis formula, fed back into the closed-form restitution exp(-pi beta/omega).
  for (double eps : {0.99, 0.9, 0.5, 0.1, 0.01}) {
    for (double meff : {2e-6, 4e-6, 1e-3}) {
      const LinearContact c = linear_contact(200.0, eps, meff);
      BOOST_TEST(c.restitution() == eps, boost::test_tools::tolerance(1e-12));
    }
  }
  // Hand value: eps = 0.5, k = 200, m* = 2e-6: eta = -2 ln(0.5) sqrt(m* k / (ln^2 0.5 + pi^2)).
  const double l = std::log(0.5);
  const double expected = -2.0 * l * std::sqrt(2e-6 * 200.0 / (l * l + std::numbers::pi * std::numbers::pi));
  const LinearDashpot d{dashpot_coefficient(0.5, 200.0)};
  BOOST_TEST(d.eta(2e-6) == expected, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(expected == 8.6182e-3, boost::test_tools::tolerance(1e-4));
  // Approaching grains (d delta/dt < 0) are pushed apart.
  BOOST_TEST(d.normal_force(overlap_of(-1e-6, -0.1), 0.0) == expected * 0.1, boost::test_tools::tolerance(1e-14));
}

BOOST_AUTO_TEST_CASE(clipped_dashpot_never_attracts) {
  const ClippedLinearDashpot clipped{{dashpot_coefficient(0.5, 200.0)}};
  const NormalSpring spring{200.0};
  const auto c = overlap_of(-1e-7, 0.5);  // nearly separated and separating fast
  const double fs = spring.normal_force(c);
  BOOST_TEST(fs + clipped.dashpot.normal_force(c, fs) < 0.0);  // the unclipped sum attracts
  BOOST_TEST(fs + clipped.normal_force(c, fs) == 0.0);
  const auto slow = overlap_of(-1e-5, 1e-4);
  BOOST_TEST(clipped.normal_force(slow, spring.normal_force(slow)) ==
             clipped.dashpot.normal_force(slow, spring.normal_force(slow)));
}

BOOST_AUTO_TEST_CASE(cohesion_profile) {
  const QuadraticWellCohesion well{3.924e-4, 5e-4};
  auto at = [&](double gap) { return well.normal_force(overlap_of(gap)); };
  BOOST_TEST(std::abs(at(0.0)) < 1e-20);
  BOOST_TEST(at(2.5e-4) == -3.924e-4, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::abs(at(5e-4)) < 1e-20);
  BOOST_TEST(at(1.25e-4) == -0.75 * 3.924e-4, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(at(1.0e-4) < 0.0);  // attractive all through the well
  BOOST_TEST(well.reach() == 5e-4);
}

BOOST_AUTO_TEST_CASE(coulomb_friction_opposes_slip_with_mu_times_normal_force) {
  const CoulombSlipFriction friction{0.6};
  ContactGeometry c{.gap = -1e-5,
                    .nx = 1.0,
                    .ny = 0.0,
                    .normal_velocity = 0.0,
                    .slip_x = 0.0,
                    .slip_y = -0.3,
                    .effective_mass = 2e-6};  // slip along -y
  ContactForce f;
  f.normal = 2e-3;
  friction.add_tangential(c, f);
  BOOST_TEST(f.tangential_x == 0.0);
  BOOST_TEST(f.tangential_y == 0.6 * 2e-3, boost::test_tools::tolerance(1e-14));
  // No slip, no friction: the thesis's model has no static friction.
  ContactForce still;
  still.normal = 2e-3;
  friction.add_tangential(overlap_of(-1e-5), still);
  BOOST_TEST(still.tangential_x == 0.0);
  BOOST_TEST(still.tangential_y == 0.0);
}

BOOST_AUTO_TEST_CASE(drum_wall_geometry) {
  const DrumWall wall{0.05, 2.0};
  // A grain at the bottom, overlapping the wall by 1e-6 m, sliding in +x and spinning.
  const double r = 5e-4;
  const ContactGeometry c = wall.geometry(0.0, -(0.05 - r + 1e-6), 0.1, -0.2, 30.0, r, 4e-6);
  BOOST_TEST(c.gap == -1e-6, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(c.nx == 0.0);
  BOOST_TEST(c.ny == 1.0);
  BOOST_TEST(c.normal_velocity == -0.2);  // moving into the wall
  // slip = v + omega x (-n r) + omega_d x (n R) = 0.1 + r*30 - R*2 along x.
  BOOST_TEST(c.slip_x == 0.1 + r * 30.0 - 0.05 * 2.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.slip_y == 0.0);
  BOOST_TEST(c.effective_mass == 4e-6);
  BOOST_TEST(wall.touches(0.0495 * 0.0495 + 1e-9, r));
  BOOST_TEST(!wall.touches(0.04 * 0.04, r));
}

BOOST_AUTO_TEST_CASE(contact_law_composition_adds_only_chosen_effects) {
  const NormalSpring spring{200.0};
  ContactLaw<NoDamping, Frictionless, NoCohesion> bare{spring, {}, {}, {}};
  ContactLaw<LinearDashpot, CoulombSlipFriction, QuadraticWellCohesion> full{
      spring, {dashpot_coefficient(0.5, 200.0)}, {0.5}, {1e-3, 5e-4}};
  ContactGeometry c{.gap = -1e-5,
                    .nx = 0.0,
                    .ny = 1.0,
                    .normal_velocity = -0.05,
                    .slip_x = 0.2,
                    .slip_y = 0.0,
                    .effective_mass = 2e-6};
  const ContactForce b = bare.evaluate(c);
  BOOST_TEST(b.normal == 2e-3, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(b.tangential_x == 0.0);
  const ContactForce f = full.evaluate(c);
  const double fn = 2e-3 + LinearDashpot{dashpot_coefficient(0.5, 200.0)}.eta(2e-6) * 0.05;
  BOOST_TEST(f.normal == fn, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(f.tangential_x == -0.5 * fn, boost::test_tools::tolerance(1e-14));
  // Out of contact only cohesion acts.
  ContactGeometry apart = c;
  apart.gap = 2.5e-4;
  BOOST_TEST(full.evaluate(apart).normal == -1e-3, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(full.evaluate(apart).tangential_x == 0.0);
}

BOOST_AUTO_TEST_CASE(scene_choices_pick_effect_types) {
  Scene scene;
  scene.contact.stiffness = 200;
  scene.contact.restitution = 1.0;
  EffectChoice none = choose_effects(scene);
  BOOST_TEST(std::holds_alternative<NoDamping>(none.damping));
  BOOST_TEST(std::holds_alternative<TangentialEffects<Frictionless>>(none.friction));
  BOOST_TEST(std::holds_alternative<NoCohesion>(none.cohesion));
  scene.contact.restitution = 0.9;
  scene.contact.friction = 0.6;
  scene.cohesion = {10.0, 5e-4};
  scene.grains = {{.radius = 5e-4, .mass = 4e-6}};
  EffectChoice all = choose_effects(scene);
  BOOST_TEST(std::holds_alternative<LinearDashpot>(all.damping));
  BOOST_TEST(std::holds_alternative<TangentialEffects<CoulombSlipFriction>>(all.friction));
  BOOST_TEST(std::get<QuadraticWellCohesion>(all.cohesion).force_scale == 10.0 * 4e-6 * 9.81,
             boost::test_tools::tolerance(1e-14));
  scene.contact.clip_attractive = true;
  BOOST_TEST(std::holds_alternative<ClippedLinearDashpot>(choose_effects(scene).damping));
  // Static friction: k_t = (2/7) k_n and eta_t = eta_n / 2 by default; rolling resistance on top.
  scene.contact.friction_model = FrictionModel::cundall_strack;
  const auto spring = std::get<TangentialEffects<CundallStrackFriction>>(choose_effects(scene).friction).friction;
  BOOST_TEST(spring.stiffness == 200.0 * 2.0 / 7.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(spring.damping_coefficient == 0.5 * dashpot_coefficient(0.9, 200.0), boost::test_tools::tolerance(1e-15));
  BOOST_TEST(spring.coefficient == 0.6);
  scene.contact.tangential_stiffness_value = 80.0;
  scene.rolling.friction = 0.1;
  const auto both =
      std::get<TangentialEffects<CundallStrackFriction, EpsdRollingResistance>>(choose_effects(scene).friction);
  BOOST_TEST(both.friction.stiffness == 80.0);
  BOOST_TEST(both.rolling.stiffness_scale == 2.25 * 200.0 * 0.01, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(both.rolling.damping_ratio == 0.3);
}

BOOST_AUTO_TEST_SUITE_END()
