// Each contact effect against hand-computed values, and the laws every effect must obey.
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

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
          .root_effective_mass = std::sqrt(meff)};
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
                    .root_effective_mass = std::sqrt(2e-6)};  // slip along -y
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

// The law takes the slip's direction as sign(u . t) t (exact in 2D, where u lies along t),
// not u/|u|. Over random contacts, built as the kernel builds them (the relative velocity less
// its normal part), the force is mu |F_n| long, along t and against the slip, and it is the
// thesis's -mu |F_n| u/|u| to within the roundoff of u/|u| itself: u keeps the velocities'
// roundoff off the tangent, a relative error of order eps |v|/|u| that sign(u . t) t does not
// have. Measured: along t to 1.5e-16 (u/|u|: 4.3e-12), mu |F_n| long to 2.2e-16, the difference
// from u/|u| times |u|/|v| 6.1e-16 at most; bounds 1e-15 (about 5 eps).
BOOST_AUTO_TEST_CASE(coulomb_friction_is_mu_fn_along_the_tangent_against_the_slip) {
  const double mu = 0.6;
  const CoulombSlipFriction friction{mu};
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double off_tangent = 0.0, off_length = 0.0, off_thesis = 0.0;
  int against_slip = 0;
  const int contacts = 100000;
  for (int k = 0; k < contacts; ++k) {
    const double angle = 3.2 * uniform(random), nx = std::cos(angle), ny = std::sin(angle);
    const double dvx = uniform(random), dvy = uniform(random), spin = uniform(random);
    const double vn = dvx * nx + dvy * ny;
    ContactGeometry c{.gap = -1e-5,
                      .nx = nx,
                      .ny = ny,
                      .normal_velocity = vn,
                      .slip_x = dvx + spin * ny - vn * nx,
                      .slip_y = dvy - spin * nx - vn * ny,
                      .root_effective_mass = std::sqrt(2e-6)};
    ContactForce f;
    f.normal = 2e-3 * (1.0 + uniform(random));
    friction.add_tangential(c, f);
    const double limit = mu * std::abs(f.normal), force = std::hypot(f.tangential_x, f.tangential_y);
    off_tangent = std::max(off_tangent, std::abs(f.tangential_x * nx + f.tangential_y * ny) / limit);
    off_length = std::max(off_length, std::abs(force - limit) / limit);
    against_slip += f.tangential_x * c.slip_x + f.tangential_y * c.slip_y < 0.0;
    const double slip = std::hypot(c.slip_x, c.slip_y), velocities = std::max(std::hypot(dvx, dvy), std::abs(spin));
    const double thesis_x = -limit * c.slip_x / slip, thesis_y = -limit * c.slip_y / slip;
    off_thesis = std::max(off_thesis,
                          std::hypot(f.tangential_x - thesis_x, f.tangential_y - thesis_y) / limit * slip / velocities);
  }
  BOOST_TEST_MESSAGE("off the tangent " << off_tangent << ", off mu |F_n| " << off_length << ", off -mu |F_n| u/|u| "
                                        << off_thesis << " times |u|/|v|");
  BOOST_TEST(off_tangent < 1e-15);
  BOOST_TEST(off_length < 1e-15);
  BOOST_TEST(against_slip == contacts);
  BOOST_TEST(off_thesis < 1e-15);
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
  BOOST_TEST(c.root_effective_mass == std::sqrt(4e-6));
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
                    .root_effective_mass = std::sqrt(2e-6)};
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
