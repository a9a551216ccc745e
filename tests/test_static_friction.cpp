// Contact history as state: static friction (Cundall-Strack) and rolling resistance keep their
// springs through neighbour-list rebuilds (any skin gives the same bits), only committed
// evaluations move them, the checkpoint carries them (exact resume after SIGINT and SIGKILL),
// and forged histories are refused by name. The closed forms live in the verification
// catalogue (group "static friction", tests/test_verify.cpp).
#include <boost/test/data/test_case.hpp>
#include <boost/test/unit_test.hpp>

#include "run_comparison.hpp"

#include <nlohmann/json.hpp>

#include "core/grain_order.hpp"
#include "integrators/integrators.hpp"
#include "io/checkpoint.hpp"
#include "physics/kernel_factory.hpp"
#include "physics/parallel.hpp"
#include "scene/initial_state.hpp"

namespace {

using namespace drumdem;

// Every scene here has a dashpot (restitution 0.9), and one of these friction laws: its kernels are
// compiled for them alone.
using FrictionTestLaws = OnlyLaws<laws::Thesis, laws::StaticFriction, laws::StaticFrictionRolling>;

// A 150-grain drum at 60 rpm with the requested friction model (and rolling resistance).
Scene drum_with(const std::string& model, double rolling) {
  Scene s;
  s.name = "history drum";
  s.gravity = 9.81;
  s.drum = DrumSpec{0.01, 60.0};
  s.fill = FillSpec{150, 5e-4, 0.1, 4e-6, 0, 0.5};
  s.contact.stiffness = 200.0;
  s.contact.restitution = 0.9;
  s.contact.friction = 0.6;
  s.contact.friction_model = model == "coulomb" ? FrictionModel::coulomb_slip : FrictionModel::cundall_strack;
  s.rolling.friction = rolling;
  s.integrator.dt = 5e-6;
  s.run.duration = 1;
  s.run.fps = 1;
  return s;
}

struct Outcome {
  Grains grains;
  ContactHistory history;
  std::uint64_t builds = 0;
  int sorts = 0;  // re-sorts that moved grains
};

// Steps the drum `steps` times with velocity leapfrog on a kernel with the given skin, on
// `threads` threads (every pass through the threaded blocks, however few the grains), and every
// `sort_every` steps (0: never) puts the grains in cell order as a run does (simulation.cpp).
Outcome run_drum(const Scene& s, double skin_fraction, int steps, int threads = 1, int sort_every = 0) {
  Outcome out{initial_grains(s), {}, 0};
  const std::size_t threshold = parallel_grains;
  parallel_grains = 1;
  use_threads(threads);
  with_force_kernel_among<FrictionTestLaws>(s, [&](auto& kernel) {
    auto settings = kernel.settings();
    settings.skin_fraction = skin_fraction;
    std::decay_t<decltype(kernel)> tuned(kernel.grain_law(), kernel.wall_law(), settings);
    VelocityLeapfrog scheme;
    scheme.start(out.grains, tuned, 0.0);
    for (int step = 0; step < steps; ++step) {
      scheme.step(out.grains, tuned, step * s.integrator.dt, s.integrator.dt);
      if (sort_every == 0 || (step + 1) % sort_every != 0) continue;
      const GrainOrder order = tuned.cell_order(out.grains);
      if (is_identity(order)) continue;
      reorder(out.grains, order);
      reorder(scheme.acc, order);
      tuned.grains_reordered(order);
      ++out.sorts;
    }
    out.history = tuned.history();
    out.builds = tuned.neighbours().builds();
    return 0;
  });
  parallel_grains = threshold;
  use_threads(1);
  return out;
}

// Two runs' grains (positions, velocities, spins) and contact springs, bit for bit.
void expect_same_grains_and_springs(const Outcome& a, const Outcome& b) {
  BOOST_TEST(a.grains.x == b.grains.x);
  BOOST_TEST(a.grains.vx == b.grains.vx);
  BOOST_TEST(a.grains.omega == b.grains.omega);
  BOOST_TEST(a.history.first == b.history.first);
  BOOST_TEST(a.history.second == b.history.second);
  BOOST_TEST(a.history.pair_values == b.history.pair_values);
  BOOST_TEST(a.history.wall_values == b.history.wall_values);
}

const std::vector<std::pair<std::string, double>> stateful_laws{{"cundall-strack", 0.0}, {"cundall-strack", 0.1}};

}  // namespace

