// Long runs lose nothing: checkpoints, exact restart after SIGINT or SIGKILL at a random step,
// refused resumes, and numerical faults that leave the last good checkpoint intact.
#include <boost/test/unit_test.hpp>

#include "run_comparison.hpp"
#include "small_drum_pile.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <random>

#include <nlohmann/json.hpp>

#include "core/grain_order.hpp"
#include "integrators/integrators.hpp"
#include "integrators/simulation.hpp"
#include "io/checkpoint.hpp"
#include "scene/initial_state.hpp"

namespace {

// 200 grains, 2 s simulated: about two seconds of wall time, long enough to interrupt.
const std::string drum_scene = small_drum_scene("2.0", "50");

// A delay that lands the interruption at a different step each time the test runs, within the
// first 15-60% of a run as long as the straight one took (process start and settling included).
double random_delay(double straight_seconds) {
  std::random_device device;
  return std::uniform_real_distribution<double>(0.15, 0.6)(device) * straight_seconds;
}

// Starts `drumdem run scene --out dir`, sends it the signal after delay seconds, and reports
// its exit status as "exit N" in the output.
Result interrupt_run(const fs::path& scene, const fs::path& dir, const std::string& signal, double delay) {
  return shell("\"$DRUMDEM\" run " + scene.string() + " --out " + dir.string() +
               " --quiet --no-snapshot & pid=$!; sleep " + std::to_string(delay) + "; kill -" + signal +
               " $pid; wait $pid; echo \"exit $?\"");
}

struct StraightRun {
  fs::path scene = write_scene("restart-drum", drum_scene);
  fs::path dir = scratch("straight");
  double seconds = 0;  // wall time of the whole command
  StraightRun() {
    const auto started = std::chrono::steady_clock::now();
    const Result r = run_drumdem("run " + scene.string() + " --out " + dir.string() + " --quiet --no-snapshot");
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    BOOST_TEST_REQUIRE(r.status == 0, r.output);
  }
};

// The same drum with a settling stage of 1 s before t = 0 (about as long, in wall time, as its
// 0.6 s of rotation).
const std::string settling_scene = [] {
  std::string s = small_drum_scene("0.6", "50");
  s.replace(s.find("mass = 4e-6\n"), 12, "mass = 4e-6\nsettle = 1.0\n");
  return s;
}();

// Keeps the checkpoint of one step as a resume would read it back, and the grains of that step.
struct KeepCheckpointOfStep : drumdem::SimulationObserver {
  std::uint64_t step;
  std::optional<drumdem::ResumeState> kept;
  drumdem::Grains grains;
  explicit KeepCheckpointOfStep(std::uint64_t of_step) : step(of_step) {}
  void frame(const drumdem::Grains&, int, double) override {}
  void checkpoint(const drumdem::LoopState& s) override {
    if (s.step != step) return;
    kept = drumdem::ResumeState{s.step,         s.frames_written, s.force_evaluations, s.wall_seconds,
                                s.energy_bound, s.carried,        s.history,           s.largest_overlap};
    grains = s.grains;
  }
};

}  // namespace

BOOST_AUTO_TEST_SUITE(restart)

