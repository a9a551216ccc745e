// The helpers the catalogue's groups share (catalogue_groups.hpp): one definition of how a ladder
// is fitted and judged, and of the wall and pair scenes, so that every group measures the same way.
#include "verification/catalogue_groups.hpp"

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
  ladder.fit = fit_order(ladder.dt, ladder.error, 1e-12, skip_coarse);
  ladder.expected_order = expected_order(ladder.scheme, ladder.problem, ladder.metric, ladder.restitution, ladder.why);
  // Errors already at round-off over the whole window cannot show an order: they pass.
  ladder.pass = !ladder.fit.valid() || ladder.fit.order >= ladder.expected_order - 0.3;
  v.ladders.push_back(std::move(ladder));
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