BOOST_AUTO_TEST_SUITE(static_friction)

// The springs follow their pairs through every rebuild: a 5% and a 50% skin rebuild the list at
// different steps (counted), and give the same grains and the same contact history, bit for bit.
BOOST_DATA_TEST_CASE(the_skin_does_not_change_a_bit_with_contact_history, boost::unit_test::data::make({0, 1}), law) {
  const Scene s = drum_with(stateful_laws[law].first, stateful_laws[law].second);
  const Outcome thin = run_drum(s, 0.05, 4000), thick = run_drum(s, 0.5, 4000);
  BOOST_TEST_MESSAGE("builds: " << thin.builds << " (skin 0.05 R), " << thick.builds
                                << " (0.5 R); contacts with history: " << thin.history.pairs());
  BOOST_TEST(thin.builds > 2 * thick.builds);
  BOOST_TEST(thin.history.pairs() > 40u);  // measured 73-85: the falling pile is in contact, there is history to lose
  expect_same_grains_and_springs(thin, thick);
  BOOST_TEST(thin.history.fields == (law == 0 ? std::vector<std::string>{"tangential_spring"}
                                              : std::vector<std::string>{"tangential_spring", "rolling_moment"}));
}

// The same through re-sorts and threads, which the test above does not take: the grains put in
// cell order every 250 steps (each re-sort hands the springs to the grains' new places and
// rebuilds the list) and the kernel's threaded blocks on 2 threads, for both skins. Every run
// must give the one-thread, 0.5-skin run's grains and springs, bit for bit.
BOOST_DATA_TEST_CASE(the_skin_does_not_change_a_bit_through_re_sorts_on_threads, boost::unit_test::data::make({0, 1}),
                     law) {
  const Scene s = drum_with(stateful_laws[law].first, stateful_laws[law].second);
  const Outcome reference = run_drum(s, 0.5, 4000, 1, 250);
  BOOST_TEST_MESSAGE("re-sorts that moved grains: " << reference.sorts
                                                    << " of 16; builds (skin 0.5 R): " << reference.builds);
  BOOST_TEST(reference.sorts >= 4);  // the falling pile mixes: the sorts move grains
  BOOST_TEST(reference.grains.id != initial_grains(s).id);
  BOOST_TEST(reference.history.pairs() > 40u);
  for (const double skin : {0.05, 0.5})
    for (const int threads : {1, 2}) {
      if (skin == 0.5 && threads == 1) continue;
      BOOST_TEST_CONTEXT("skin " << skin << " R, " << threads << " threads") {
        const Outcome other = run_drum(s, skin, 4000, threads, 250);
        if (skin == 0.05) BOOST_TEST(other.builds > 2 * reference.builds);
        BOOST_TEST(other.sorts == reference.sorts);
        BOOST_TEST(other.grains.id == reference.grains.id);
        expect_same_grains_and_springs(other, reference);
      }
    }
}

// The slip-only law carries nothing; the spring law carries one number per contact, and the
// history changes the motion (a law that ignored its springs would pass the skin test too).
BOOST_AUTO_TEST_CASE(static_friction_moves_the_grains_differently_from_slip_only) {
  const Outcome slip = run_drum(drum_with("coulomb", 0), 0.2, 2000);
  const Outcome spring = run_drum(drum_with("cundall-strack", 0), 0.2, 2000);
  BOOST_TEST(slip.history.empty());
  BOOST_TEST(slip.history.fields.empty());
  BOOST_TEST(spring.grains.x != slip.grains.x);
}

