// The analytic head-on collision through the production kernel and integrators (MODEL.md §5).
// The full convergence study is `drumdem verify`; this pins the engine's headline accuracy.
// Every bound is the error measured on the development machine (given beside it) times a stated
// margin, so that a regression by a factor of a few fails here, not only in the golden ratchet.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>
#include <utility>

#include "integrators/integrators.hpp"
#include "verification/two_grain_collision.hpp"

using namespace drumdem;

namespace {
// Measured errors times this make the bounds below.
constexpr double margin = 2.5;
}  // namespace

BOOST_AUTO_TEST_SUITE(two_grain_collision)

BOOST_AUTO_TEST_CASE(leapfrogs_restitute_at_100_steps_within_their_measured_errors) {
  // N = 100, onset on a step end. Measured: |e - eps| (absolute), duration and peak overlap
  // (relative); first order, since the dashpot jumps at onset and end.
  struct Measured {
    const char* scheme;
    double eps, restitution, duration, peak;
  };
  for (const Measured& m : {Measured{"velocity-leapfrog", 0.9, 1.77e-3, 5.67e-4, 6.27e-4},
                            Measured{"velocity-leapfrog", 0.5, 3.45e-3, 3.34e-3, 2.71e-3},
                            Measured{"position-leapfrog", 0.9, 1.55e-4, 5.67e-4, 6.75e-4},
                            Measured{"position-leapfrog", 0.5, 3.61e-3, 3.34e-3, 4.50e-3}}) {
    CollisionSetup setup;
    setup.scheme = m.scheme;
    setup.restitution = m.eps;
    setup.steps_per_collision = 100;
    const CollisionOutcome out = collide(setup);
    BOOST_TEST_CONTEXT(m.scheme << " eps " << m.eps << ": measured " << out.restitution) {
      BOOST_TEST(std::abs(out.restitution - m.eps) < margin * m.restitution);
      BOOST_TEST(std::abs(out.contact_duration - out.expected_duration) < margin * m.duration * out.expected_duration);
      BOOST_TEST(std::abs(out.peak_overlap - out.expected_peak_overlap) < margin * m.peak * out.expected_peak_overlap);
    }
  }
}

BOOST_AUTO_TEST_CASE(elastic_collision_is_nearly_exact_for_the_leapfrogs) {
  // N = 100, onset on a step end. Measured |e - 1|: velocity leapfrog 2.02e-6 (order 3),
  // position leapfrog 8.35e-9 (order 4: its energy error returns to about zero after a
  // symmetric contact).
  for (const auto& [scheme, measured] :
       {std::pair{"velocity-leapfrog", 2.02e-6}, std::pair{"position-leapfrog", 8.35e-9}}) {
    CollisionSetup setup;
    setup.scheme = scheme;
    setup.restitution = 1.0;
    const CollisionOutcome out = collide(setup);
    BOOST_TEST_CONTEXT(scheme << ": measured " << out.restitution) {
      BOOST_TEST(std::abs(out.restitution - 1.0) < margin * measured);
    }
  }
}

BOOST_AUTO_TEST_CASE(errors_shrink_at_each_schemes_order_when_the_step_is_refined) {
  // eps 0.5, onset on a step end, N = 40 -> 320: the error must fall by 8^p / 1.5 at the
  // scheme's order p (order >= p - 0.2). Measured ratios: Euler 8.77, trapezoid 8.55,
  // velocity leapfrog 8.36, position leapfrog 8.34 (p = 1); velocity-leapfrog-predicted 66.0,
  // position-leapfrog-predicted 65.0 (p = 2).
  for (const std::string& scheme : integrator_names()) {
    const double order = scheme.find("-predicted") != std::string::npos ? 2.0 : 1.0;
    CollisionSetup coarse;
    coarse.scheme = scheme;
    coarse.restitution = 0.5;
    coarse.steps_per_collision = 40;
    CollisionSetup fine = coarse;
    fine.steps_per_collision = 320;
    const double e_coarse = std::abs(collide(coarse).restitution - 0.5);
    const double e_fine = std::abs(collide(fine).restitution - 0.5);
    BOOST_TEST_CONTEXT(scheme << ": error " << e_coarse << " at N=40, " << e_fine << " at N=320") {
      BOOST_TEST(e_fine < e_coarse / (std::pow(8.0, order) / 1.5));
    }
  }
}

BOOST_AUTO_TEST_CASE(predicted_variants_restitution_is_second_order) {
  // The README's claim: the dashpot jumps' O(dt) errors at onset and end cancel in the outgoing
  // velocity, leaving second order. Onset a third into a step, N = 80 -> 320: the error must
  // fall by at least 16 / 1.5 (order >= 1.71; the plain leapfrogs fall by 4). Measured ratios:
  // eps 0.9, 0.5, 0.1: velocity-leapfrog-predicted 16.1, 16.1, 15.1; position-leapfrog-predicted
  // 15.5, 16.0, 14.3.
  for (const char* scheme : {"velocity-leapfrog-predicted", "position-leapfrog-predicted"})
    for (double eps : {0.9, 0.5, 0.1}) {
      CollisionSetup coarse;
      coarse.scheme = scheme;
      coarse.restitution = eps;
      coarse.onset_phase = 1.0 / 3.0;
      coarse.steps_per_collision = 80;
      CollisionSetup fine = coarse;
      fine.steps_per_collision = 320;
      const double e_coarse = std::abs(collide(coarse).restitution - eps);
      const double e_fine = std::abs(collide(fine).restitution - eps);
      BOOST_TEST_CONTEXT(scheme << " eps " << eps << ": error " << e_coarse << " at N=80, " << e_fine << " at N=320") {
        BOOST_TEST(e_fine < e_coarse / (16.0 / 1.5));
      }
    }
}

BOOST_AUTO_TEST_SUITE_END()
