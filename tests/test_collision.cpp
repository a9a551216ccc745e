// The analytic head-on collision through the production kernel and integrators (MODEL.md §5).
// The full convergence study is `drumdem verify`; this pins the engine's headline accuracy.
#include <boost/test/unit_test.hpp>

#include <cmath>

#include "integrators/integrators.hpp"
#include "verification/two_grain_collision.hpp"

using namespace drumdem;

BOOST_AUTO_TEST_SUITE(two_grain_collision)

BOOST_AUTO_TEST_CASE(leapfrogs_restitute_within_one_percent_at_100_steps) {
  for (const char* scheme : {"velocity-leapfrog", "position-leapfrog"})
    for (double eps : {0.9, 0.5}) {
      CollisionSetup setup;
      setup.scheme = scheme;
      setup.restitution = eps;
      setup.steps_per_collision = 100;
      const CollisionOutcome out = collide(setup);
      BOOST_TEST_CONTEXT(scheme << " eps " << eps << ": measured " << out.restitution) {
        BOOST_TEST(std::abs(out.restitution - eps) < 0.01 * eps);
        BOOST_TEST(std::abs(out.contact_duration - out.expected_duration) < 0.03 * out.expected_duration);
        BOOST_TEST(std::abs(out.peak_overlap - out.expected_peak_overlap) < 0.01 * out.expected_peak_overlap);
      }
    }
}

BOOST_AUTO_TEST_CASE(elastic_collision_is_nearly_exact_for_the_leapfrogs) {
  for (const char* scheme : {"velocity-leapfrog", "position-leapfrog"}) {
    CollisionSetup setup;
    setup.scheme = scheme;
    setup.restitution = 1.0;
    const CollisionOutcome out = collide(setup);
    BOOST_TEST_CONTEXT(scheme << ": measured " << out.restitution) {
      BOOST_TEST(std::abs(out.restitution - 1.0) < 1e-3);
    }
  }
}

BOOST_AUTO_TEST_CASE(errors_shrink_when_the_step_is_refined) {
  for (const std::string& scheme : integrator_names()) {
    CollisionSetup coarse;
    coarse.scheme = scheme;
    coarse.restitution = 0.5;
    coarse.steps_per_collision = 40;
    CollisionSetup fine = coarse;
    fine.steps_per_collision = 320;
    const double e_coarse = std::abs(collide(coarse).restitution - 0.5);
    const double e_fine = std::abs(collide(fine).restitution - 0.5);
    BOOST_TEST_CONTEXT(scheme << ": error " << e_coarse << " at N=40, " << e_fine << " at N=320") {
      BOOST_TEST(e_fine < e_coarse / 4.0);  // at least first order over a factor of 8
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