// Every scheme continues from a checkpoint held in memory (the LoopState the time loop hands its
// observer) to the bits of the run never stopped: the grains, the scheme's carried accelerations
// (read in the next step by velocity leapfrog and the two predicted leapfrogs), the contacts'
// springs (static friction and rolling resistance), re-sorted every 7 steps before and after the
// checkpoint, and the largest overlap. 400 steps of the settled small drum, resumed from step 200.
BOOST_AUTO_TEST_CASE_TEMPLATE(every_scheme_resumes_from_its_checkpoint_to_the_same_bits, Scheme,
                              alternatives_of<drumdem::AnyIntegrator>::type) {
  using namespace drumdem;
  const std::vector<Override> law = {{"contact.friction_model", "cundall-strack"}, {"rolling.friction", "0.1"}};
  const Grains pile = settled_small_drum(law, "0.1", "10").second;
  std::vector<Override> sets = law;
  sets.push_back({"integrator.scheme", Scheme::name});
  sets.push_back({"run.sort_every", "7"});
  const Scene scene = load_scene_from_string(small_drum_scene("0.002", "1000"), sets);  // a frame every 200 steps

  KeepCheckpointOfStep observer{200};
  Grains straight = pile;
  const SimulationReport whole = simulate(scene, straight, observer);
  BOOST_TEST_REQUIRE(!whole.fault);
  BOOST_TEST_REQUIRE(observer.kept.has_value());
  BOOST_TEST(!observer.kept->history.empty());  // the springs are part of what is carried

  NoFrames none;
  Grains resumed = observer.grains;
  const SimulationReport rest = simulate(scene, resumed, none, &*observer.kept);
  BOOST_TEST_REQUIRE(!rest.fault);
  BOOST_TEST(rest.started_at_step == 200u);
  BOOST_TEST(resumed.id == straight.id, boost::test_tools::per_element());
  BOOST_TEST(resumed.x == straight.x);
  BOOST_TEST(resumed.y == straight.y);
  BOOST_TEST(resumed.vx == straight.vx);
  BOOST_TEST(resumed.vy == straight.vy);
  BOOST_TEST(resumed.omega == straight.omega);
  BOOST_TEST(rest.force_evaluations == whole.force_evaluations);
  BOOST_TEST(rest.largest_overlap.fraction == whole.largest_overlap.fraction);
  BOOST_TEST(rest.largest_overlap.grain == whole.largest_overlap.grain);
}

// The largest overlap of the steps before a checkpoint is carried by it: the two grains of
// one_collision_scene (tests/run_comparison.hpp) meet in the first 100 steps and part, and the run
// resumed from step 400 reports that collision's overlap, as the run never stopped does, not none.
BOOST_AUTO_TEST_CASE(a_resumed_run_reports_the_largest_overlap_of_the_steps_before_its_checkpoint) {
  using namespace drumdem;
  const Scene scene = load_scene_from_string(one_collision_scene, {{"run.fps", "500"}});
  KeepCheckpointOfStep observer{400};
  Grains straight = initial_grains(scene);
  const SimulationReport whole = simulate(scene, straight, observer);
  BOOST_TEST_REQUIRE(!whole.fault);
  BOOST_TEST_REQUIRE(observer.kept.has_value());
  BOOST_TEST(whole.largest_overlap.fraction > 0.12);
  BOOST_TEST(whole.largest_overlap.fraction < 0.15);
  BOOST_TEST(whole.largest_overlap.time < 100 * 5e-6);
  NoFrames none;
  Grains resumed = observer.grains;
  const SimulationReport rest = simulate(scene, resumed, none, &*observer.kept);
  BOOST_TEST_REQUIRE(!rest.fault);
  BOOST_TEST(rest.started_at_step == 400u);
  BOOST_TEST(rest.largest_overlap.fraction == whole.largest_overlap.fraction);
  BOOST_TEST(rest.largest_overlap.grain == whole.largest_overlap.grain);
  BOOST_TEST(rest.largest_overlap.partner == whole.largest_overlap.partner);
  BOOST_TEST(rest.largest_overlap.time == whole.largest_overlap.time);
}

