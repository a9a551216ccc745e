// The helpers the catalogue's groups share (catalogue_groups.hpp): one definition of how a ladder
// is fitted and judged, and of the wall and pair scenes, so that every group measures the same way.
#include "verification/catalogue_groups.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "verification/convergence.hpp"

namespace drumdem::catalogue {

Ladder make_ladder(const std::string& problem, const std::string& metric, const std::string& scheme, double eps,
                   double phase) {
  Ladder l;
  l.problem = problem;
  l.metric = metric;
  l.scheme = scheme;
  l.restitution = eps;
  l.onset_phase = phase;
  return l;
}

void add_ladder(Verification& v, Ladder ladder, int skip_coarse) {
  ladder.fit = fit_order(ladder.dt, ladder.error, round_off_floor, skip_coarse);
  ladder.expected_order =
      expected_order(ladder.scheme, ladder.problem, ladder.metric, ladder.restitution, ladder.onset_phase, ladder.why);
  ladder.verdict = judge_ladder(ladder, skip_coarse);
  ladder.pass = ladder.verdict.empty();
  v.ladders.push_back(std::move(ladder));
}

std::string judge_ladder(const Ladder& l, int skip_coarse) {
  if (l.error.empty() || l.error.size() != l.dt.size()) return "missing errors";
  for (double e : l.error)
    if (!std::isfinite(e) || e < 0) return "a NaN, infinite or negative error";
  if (l.fit.valid()) return l.fit.order >= l.expected_order - order_margin ? "" : "order below the expected one";
  // No order to fit: every error past the coarse levels is at round-off. That is a pass only
  // where the ladder states why the scheme is exact there.
  if (l.exact.empty()) return "errors at round-off and no stated reason for the scheme to be exact";
  for (std::size_t k = static_cast<std::size_t>(std::max(skip_coarse, 0)); k < l.error.size(); ++k)
    if (l.error[k] > round_off_floor) return "stated exact, but an error above round-off";
  return "";
}

Scene wall_scene(const std::string& scheme, double drum_radius, double gravity, double eps, double mu, double dt) {
  Scene s;
  s.name = "wall verification";
  s.gravity = gravity;
  s.drum = DrumSpec{drum_radius, 0.0};
  s.contact.stiffness = stiffness;
  s.contact.restitution = eps;
  s.contact.friction = mu;
  s.integrator.scheme = scheme;
  s.integrator.dt = dt;
  return s;
}

Scene pair_scene(double eps) {
  Scene s;
  s.name = "pair";
  s.gravity = 0.0;
  s.contact.stiffness = stiffness;
  s.contact.restitution = eps;
  s.integrator.dt = 1e-6;
  return s;
}

}  // namespace drumdem::catalogue
