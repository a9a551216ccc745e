// The analytic two-grain collision ladders: restitution, duration, peak overlap and gap error of
// a head-on collision, and gap and velocity inside a contact, over a ladder of halved dt for
// every scheme, with the fitted order compared with the one stated before measuring. Why: a
// scheme's declared order is a claim that only a fitted slope can pin, and the two-grain
// collision has a closed form for every one of these metrics, measured through the production
// kernel and integrators; the onset phases and damped restitutions are where the dashpot's jumps
// at onset and end can cap the order. The overlay traces are the report's picture of the same
// collision at a coarse dt.
#include <cmath>
#include <string>
#include <vector>

#include "integrators/integrators.hpp"
#include "physics/linear_contact.hpp"
#include "verification/catalogue_groups.hpp"
#include "verification/two_grain_collision.hpp"

namespace drumdem::catalogue {

void collision_ladders(Verification& v, const VerificationOptions& o) {
  const std::vector<double> restitutions =
      o.quick ? std::vector<double>{0.9, 0.5} : std::vector<double>{1.0, 0.9, 0.5, 0.1};
  const std::vector<double> phases =
      o.quick ? std::vector<double>{1.0 / 3.0} : std::vector<double>{0.0, 1.0 / 3.0, 0.9};
  // N = 10 .. 5120; the order is fitted over the finest 5 levels (N = 320 .. 5120):
  // where an O(dt) onset error and an O(dt^2) error have opposite signs, the total passes
  // through zero at some coarse N, and a window that reaches back to it reads a false order.
  // Quick mode runs fewer restitutions and phases, not a shorter ladder: the coarse levels are
  // pre-asymptotic for some metrics.
  const int levels = 10;
  const int skip = 5;
  for (const auto& scheme : integrator_names())
    for (double eps : restitutions) {
      // In-contact problem.
      Ladder gap = make_ladder("in-contact", "gap at t_c/2", scheme, eps, -1);
      Ladder rate = make_ladder("in-contact", "velocity at t_c/2", scheme, eps, -1);
      for (int k = 0; k < levels; ++k) {
        CollisionSetup s;
        s.scheme = scheme;
        s.restitution = eps;
        s.steps_per_collision = 10 << k;
        s.in_contact_only = true;
        const CollisionOutcome out = collide(s);
        gap.record(s.steps_per_collision, out.dt, out.gap_error_end);
        rate.record(s.steps_per_collision, out.dt, out.velocity_error_end);
      }
      add_ladder(v, gap, skip);
      add_ladder(v, rate, skip);
      // Full collision, for each onset phase.
      for (double phase : phases) {
        Ladder e = make_ladder("collision", "restitution", scheme, eps, phase);
        Ladder d = make_ladder("collision", "duration", scheme, eps, phase);
        Ladder p = make_ladder("collision", "peak overlap", scheme, eps, phase);
        Ladder l = make_ladder("collision", "gap Linf", scheme, eps, phase);
        for (int k = 0; k < levels; ++k) {
          CollisionSetup s;
          s.scheme = scheme;
          s.restitution = eps;
          s.steps_per_collision = 10 << k;
          s.onset_phase = phase;
          const CollisionOutcome out = collide(s);
          const double n = s.steps_per_collision;
          e.record(n, out.dt, std::abs(out.restitution - out.expected_restitution));
          d.record(n, out.dt, std::abs(out.contact_duration - out.expected_duration) / out.expected_duration);
          p.record(n, out.dt, std::abs(out.peak_overlap - out.expected_peak_overlap) / out.expected_peak_overlap);
          l.record(n, out.dt, out.gap_error_linf);
        }
        for (const Ladder& x : {e, d, p, l}) add_ladder(v, x, skip);
      }
    }
}

void overlay_traces(Verification& v) {
  const double eps = 0.5, steps = 10;
  v.trace_restitution = eps;
  for (const auto& scheme : integrator_names()) {
    CollisionSetup s;
    s.scheme = scheme;
    s.restitution = eps;
    s.steps_per_collision = steps;
    s.onset_phase = 1.0 / 3.0;
    s.record_trace = true;
    const CollisionOutcome out = collide(s);
    v.traces.push_back({scheme, eps, steps, out.trace_time, out.trace_gap});
  }
  const LinearContact c = linear_contact(stiffness, eps, grain_mass / 2.0);
  for (int k = 0; k <= 400; ++k) {
    const double t = -0.2 * c.collision_time() + 1.4 * c.collision_time() * k / 400.0;
    v.analytic_time.push_back(t);
    // Approach at 0.2 m/s, the analytic contact, then separation at eps * 0.2 m/s.
    const double gap = t < 0 ? -0.2 * t : t > c.collision_time() ? 0.2 * eps * (t - c.collision_time()) : c.gap(t, 0.2);
    v.analytic_gap.push_back(gap);
  }
}

}  // namespace drumdem::catalogue