BOOST_AUTO_TEST_CASE(sigint_while_the_fill_settles_then_resume_settles_again_and_is_byte_identical,
                     *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("settling-drum", settling_scene);
  const fs::path straight = scratch("settling-straight");
  const Result done = run_drumdem("run " + scene.string() + " --out " + straight.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(done.status == 0, done.output);
  // How long the process takes to reach t = 0: the same scene with nothing to simulate after.
  const fs::path probe = scratch("settling-probe");
  const auto started = std::chrono::steady_clock::now();
  const Result settle_only = run_drumdem("run " + scene.string() + " --out " + probe.string() +
                                         " --set run.duration=0.02 --quiet --no-snapshot");
  const double settling_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  BOOST_TEST_REQUIRE(settle_only.status == 0, settle_only.output);

  // Wall times vary with the machine's load (ctest runs cases side by side): a signal meant for
  // the settling can land after t = 0. Such a landing is still checked (the resume must match),
  // the next delay is shortened, and the case fails unless two signals did land in the settling.
  std::random_device device;
  double latest = 0.6;
  int in_settling = 0;
  for (int attempt = 0; attempt < 6 && in_settling < 3; ++attempt) {
    // Somewhere in the settling: past the process start, before t = 0.
    const double delay = std::uniform_real_distribution<double>(0.25 * latest, latest)(device) * settling_seconds;
    const fs::path cut = scratch("settling-cut-" + std::to_string(attempt));
    const Result stop = interrupt_run(scene, cut, "INT", delay);
    BOOST_TEST_MESSAGE("SIGINT after " << delay << " s of " << settling_seconds << " s: " << stop.output);
    BOOST_TEST_REQUIRE(contains(stop.output, "exit 4"), stop.output);
    const auto interrupted = manifest(cut);
    if (!interrupted.contains("interrupted_during")) {
      latest *= 0.6;
      BOOST_TEST(interrupted["steps"] > 0);  // a time-loop interruption, resumed below like any other
      const Result resumed = run_drumdem("run --resume " + cut.string() + " --quiet --no-snapshot");
      BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
      expect_same_run(straight, cut, 31);
      continue;
    }
    ++in_settling;
    BOOST_TEST(contains(stop.output, "interrupted while the fill was settling"), stop.output);
    BOOST_TEST(interrupted["status"] == "interrupted");
    BOOST_TEST(interrupted["steps"] == 0);
    BOOST_TEST(!fs::exists(cut / "frames" / "frame_000000.csv"));  // no frame of a half-settled pile
    BOOST_TEST(drumdem::read_checkpoint(drumdem::checkpoint_path(cut)).settling_pending);

    const Result resumed = run_drumdem("run --resume " + cut.string() + " --quiet --no-snapshot");
    BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
    const auto finished = manifest(cut);
    BOOST_TEST(finished["status"] == "completed");
    BOOST_TEST(finished["resumes"][0]["from_step"] == 0);
    BOOST_TEST((finished.contains("resumes") && finished["resumes"][0].contains("from_stage")));
    BOOST_TEST(finished["force_evaluations"] == manifest(straight)["force_evaluations"]);
    BOOST_TEST(!drumdem::read_checkpoint(drumdem::checkpoint_path(cut)).settling_pending);
    expect_same_run(straight, cut, 31);
  }
  BOOST_TEST(in_settling >= 2, "only " << in_settling << " of the signals landed inside the settling");
}

BOOST_AUTO_TEST_CASE(sigint_at_a_random_step_then_resume_is_byte_identical, *boost::unit_test::label("integration")) {
  StraightRun straight;
  const fs::path cut = scratch("interrupted");
  const double delay = random_delay(straight.seconds);
  const Result stop = interrupt_run(straight.scene, cut, "INT", delay);
  BOOST_TEST_MESSAGE("SIGINT after " << delay << " s: " << stop.output);
  BOOST_TEST_REQUIRE(contains(stop.output, "exit 4"), stop.output);
  BOOST_TEST(contains(stop.output, "continue with: drumdem run --resume " + cut.string()), stop.output);
  const auto interrupted = manifest(cut);
  BOOST_TEST(interrupted["status"] == "interrupted");
  BOOST_TEST(interrupted["resume_command"] == "drumdem run --resume " + cut.string());
  const std::uint64_t stopped_at = interrupted["steps"];
  BOOST_TEST(stopped_at > 0u);
  BOOST_TEST(stopped_at < 400000u);
  BOOST_TEST(drumdem::read_checkpoint(drumdem::checkpoint_path(cut)).step == stopped_at);

  const Result resumed = run_drumdem("run --resume " + cut.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
  const auto done = manifest(cut);
  BOOST_TEST(done["status"] == "completed");
  BOOST_TEST(done["steps"] == 400000);
  BOOST_TEST(done["resumes"][0]["from_step"] == stopped_at);
  BOOST_TEST(done["resumes"][0]["time_loop_from_step"] == stopped_at);
  BOOST_TEST(done["force_evaluations"] == manifest(straight.dir)["force_evaluations"]);
  expect_same_run(straight.dir, cut);
}

BOOST_AUTO_TEST_CASE(sigkill_leaves_no_truncated_file_and_resume_is_byte_identical,
                     *boost::unit_test::label("integration")) {
  StraightRun straight;
  const fs::path killed = scratch("killed");
  const double delay = random_delay(straight.seconds);
  const Result kill = interrupt_run(straight.scene, killed, "KILL", delay);
  BOOST_TEST_MESSAGE("SIGKILL after " << delay << " s: " << kill.output);
  BOOST_TEST_REQUIRE(contains(kill.output, "exit 137"), kill.output);
  // Whatever is under a final name is complete: every frame has all its rows, the manifest parses.
  BOOST_TEST(manifest(killed)["status"] == "running");
  for (const auto& entry : fs::directory_iterator(killed / "frames")) {
    if (entry.path().extension() != ".csv" || entry.path().filename() == "index.csv") continue;
    const std::string text = slurp(entry.path());
    BOOST_TEST(std::count(text.begin(), text.end(), '\n') == 201, entry.path());
  }
  const auto checkpoint = drumdem::read_checkpoint(drumdem::checkpoint_path(killed));
  BOOST_TEST(checkpoint.grains.size() == 200u);
  BOOST_TEST(checkpoint.step > 0u);

  const Result resumed = run_drumdem("run --resume " + killed.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
  // The resume went on from the checkpoint, not from step 0: same work in all as the straight run.
  const auto done = manifest(killed);
  BOOST_TEST(done["resumes"][0]["from_step"] == checkpoint.step);
  BOOST_TEST(done["resumes"][0]["time_loop_from_step"] == checkpoint.step);
  BOOST_TEST(done["force_evaluations"] == manifest(straight.dir)["force_evaluations"]);
  expect_same_run(straight.dir, killed);
}

namespace {
// Starts `drumdem run scene --out dir`; once `file` (under dir) exists, sends the signal.
Result interrupt_run_when(const fs::path& scene, const fs::path& dir, const std::string& signal, const fs::path& file) {
  return shell("\"$DRUMDEM\" run " + scene.string() + " --out " + dir.string() +
               " --quiet --no-snapshot & pid=$!; until [ -e " + (dir / file).string() +
               " ] || ! kill -0 $pid 2> /dev/null; do sleep 0.005; done; kill -" + signal +
               " $pid; wait $pid; echo \"exit $?\"");
}
}  // namespace

BOOST_AUTO_TEST_CASE(sigint_and_sigkill_at_instants_spread_over_the_whole_process_then_the_resume_is_byte_identical,
                     *boost::unit_test::label("integration")) {
  // The drum with a settling stage: the process settles the fill first (about half its wall
  // time), then runs the time loop, writing a frame and a checkpoint every 4000 steps.
  const fs::path scene = write_scene("spread-drum", settling_scene);
  const fs::path straight = scratch("spread-straight");
  // The straight run, timed to its first frame (the end of the settling).
  const Result done = shell("start=$(date +%s.%N); \"$DRUMDEM\" run " + scene.string() + " --out " + straight.string() +
                            " --quiet --no-snapshot & pid=$!; until [ -e " + straight.string() +
                            "/frames/frame_000000.csv ]; do sleep 0.005; done; echo \"settled $(echo \"$(date "
                            "+%s.%N) - $start\" | bc)\"; wait $pid; echo \"exit $?\"");
  BOOST_TEST_REQUIRE(contains(done.output, "exit 0"), done.output);
  const double settling_seconds = std::stod(done.output.substr(done.output.find("settled ") + 8));
  const std::uint64_t straight_evaluations = manifest(straight)["force_evaluations"];

  int slot = 0, in_settling = 0, in_time_loop = 0;
  std::random_device device;
  // Checks an interrupted or killed run and its resume against the straight run.
  auto check = [&](const Result& stop, const fs::path& cut, const std::string& signal) {
    BOOST_TEST_MESSAGE("SIG" << signal << ": " << stop.output);
    if (contains(stop.output, "exit 0")) {  // the signal came after the run had ended
      expect_same_run(straight, cut, 31);
      return;
    }
    BOOST_TEST_REQUIRE(contains(stop.output, signal == "INT" ? "exit 4" : "exit 137"), stop.output);
    if (!fs::exists(drumdem::checkpoint_path(cut))) {
      // Killed before the first checkpoint (in the fill or its settling): nothing of the run is
      // kept, a resume says so and the run starts again.
      BOOST_TEST(signal == "KILL");
      ++in_settling;
      BOOST_TEST(run_drumdem("run --resume " + cut.string() + " --quiet --no-snapshot").status != 0);
      const Result again =
          run_drumdem("run " + scene.string() + " --out " + cut.string() + " --force --quiet --no-snapshot");
      BOOST_TEST_REQUIRE(again.status == 0, again.output);
      expect_same_run(straight, cut, 31);
      return;
    }
    const auto kept = drumdem::read_checkpoint(drumdem::checkpoint_path(cut));
    (kept.settling_pending ? in_settling : in_time_loop) += 1;
    const Result resumed = run_drumdem("run --resume " + cut.string() + " --quiet --no-snapshot");
    BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
    const auto finished = manifest(cut);
    BOOST_TEST(finished["status"] == "completed");
    BOOST_TEST(finished["resumes"][0]["from_step"] == kept.step);
    if (!kept.settling_pending) BOOST_TEST(finished["resumes"][0]["time_loop_from_step"] == kept.step);
    BOOST_TEST(finished["force_evaluations"] == straight_evaluations);
    expect_same_run(straight, cut, 31);
  };
  // In the settling: at a random instant of it, SIGINT and SIGKILL in turn, until two of each
  // landed there (a busy machine can stretch the process past them).
  for (int attempt = 0; attempt < 8 && in_settling < 4; ++attempt, ++slot) {
    const double delay = std::uniform_real_distribution<double>(0.1, 0.85)(device) * settling_seconds;
    const std::string signal = attempt % 2 == 0 ? "INT" : "KILL";
    const fs::path cut = scratch("spread-cut-" + std::to_string(slot));
    check(interrupt_run(scene, cut, signal, delay), cut, signal);
  }
  // In the time loop: as frame k reaches the disk, k spread over the run, both signals at each.
  for (int frame : {0, 7, 15, 22, 30}) {
    for (const std::string signal : {"INT", "KILL"}) {
      char name[32];
      std::snprintf(name, sizeof name, "frames/frame_%06d.csv", frame);
      const fs::path cut = scratch("spread-cut-" + std::to_string(slot++));
      check(interrupt_run_when(scene, cut, signal, name), cut, signal);
    }
  }
  BOOST_TEST_MESSAGE(in_settling << " signals landed before t = 0 or the first checkpoint, " << in_time_loop
                                 << " in the time loop");
  BOOST_TEST(in_settling >= 3);
  BOOST_TEST(in_time_loop >= 6);
}

BOOST_AUTO_TEST_CASE(a_resume_with_a_changed_scene_is_refused_naming_what_changed,
                     *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("short-drum", drum_scene);
  const fs::path run = scratch("short");
  BOOST_TEST_REQUIRE(
      run_drumdem("run " + scene.string() + " --out " + run.string() + " --quiet --no-snapshot --set run.duration=0.02")
          .status == 0);
  const Result changed = run_drumdem("run " + scene.string() + " --resume " + run.string() +
                                     " --set run.duration=0.04 --set contact.restitution=0.5 --set drum.rpm=20");
  BOOST_TEST(changed.status == 2);
  BOOST_TEST(contains(changed.output,
                      "the scene differs from the checkpoint's: contact.restitution is 0.5 now, 0.9 in the "
                      "checkpoint; drum.rpm is 20.0 now, 40.0 in the checkpoint"),
             changed.output);
  // Extending the run is allowed, and continues from the last step.
  const Result longer = run_drumdem("run --resume " + run.string() + " --set run.duration=0.04 --quiet --no-snapshot");
  BOOST_TEST(longer.status == 0, longer.output);
  BOOST_TEST(manifest(run)["steps"] == 8000);
  const Result shorter = run_drumdem("run --resume " + run.string() + " --set run.duration=0.01");
  BOOST_TEST(shorter.status == 2);
  BOOST_TEST(
      contains(shorter.output, "run.duration = 0.01 s ends before the checkpoint (t = 0.04 s); allowed: >= 0.04"),
      shorter.output);
}

BOOST_AUTO_TEST_CASE(a_damaged_or_missing_checkpoint_is_named, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("tiny-drum", drum_scene);
  const fs::path run = scratch("tiny");
  BOOST_TEST_REQUIRE(
      run_drumdem("run " + scene.string() + " --out " + run.string() + " --quiet --no-snapshot --set run.duration=0.01")
          .status == 0);
  std::string bytes = slurp(drumdem::checkpoint_path(run));
  bytes[bytes.size() / 2] ^= 0x10;
  std::ofstream(drumdem::checkpoint_path(run), std::ios::binary) << bytes;
  const Result damaged = run_drumdem("run --resume " + run.string());
  BOOST_TEST(damaged.status == 2);
  BOOST_TEST(contains(damaged.output,
                      "checkpoint " + drumdem::checkpoint_path(run).string() + " is damaged (checksum mismatch)"),
             damaged.output);
  std::ofstream(drumdem::checkpoint_path(run), std::ios::binary) << bytes.substr(0, 100);
  BOOST_TEST(contains(run_drumdem("run --resume " + run.string()).output, "is damaged"));
  fs::remove(drumdem::checkpoint_path(run));
  BOOST_TEST(contains(run_drumdem("run --resume " + run.string()).output, "no checkpoint at"));
}

BOOST_AUTO_TEST_CASE(checkpoint_round_trip_keeps_every_bit) {
  drumdem::Checkpoint c;
  c.scene_toml = "name = \"x\"\n";
  c.overrides = {"run.duration=2"};
  c.scene_origin = "x.toml";
  c.scheme = "euler";
  c.step = 123456789012ull;
  c.time = 0.1 + 0.2;
  c.frames_written = 17;
  c.force_evaluations = 99;
  c.wall_seconds = 1.5;
  c.grains.add(0.1, -0.2, 1e-300, -0.0, 3.0, 5e-4, 4e-6, 0.5);
  c.grains.add(1.0 / 3.0, 2.0, 4.0, 5.0, -6.0, 4.5e-4, 4e-6, 0.4);
  c.carried.resize(2);
  c.carried.ax[1] = -9.81;
  c.largest_overlap = {0.1 + 0.04, 1, -1, 1.0 / 7.0};
  const fs::path file = scratch("round-trip.bin");
  drumdem::write_checkpoint(file, c);
  const auto back = drumdem::read_checkpoint(file);
  BOOST_TEST(back.scene_toml == c.scene_toml);
  BOOST_TEST(back.overrides == c.overrides);
  BOOST_TEST(back.step == c.step);
  BOOST_TEST(back.time == c.time);
  BOOST_TEST(back.frames_written == 17);
  BOOST_TEST(back.grains.x == c.grains.x);
  BOOST_TEST(back.grains.inverse_inertia == c.grains.inverse_inertia);
  BOOST_TEST(std::signbit(back.grains.vy[0]));
  BOOST_TEST(back.carried.ax == c.carried.ax);
  BOOST_TEST(back.largest_overlap.fraction == c.largest_overlap.fraction);
  BOOST_TEST(back.largest_overlap.grain == 1);
  BOOST_TEST(back.largest_overlap.partner == -1);
  BOOST_TEST(back.largest_overlap.time == c.largest_overlap.time);
}

namespace {
// FNV-1a 64, written here from its definition (not drumdem's), to forge checkpoints with a
// valid checksum.
std::string with_checksum(std::string body) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
  for (int k = 0; k < 8; ++k) body.push_back(static_cast<char>((h >> (8 * k)) & 0xFF));
  return body;
}
std::string checkpoint_without_checksum(const drumdem::Checkpoint& c) {
  const std::string bytes = drumdem::checkpoint_bytes(c);
  return bytes.substr(0, bytes.size() - 8);
}
}  // namespace

BOOST_AUTO_TEST_CASE(the_checkpoint_is_versioned_and_little_endian_whatever_the_machine) {
  drumdem::Checkpoint c;
  c.grains.add(1.0, -2.0, 0, 0, 0, 5e-4, 4e-6, 0.5);
  const std::string bytes = drumdem::checkpoint_bytes(c);
  const std::size_t header_end = bytes.find('\n', bytes.find('\n') + 1);
  BOOST_TEST(bytes.substr(0, bytes.find('\n')) == "drumdem-checkpoint 4");
  const auto header = nlohmann::json::parse(bytes.substr(bytes.find('\n') + 1, header_end - bytes.find('\n') - 1));
  BOOST_TEST(header["byte_order"] == "little-endian");
  BOOST_TEST(header["arrays"].size() == 13u);
  BOOST_TEST(header["arrays"][0] == "x");
  BOOST_TEST(header["contact_fields"].empty());  // a checkpoint without contact history
  BOOST_TEST(header["contact_pairs"] == 0);
  // x = 1.0 is 0x3FF0000000000000: least significant byte first. y = -2.0 is 0xC000000000000000.
  const std::string one("\x00\x00\x00\x00\x00\x00\xF0\x3F", 8), minus_two("\x00\x00\x00\x00\x00\x00\x00\xC0", 8);
  BOOST_TEST(bytes.substr(header_end + 1, 8) == one);
  BOOST_TEST(bytes.substr(header_end + 1 + 8, 8) == minus_two);
  BOOST_TEST(bytes == with_checksum(checkpoint_without_checksum(c)));  // the checksum, little-endian too
}

BOOST_AUTO_TEST_CASE(an_unknown_version_a_foreign_array_list_or_a_hostile_grain_count_is_refused_by_name) {
  drumdem::Checkpoint c;
  c.grains.add(1.0, -2.0, 0, 0, 0, 5e-4, 4e-6, 0.5);
  const std::string body = checkpoint_without_checksum(c);
  auto refusal = [](const std::string& bytes) {
    const fs::path file = scratch("forged.bin");
    std::ofstream(file, std::ios::binary) << bytes;
    try {
      drumdem::read_checkpoint(file);
    } catch (const drumdem::CheckpointError& e) {
      return std::string(e.what());
    }
    return std::string("read without complaint");
  };
  std::string v5 = body;
  v5.replace(0, 20, "drumdem-checkpoint 5");
  BOOST_TEST(contains(refusal(with_checksum(v5)), "is format version '5'; this drumdem reads versions 1 to 4"),
             refusal(with_checksum(v5)));
  std::string foreign = body;
  foreign.replace(foreign.find("\"x\","), 4, "\"q\",");
  BOOST_TEST(contains(refusal(with_checksum(foreign)), "holds the arrays [\"q\",\"y\""),
             refusal(with_checksum(foreign)));
  std::string hostile = body;
  hostile.replace(hostile.find("\"grains\":1"), 10, "\"grains\":2305843009213693952");  // 2^61
  BOOST_TEST(contains(refusal(with_checksum(hostile)), "has the wrong size for its grain count"),
             refusal(with_checksum(hostile)));
  BOOST_TEST(contains(refusal(with_checksum(body)), "read without complaint"));  // the forging itself is sound
}

BOOST_AUTO_TEST_CASE(version_1_and_2_checkpoints_read_as_the_same_state_as_today_s,
                     *boost::unit_test::label("integration")) {
  // tests/fixtures/checkpoint-v1-two-grain.bin: the checkpoint drumdem 0.1 (format 1) wrote at the
  // end of `drumdem run scenes/two-grain.toml`; checkpoint-v2-two-grain.bin, the one format 2 wrote
  // (commit da5a791); today's run of the same scene writes format 4 (its grains in the order it
  // kept them, with their ids) and reads both as its own state, compared grain by grain in id order.
  const fs::path run = scratch("two-grain-today");
  const Result r = run_drumdem("run " + std::string(DRUMDEM_SOURCE_DIR) + "/scenes/two-grain.toml --out " +
                               run.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  BOOST_TEST(first_line(drumdem::checkpoint_path(run)) == "drumdem-checkpoint 4");
  auto now = drumdem::read_checkpoint(drumdem::checkpoint_path(run));
  drumdem::reorder(now.carried, drumdem::id_order(now.grains));
  drumdem::reorder(now.grains, drumdem::id_order(now.grains));
  for (const char* fixture : {"checkpoint-v1-two-grain.bin", "checkpoint-v2-two-grain.bin"}) {
    BOOST_TEST_CONTEXT(fixture) {
      const auto old = drumdem::read_checkpoint(fs::path(DRUMDEM_SOURCE_DIR) / "tests/fixtures" / fixture);
      BOOST_TEST(old.history.empty());
      BOOST_TEST(old.scene_toml == now.scene_toml);
      BOOST_TEST(old.scheme == now.scheme);
      BOOST_TEST(old.step == now.step);
      BOOST_TEST(old.step == 2000u);
      BOOST_TEST(old.time == now.time);
      BOOST_TEST(old.frames_written == now.frames_written);
      BOOST_TEST(old.force_evaluations == now.force_evaluations);
      BOOST_TEST(old.energy_bound == now.energy_bound);
      BOOST_TEST(old.grains.x == now.grains.x);
      BOOST_TEST(old.grains.vx == now.grains.vx);
      BOOST_TEST(old.grains.omega == now.grains.omega);
      BOOST_TEST(old.grains.inverse_inertia == now.grains.inverse_inertia);
      BOOST_TEST(old.carried.ax == now.carried.ax);
      BOOST_TEST(old.carried.alpha == now.carried.alpha);
    }
  }
}

BOOST_AUTO_TEST_CASE(energy_growth_stops_at_the_first_bad_step_and_keeps_the_last_good_checkpoint,
                     *boost::unit_test::label("integration")) {
  // A stiff contact under forward Euler: the grain bounces higher at each landing. In so stiff a
  // contact the overlap stays at a few percent of the radius while the energy runs away.
  const fs::path scene = write_scene("unstable", R"(
name = "unstable-stiff-contact"
[drum]
radius = 0.01
rpm = 0
[[grains]]
x = 0.0
y = -0.0095
radius = 5e-4
mass = 4e-6
[contact]
stiffness = 2e5
restitution = 1.0
[integrator]
scheme = "euler"
dt = 1e-6
[run]
duration = 2.0
fps = 100
)");
  const fs::path run = scratch("unstable-run");
  const Result r = run_drumdem("run " + scene.string() + " --out " + run.string() + " --allow-coarse-dt --quiet");
  BOOST_TEST(r.status == 3, r.output);
  BOOST_TEST(contains(r.output, "grain 0 has a specific kinetic energy of"), r.output);
  BOOST_TEST(contains(r.output, "energy is growing, the integration is unstable"), r.output);
  BOOST_TEST(contains(r.output, "euler is unstable at every dt on the grain-grain normal mode with this damping"),
             r.output);
  const auto m = manifest(run);
  BOOST_TEST(m["status"] == "failed");
  const std::uint64_t fault_step = m["fault"]["step"];
  const std::uint64_t checkpoint_step = m["fault"]["last_checkpoint_step"];
  BOOST_TEST(checkpoint_step < fault_step);
  BOOST_TEST(fault_step - checkpoint_step <= 10000u);  // one frame interval
  // The checkpoint is the last good state, and every frame up to it is listed and intact.
  BOOST_TEST(drumdem::read_checkpoint(drumdem::checkpoint_path(run)).step == checkpoint_step);
  const std::string index = slurp(run / "frames" / "index.csv");
  BOOST_TEST(std::count(index.begin(), index.end(), '\n') == static_cast<long>(checkpoint_step / 10000 + 2));
  // Resuming reproduces the same fault at the same step.
  const Result again = run_drumdem("run --resume " + run.string() + " --allow-coarse-dt --quiet");
  BOOST_TEST(again.status == 3);
  BOOST_TEST(manifest(run)["fault"]["step"] == fault_step);
}

BOOST_AUTO_TEST_SUITE_END()