// Only a committed evaluation moves the springs: a trial evaluation (a scheme's start-up, a
// reference solver's trial state, a diagnostic) reads the forces and leaves the history as it was.
BOOST_AUTO_TEST_CASE(a_trial_evaluation_leaves_the_contact_history_untouched) {
  const Scene s = drum_with("cundall-strack", 0.1);
  Grains g = initial_grains(s);
  with_force_kernel_among<FrictionTestLaws>(s, [&](auto& kernel) {
    VelocityLeapfrog scheme;
    scheme.start(g, kernel, 0.0);
    for (int step = 0; step < 3000; ++step) scheme.step(g, kernel, step * s.integrator.dt, s.integrator.dt);
    const ContactHistory before = kernel.history();
    BOOST_TEST_REQUIRE(before.pairs() > 50u);
    Accelerations a;
    Grains moved = g;
    for (auto& v : moved.vx) v += 0.01;  // a different state: a committed evaluation would change the springs
    kernel.compute(moved, Evaluation::trial(1.0), a);
    kernel.compute(moved, Evaluation::trial(1.0), a);
    const ContactHistory after = kernel.history();
    BOOST_TEST(after.pair_values == before.pair_values);
    BOOST_TEST(after.wall_values == before.wall_values);
    kernel.compute(moved, Evaluation::step(1.0, s.integrator.dt, 1.0, s.integrator.dt, 0.5), a);
    BOOST_TEST(kernel.history().pair_values != before.pair_values);
    return 0;
  });
}

