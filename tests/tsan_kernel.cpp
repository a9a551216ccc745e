// The threaded force kernel under ThreadSanitizer (scripts/tsan.sh; built only with DRUMDEM_TSAN):
// the laws that keep state with a contact (Cundall-Strack static friction with rolling resistance
// and cohesion; slip-only friction with cohesion) step the 400-grain small drum with every loop
// sent through the threaded passes, after a trial evaluation, re-sorted into cell order every 7
// steps, on 1, 2 and 3 threads (checked: the team gave that many, and the re-sorts moved grains);
// the grains and the contact history must come out bit for bit the same. Any race TSan sees is
// fatal (halt_on_error). Its own small program, linked against drumdem_core only and with one
// kernel type per law instantiated here, so the TSan build takes a few minutes instead of the whole
// project's (integrators/simulation.cpp compiles every scheme x law); the same passes run through
// simulate() in tests/test_threads.cpp.
#include <omp.h>

#include <cstdio>
#include <string>
#include <variant>
#include <vector>

#include "core/grain_order.hpp"
#include "integrators/position_leapfrog.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/parallel.hpp"
#include "physics/thread_team.hpp"
#include "scene/initial_state.hpp"
#include "scene/scene.hpp"

using namespace drumdem;

namespace {

struct Outcome {
  Grains grains;
  ContactHistory history;
  bool keeps_history;  // the law has state with a contact
  int team;            // the threads the team gave the run
  int sorts;           // re-sorts that moved grains
};

// The small drum's grains dropped into a pile for settle_steps on one thread (they touch: contacts
// with history), then `steps` more on each thread count of `teams` from that same state.
template <class Damping, class Tangential, class Cohesion>
std::vector<Outcome> run(const Scene& scene, int settle_steps, int steps, const std::vector<int>& teams) {
  const EffectChoice choice = choose_effects(scene);
  const auto& tangential = std::get<Tangential>(choice.friction);
  const NormalSpring spring{scene.contact.stiffness};
  using GrainLaw = ContactLaw<Damping, decltype(tangential.friction), Cohesion, decltype(tangential.rolling)>;
  using WallLaw = ContactLaw<Damping, decltype(tangential.friction), NoCohesion, decltype(tangential.rolling)>;
  using Kernel = ForceKernel<GrainLaw, WallLaw>;
  const Damping damping = std::get<Damping>(choice.damping);
  Kernel settled(
      GrainLaw{spring, damping, tangential.friction, std::get<Cohesion>(choice.cohesion), tangential.rolling},
      WallLaw{spring, damping, tangential.friction, NoCohesion{}, tangential.rolling}, kernel_settings(scene));
  Grains pile = initial_grains(scene);
  PositionLeapfrog settling;
  const double dt = scene.integrator.dt;
  for (int step = 0; step < settle_steps; ++step) settling.step(pile, settled, step * dt, dt);

  std::vector<Outcome> outcomes;
  const std::size_t threshold = parallel_grains;
  parallel_grains = 1;  // every loop through the threaded passes, whatever the grain count
  for (const int threads : teams) {
    Kernel kernel = settled;
    Grains g = pile;
    PositionLeapfrog scheme = settling;
    use_threads(threads);
    int team = 0, sorts = 0;
    ThreadTeam::shared().run(team_size(pile.size()), [&](int thread, int threads) {
      if (thread == 0) team = threads;
    });
    // A trial evaluation (the predicted schemes' start) on the threads: it must leave the
    // contacts' state as it found it.
    Accelerations trial;
    kernel.compute(g, Evaluation::trial(settle_steps * dt), trial);
    for (int step = settle_steps; step < settle_steps + steps; ++step) {
      scheme.step(g, kernel, step * dt, dt);
      if (step % 7 == 0) {
        const GrainOrder order = kernel.cell_order(g);
        if (!is_identity(order)) {
          reorder(g, order);
          reorder(scheme.acc, order);
          kernel.grains_reordered(order);
          ++sorts;
        }
      }
    }
    Grains in_ids;
    outcomes.push_back({in_id_order(g, in_ids), kernel.history(), Kernel::has_history, team, sorts});
  }
  parallel_grains = threshold;
  use_threads(1);
  return outcomes;
}

bool same(const Outcome& a, const Outcome& b) {
  const Grains &p = a.grains, &q = b.grains;
  return p.x == q.x && p.y == q.y && p.vx == q.vx && p.vy == q.vy && p.omega == q.omega &&
         a.history.pair_values == b.history.pair_values && a.history.wall_values == b.history.wall_values &&
         a.history.first == b.history.first && a.history.second == b.history.second;
}

template <class Damping, class Tangential, class Cohesion>
int check(const std::string& name, const std::vector<Override>& law) {
  std::vector<Override> sets = law;
  sets.push_back({"fill.settle", "0"});
  const Scene scene = load_scene(std::string(DRUMDEM_SOURCE_DIR) + "/scenes/small-drum.toml", sets);
  const std::vector<Outcome> runs = run<Damping, Tangential, Cohesion>(scene, 20000, 600, {1, 2, 3});
  const Outcome& one = runs[0];
  if (one.keeps_history && one.history.pairs() == 0) {
    std::printf("tsan_kernel: %s: no contact with history after settling: the check would see nothing\n", name.c_str());
    return 1;
  }
  int failures = 0;
  for (std::size_t k = 0; k < runs.size(); ++k)
    if (runs[k].team != static_cast<int>(k) + 1 || runs[k].sorts == 0) {
      std::printf(
          "tsan_kernel: %s: asked for %zu threads, the team gave %d, %d re-sorts: the check would see nothing\n",
          name.c_str(), k + 1, runs[k].team, runs[k].sorts);
      ++failures;
    }
  for (std::size_t k = 1; k < runs.size(); ++k) {
    const bool ok = same(one, runs[k]);
    std::printf("tsan_kernel: %s, %zu contacts with history: %zu threads %s 1 thread\n", name.c_str(),
                one.history.pairs(), k + 1, ok ? "give the same bits as" : "DIFFER from");
    failures += ok ? 0 : 1;
  }
  return failures;
}

}  // namespace

int main() {
  int failures = 0;
  failures +=
      check<LinearDashpot, TangentialEffects<CundallStrackFriction, EpsdRollingResistance>, QuadraticWellCohesion>(
          "cundall-strack + rolling + cohesion", {{"contact.friction_model", "cundall-strack"},
                                                  {"rolling.friction", "0.1"},
                                                  {"cohesion.bond", "10"},
                                                  {"cohesion.range", "5e-4"}});
  failures += check<LinearDashpot, TangentialEffects<CoulombSlipFriction>, QuadraticWellCohesion>(
      "slip-only + cohesion", {{"cohesion.bond", "10"}, {"cohesion.range", "5e-4"}});
  return failures == 0 ? 0 : 1;
}