// The rolling couple between two grains, against hand-computed values: equal disks spinning
// oppositely (w_i = w, w_j = -w) slip nowhere (u_t = -R(w_i + w_j) = 0) but roll at w_r = 2w.
// One committed evaluation of a new contact: M_k = -dt k_r w_r (the contact is taken as closed
// for the whole first step, its surfaces not approaching), M_d = -2 zeta_r sqrt(I_r k_r) w_r,
// with k_r = 2.25 k_n mu_r^2 R_r^2, R_r = R/2, I_r = I/2; +M on grain 0, -M on grain 1.
BOOST_AUTO_TEST_CASE(the_rolling_couple_between_two_grains_matches_its_closed_form) {
  const double r = 5e-4, m = 4e-6, k = 200, w = 10, overlap = 1e-6, dt = 5e-6, mu_r = 0.1, zeta_r = 0.3;
  Scene s;
  s.gravity = 0;
  s.contact.stiffness = k;
  s.contact.restitution = 0.9;
  s.contact.friction = 0.6;
  s.contact.friction_model = FrictionModel::cundall_strack;
  s.rolling = {mu_r, zeta_r};
  s.integrator.dt = dt;
  s.grains = {{-(r - overlap / 2), 0, 0, 0, w, r, m, 0.5}, {r - overlap / 2, 0, 0, 0, -w, r, m, 0.5}};
  Grains g = initial_grains(s);
  Accelerations a;
  with_force_kernel_among<FrictionTestLaws>(s, [&](auto& kernel) {
    kernel.compute(g, Evaluation::step(0.0, dt, 1.0, dt, 0.5), a);
    return 0;
  });
  const double inertia = 0.5 * m * r * r, rolling_radius = r / 2, rolling_inertia = inertia / 2;
  const double k_r = 2.25 * k * mu_r * mu_r * rolling_radius * rolling_radius;
  const double couple = -dt * k_r * 2 * w - 2 * zeta_r * std::sqrt(rolling_inertia * k_r) * 2 * w;
  BOOST_TEST(a.alpha[0] == couple / inertia, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(a.alpha[1] == -couple / inertia, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(a.alpha[0] < 0);  // the couple resists the relative rotation
}

// On a turning drum the rolling rate is the grain's spin relative to the wall's, w_i - w_d: a
// grain at rest on the wall of a drum at 60 rpm feels the couple of w_r = -w_d. It is isolated
// as the difference of the same evaluation with and without rolling resistance (the tangential
// force and its torque are the same in both).
BOOST_AUTO_TEST_CASE(the_wall_rolling_couple_uses_the_spin_relative_to_the_turning_drum) {
  const double r = 5e-4, m = 4e-6, k = 200, dt = 5e-6, mu_r = 0.1, zeta_r = 0.3, drum = 0.01;
  Scene s;
  s.gravity = 0;
  s.drum = DrumSpec{drum, 60.0};
  s.contact.stiffness = k;
  s.contact.restitution = 0.9;
  s.contact.friction = 0.6;
  s.contact.friction_model = FrictionModel::cundall_strack;
  s.integrator.dt = dt;
  s.grains = {{0, -(drum - r + 1e-6), 0, 0, 0, r, m, 0.5}};
  auto spin_up = [&](double rolling) {
    Scene with = s;
    with.rolling = {rolling, zeta_r};
    Grains g = initial_grains(with);
    Accelerations a;
    with_force_kernel_among<FrictionTestLaws>(with, [&](auto& kernel) {
      kernel.compute(g, Evaluation::step(0.0, dt, 1.0, dt, 0.5), a);
      return 0;
    });
    return a.alpha[0];
  };
  const double inertia = 0.5 * m * r * r, k_r = 2.25 * k * mu_r * mu_r * r * r;
  const double w_r = -s.drum->angular_velocity();
  const double couple = -dt * k_r * w_r - 2 * zeta_r * std::sqrt(inertia * k_r) * w_r;
  BOOST_TEST((spin_up(mu_r) - spin_up(0.0)) * inertia == couple, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(couple > 0);  // the drum turns counter-clockwise: the couple turns the grain with it
}

// A grain that leaves the wall leaves its wall spring behind: after a sticking impact and
// separation the wall state is zero again (a stale spring would load the next impact).
BOOST_AUTO_TEST_CASE(a_grain_leaving_the_wall_leaves_no_wall_spring) {
  const double r = 5e-4, m = 4e-6, drum = 0.01;
  Scene s;
  s.gravity = 0;
  s.drum = DrumSpec{drum, 0.0};
  s.contact.stiffness = 200;
  s.contact.restitution = 0.9;
  s.contact.friction = 0.6;
  s.contact.friction_model = FrictionModel::cundall_strack;
  s.rolling = {0.1, 0.3};
  s.integrator.dt = 5e-6;
  s.grains = {{0, -(drum - r - 1e-6), 0.02, -0.1, 0, r, m, 0.5}};
  Grains g = initial_grains(s);
  with_force_kernel_among<FrictionTestLaws>(s, [&](auto& kernel) {
    VelocityLeapfrog scheme;
    scheme.start(g, kernel, 0.0);
    bool touched = false, loaded = false;
    for (int step = 0; step < 2000; ++step) {
      scheme.step(g, kernel, step * s.integrator.dt, s.integrator.dt);
      const double gap = drum - std::hypot(g.x[0], g.y[0]) - r;
      if (gap < 0) {
        touched = true;
        const auto h = kernel.history();
        loaded = loaded || (h.wall_values.size() == 2 && h.wall_values[0] != 0.0);
      }
    }
    BOOST_TEST_REQUIRE(touched);
    BOOST_TEST(loaded);  // the spring was loaded during the impact
    const ContactHistory after = kernel.history();
    BOOST_TEST_REQUIRE(after.wall_values.size() == 2u);
    BOOST_TEST(after.wall_values[0] == 0.0);
    BOOST_TEST(after.wall_values[1] == 0.0);
    return 0;
  });
}

// A checkpoint holds the history bit for bit; a forged one is refused by name.
BOOST_AUTO_TEST_CASE(the_checkpoint_keeps_the_contact_history_and_refuses_a_forged_one) {
  Checkpoint c;
  c.scene_toml = "name = \"x\"";
  c.scheme = "velocity-leapfrog";
  c.grains.resize(3);
  c.carried.resize(3);
  c.history.fields = {"tangential_spring", "rolling_moment"};
  c.history.first = {0, 0, 1};
  c.history.second = {1, 2, 2};
  c.history.pair_values = {1e-7, -2e-9, 3.5e-8, 0.0, -1e-12, 4e-10};
  c.history.wall_values = {0, 0, 5e-8, 1e-9, 0, 0};
  const fs::path dir = scratch("history-checkpoint");
  fs::create_directories(dir);
  const fs::path file = dir / "checkpoint.bin";
  write_checkpoint(file, c);
  const Checkpoint back = read_checkpoint(file);
  BOOST_TEST(back.history.fields == c.history.fields);
  BOOST_TEST(back.history.first == c.history.first);
  BOOST_TEST(back.history.second == c.history.second);
  BOOST_TEST(back.history.pair_values == c.history.pair_values);
  BOOST_TEST(back.history.wall_values == c.history.wall_values);
  BOOST_TEST(slurp(file).rfind("drumdem-checkpoint 4\n", 0) == 0u);

  auto refused = [&](Checkpoint forged, const std::string& why) {
    write_checkpoint(file, forged);
    try {
      read_checkpoint(file);
    } catch (const CheckpointError& e) {
      BOOST_TEST(contains(e.what(), why), e.what());
      return;
    }
    BOOST_ERROR("a forged checkpoint was read: " << why);
  };
  Checkpoint out_of_range = c;
  out_of_range.history.second[2] = 7;
  refused(out_of_range, "names a contact with grain 7 of 3");
  Checkpoint unordered = c;
  std::swap(unordered.history.second[0], unordered.history.second[1]);
  refused(unordered, "out of canonical order");
  Checkpoint infinite = c;
  infinite.history.pair_values[3] = std::numeric_limits<double>::infinity();
  refused(infinite, "non-finite contact state");
}

// A checkpoint whose contact state is not the scene's law is refused when the kernel takes it.
BOOST_AUTO_TEST_CASE(a_history_of_another_law_is_refused_by_the_kernel) {
  const Scene s = drum_with("cundall-strack", 0.0);
  ContactHistory h;
  h.fields = {"tangential_spring", "rolling_moment"};
  h.first = {0};
  h.second = {1};
  h.pair_values = {1e-7, 1e-9};
  with_force_kernel_among<FrictionTestLaws>(s, [&](auto& kernel) {
    BOOST_CHECK_EXCEPTION(
        kernel.restore_history(h, 150, 10), std::invalid_argument, [](const std::invalid_argument& e) {
          return contains(e.what(),
                          "(tangential_spring, rolling_moment) is not what this scene's contact law carries "
                          "(tangential_spring)");
        });
    return 0;
  });
}

namespace {
// Starts `drumdem run scene --out dir`; once `file` (under dir) exists, sends the signal.
Result signal_when(const fs::path& scene, const fs::path& dir, const std::string& signal, const fs::path& file) {
  return shell("\"$DRUMDEM\" run " + scene.string() + " --out " + dir.string() +
               " --quiet --no-snapshot & pid=$!; until [ -e " + (dir / file).string() +
               " ] || ! kill -0 $pid 2> /dev/null; do sleep 0.005; done; kill -" + signal +
               " $pid; wait $pid; echo \"exit $?\"");
}
}  // namespace

// Peers' restarts lose their history or bring it back a step stale. Interrupted by SIGINT or
// killed by SIGKILL as frames spread over the run reach the disk, a run with static friction and
// rolling resistance resumes to frames byte-identical to the straight run's, from a checkpoint
// that holds its springs.
BOOST_AUTO_TEST_CASE(a_run_with_contact_history_resumes_byte_identical_after_sigint_and_sigkill,
                     *boost::unit_test::label("integration")) {
  std::string text = small_drum_scene("1.0", "50");
  text.replace(text.find("friction = 0.6\n"), 15, "friction = 0.6\nfriction_model = \"cundall-strack\"\n");
  text += "[rolling]\nfriction = 0.1\n";
  const fs::path scene = write_scene("history-drum", text);
  const fs::path straight = scratch("history-straight");
  const Result done = run_drumdem("run " + scene.string() + " --out " + straight.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(done.status == 0, done.output);
  const std::uint64_t evaluations = manifest(straight)["force_evaluations"];
  int slot = 0, resumed_with_history = 0;
  for (int frame : {3, 20, 40}) {
    for (const std::string signal : {"INT", "KILL"}) {
      char name[32];
      std::snprintf(name, sizeof name, "frames/frame_%06d.csv", frame);
      const fs::path cut = scratch("history-cut-" + std::to_string(slot++));
      const Result stop = signal_when(scene, cut, signal, name);
      BOOST_TEST_MESSAGE("SIG" << signal << " at frame " << frame << ": " << stop.output);
      BOOST_TEST_REQUIRE(contains(stop.output, signal == "INT" ? "exit 4" : "exit 137"), stop.output);
      const Checkpoint kept = read_checkpoint(checkpoint_path(cut));
      BOOST_TEST(kept.history.fields == (std::vector<std::string>{"tangential_spring", "rolling_moment"}));
      if (kept.step > 0 && kept.history.pairs() > 0) ++resumed_with_history;
      const Result resumed = run_drumdem("run --resume " + cut.string() + " --quiet --no-snapshot");
      BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
      const auto finished = manifest(cut);
      BOOST_TEST(finished["resumes"][0]["time_loop_from_step"] == kept.step);
      BOOST_TEST(finished["force_evaluations"] == evaluations);
      expect_same_run(straight, cut, 51);
    }
  }
  BOOST_TEST(resumed_with_history >= 4);
}

BOOST_AUTO_TEST_SUITE_END()
