// Faults of the disk and the process: the disk filling up, the directory taking no new file, the
// directory removed, a file-size limit, and SIGKILL in the middle of a checkpoint's rename. Each
// must leave the last good checkpoint readable and run.json saying what happened (where the
// directory still exists), and `drumdem run --resume` must then continue bit for bit.
// The faults are made by a preloaded library (faults/fault_injection.cpp), at chosen byte
// counts and rename calls, so each case is deterministic.
#include <boost/test/unit_test.hpp>

#include "run_comparison.hpp"

#include <sstream>

#include "io/checkpoint.hpp"

namespace {

// 200 grains, 0.6 s simulated, 31 frames with a checkpoint at each: under a second of wall time.
const std::string faults_scene = small_drum_scene("0.6", "50");
constexpr int frames = 31;

// `drumdem run` under the fault library with the given settings ("NAME=value ..."), its exit
// status appended to the output as "exit N".
Result run_under_faults(const std::string& settings, const fs::path& scene, const fs::path& dir) {
  return shell("LD_PRELOAD='" + std::string(DRUMDEM_FAULT_LIBRARY) + "' " + settings + " \"$DRUMDEM\" run " +
               scene.string() + " --out " + dir.string() + " --quiet --no-snapshot; echo \"exit $?\"");
}

// The uninterrupted run, with what the fault library counted of it.
struct StraightRun {
  fs::path scene = write_scene("faults-drum", faults_scene);
  fs::path dir = scratch("faults-straight");
  long long bytes = 0;    // written in all (files are rewritten: index, checkpoint, run.json)
  long long renames = 0;  // one per file written
  long long disk = 0;     // what its files take at the end
  StraightRun() {
    const fs::path report = scratch("faults-report.txt");
    const Result r = run_under_faults("DRUMDEM_FAULT_REPORT=" + report.string(), scene, dir);
    BOOST_TEST_REQUIRE(contains(r.output, "exit 0"), r.output);
    std::istringstream counts(slurp(report));
    std::string word;
    counts >> word >> bytes >> word >> renames;
    BOOST_TEST_REQUIRE(renames > 2 * frames);  // the library did see drumdem's writes
    for (const auto& entry : fs::recursive_directory_iterator(dir))
      if (entry.is_regular_file()) disk += static_cast<long long>(entry.file_size());
  }
};

// Shell words that make a directory vanish from under a running drumdem at one instant: a rename
// out of the way, then the removal. A plain `rm -rf` races with the run: it empties the directory
// entry by entry, a frame written meanwhile makes its last rmdir fail, and a write can fail
// half-way through it (frames/ gone, the directory not yet); CI met both.
std::string vanish(const fs::path& dir) {
  const std::string gone = dir.string() + ".vanished";
  return "mv " + dir.string() + " " + gone + " && rm -rf " + gone;
}

int temporaries_in(const fs::path& dir) {
  int count = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) count += entry.path().extension() == ".tmp";
  return count;
}

// What every fault that stops a run with a write error must leave: run.json saying so, naming the
// last checkpoint, which is readable and at that step; then a resume that continues from it and
// ends with the straight run's frames, bit for bit.
void expect_recorded_and_resumable(const StraightRun& straight, const fs::path& dir, const std::string& cause) {
  const auto m = manifest(dir);
  BOOST_TEST(m["status"] == "failed");
  BOOST_TEST_REQUIRE(m.contains("write_failure"), m.dump(1));
  BOOST_TEST(contains(m["write_failure"]["error"].get<std::string>(), cause), m["write_failure"].dump());
  BOOST_TEST(m["resume_command"] == "drumdem run --resume " + dir.string());
  const std::uint64_t last = m["write_failure"]["last_checkpoint_step"];
  BOOST_TEST(drumdem::read_checkpoint(drumdem::checkpoint_path(dir)).step == last);
  const Result resumed = run_drumdem("run --resume " + dir.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
  const auto done = manifest(dir);
  BOOST_TEST(done["status"] == "completed");
  BOOST_TEST(done["resumes"][0]["from_step"] == last);
  BOOST_TEST(done["resumes"][0]["time_loop_from_step"] == last);
  BOOST_TEST(done["force_evaluations"] == manifest(straight.dir)["force_evaluations"]);
  expect_same_run(straight.dir, dir, frames);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(faults)

BOOST_AUTO_TEST_CASE(a_full_disk_at_any_point_keeps_the_last_checkpoint_and_the_resume_is_byte_identical,
                     *boost::unit_test::label("integration")) {
  StraightRun straight;
  // Disks smaller than what the run leaves on one, so that each fills up at a different frame.
  for (double fraction : {0.2, 0.45, 0.7, 0.95}) {
    const auto capacity = static_cast<long long>(fraction * static_cast<double>(straight.disk));
    const fs::path dir = scratch("full-disk-" + std::to_string(capacity));
    const Result r = run_under_faults("DRUMDEM_FAULT_DISK_BYTES=" + std::to_string(capacity), straight.scene, dir);
    BOOST_TEST_MESSAGE("disk of " << capacity << " bytes: " << r.output);
    BOOST_TEST_REQUIRE(contains(r.output, "exit 3"), r.output);
    BOOST_TEST(contains(r.output, "No space left on device"), r.output);
    BOOST_TEST(contains(r.output, "continue with: drumdem run --resume " + dir.string()), r.output);
    BOOST_TEST(temporaries_in(dir) == 0);  // a failed write gives its space back
    const std::uint64_t last = manifest(dir)["write_failure"]["last_checkpoint_step"];
    BOOST_TEST(last > 0u);
    BOOST_TEST(last < 120000u);
    expect_recorded_and_resumable(straight, dir, "No space left on device");
  }
}

BOOST_AUTO_TEST_CASE(sigkill_during_a_checkpoint_rename_keeps_the_previous_one_and_the_resume_is_byte_identical,
                     *boost::unit_test::label("integration")) {
  StraightRun straight;
  for (int at : {2, 11, 25}) {  // the k-th checkpoint's rename; checkpoint k is at frame k - 1
    const fs::path dir = scratch("killed-at-rename-" + std::to_string(at));
    const Result r =
        run_under_faults("DRUMDEM_FAULT_RENAME_MATCH=checkpoint.bin DRUMDEM_FAULT_KILL_AT_RENAME=" + std::to_string(at),
                         straight.scene, dir);
    BOOST_TEST_REQUIRE(contains(r.output, "exit 137"), r.output);
    BOOST_TEST(manifest(dir)["status"] == "running");  // what a killed process leaves
    // The new checkpoint was complete but never renamed; the one before it is intact.
    const auto written = drumdem::read_checkpoint(dir / "checkpoint.bin.tmp");
    const auto kept = drumdem::read_checkpoint(drumdem::checkpoint_path(dir));
    BOOST_TEST(kept.frames_written == at - 1);
    BOOST_TEST(written.frames_written == at);
    BOOST_TEST(kept.step < written.step);
    const Result resumed = run_drumdem("run --resume " + dir.string() + " --quiet --no-snapshot");
    BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
    BOOST_TEST(manifest(dir)["resumes"][0]["from_step"] == kept.step);
    BOOST_TEST(!fs::exists(dir / "checkpoint.bin.tmp"));
    expect_same_run(straight.dir, dir, frames);
  }
}

// A run killed after its largest overlap, resumed from its checkpoint file, reports that overlap in
// run.json as the straight run does (the small drum's stays below the watch threshold, so the
// comparison in expect_same_run holds there for none): the two grains of one_collision_scene meet
// in the first 100 steps, and the run is killed at its fourth checkpoint's rename.
BOOST_AUTO_TEST_CASE(a_run_killed_after_its_largest_overlap_reports_it_once_resumed,
                     *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("one-collision", one_collision_scene);
  const fs::path straight = scratch("one-collision-straight");
  const Result done = run_drumdem("run " + scene.string() + " --out " + straight.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(done.status == 0, done.output);
  const auto expected = manifest(straight)["largest_overlap"];
  BOOST_TEST_REQUIRE(expected["fraction_of_radius"].is_number(), expected.dump());
  BOOST_TEST(expected["fraction_of_radius"].get<double>() > 0.12);
  const fs::path dir = scratch("one-collision-killed");
  const Result r =
      run_under_faults("DRUMDEM_FAULT_RENAME_MATCH=checkpoint.bin DRUMDEM_FAULT_KILL_AT_RENAME=4", scene, dir);
  BOOST_TEST_REQUIRE(contains(r.output, "exit 137"), r.output);
  const auto kept = drumdem::read_checkpoint(drumdem::checkpoint_path(dir));
  BOOST_TEST(kept.step >= 100u);  // after the collision
  BOOST_TEST(kept.step < 800u);
  const Result resumed = run_drumdem("run --resume " + dir.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
  BOOST_TEST(manifest(dir)["resumes"][0]["from_step"] == kept.step);
  BOOST_TEST(manifest(dir)["largest_overlap"].dump() == expected.dump());
}

BOOST_AUTO_TEST_CASE(sigkill_during_a_frame_rename_leaves_no_truncated_frame, *boost::unit_test::label("integration")) {
  StraightRun straight;
  const fs::path dir = scratch("killed-at-frame-rename");
  const Result r =
      run_under_faults("DRUMDEM_FAULT_RENAME_MATCH=.csv DRUMDEM_FAULT_KILL_AT_RENAME=20", straight.scene, dir);
  BOOST_TEST_REQUIRE(contains(r.output, "exit 137"), r.output);
  BOOST_TEST(temporaries_in(dir) == 1);
  const auto kept = drumdem::read_checkpoint(drumdem::checkpoint_path(dir));
  const Result resumed = run_drumdem("run --resume " + dir.string() + " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(resumed.status == 0, resumed.output);
  BOOST_TEST(manifest(dir)["resumes"][0]["from_step"] == kept.step);
  expect_same_run(straight.dir, dir, frames);  // the temporary is gone too
}

BOOST_AUTO_TEST_CASE(a_directory_that_stops_taking_files_is_recorded_in_run_json_and_resumable,
                     *boost::unit_test::label("integration")) {
  StraightRun straight;
  const fs::path dir = scratch("read-only");
  const Result r = run_under_faults("DRUMDEM_FAULT_READONLY_AFTER_RENAME=" + std::to_string(straight.renames / 2),
                                    straight.scene, dir);
  BOOST_TEST_REQUIRE(contains(r.output, "exit 3"), r.output);
  BOOST_TEST(contains(r.output, "Permission denied"), r.output);
  BOOST_TEST(!contains(r.output, "could not be updated"), r.output);  // run.json was rewritten in place
  expect_recorded_and_resumable(straight, dir, "Permission denied");
}

BOOST_AUTO_TEST_CASE(a_removed_output_directory_stops_the_run_with_a_message, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("removed-drum", small_drum_scene("5.0", "50"));
  const fs::path dir = scratch("removed");
  const Result r =
      shell("\"$DRUMDEM\" run " + scene.string() + " --out " + dir.string() +
            " --quiet --no-snapshot & pid=$!; for k in $(seq 200); do [ -f " + dir.string() +
            "/checkpoint.bin ] && break; sleep 0.05; done; " + vanish(dir) + "; wait $pid; echo \"exit $?\"");
  BOOST_TEST(contains(r.output, "exit 3"), r.output);
  BOOST_TEST(contains(r.output, "No such file or directory"), r.output);
  BOOST_TEST(contains(r.output, "the output directory " + dir.string() + " was removed during the run"), r.output);
}

BOOST_AUTO_TEST_CASE(a_removed_frames_folder_stops_the_run_with_a_message, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("removed-frames-drum", small_drum_scene("5.0", "50"));
  const fs::path dir = scratch("removed-frames");
  const Result r = shell("\"$DRUMDEM\" run " + scene.string() + " --out " + dir.string() +
                         " --quiet --no-snapshot & pid=$!; for k in $(seq 200); do [ -f " + dir.string() +
                         "/checkpoint.bin ] && break; sleep 0.05; done; " + vanish(dir / "frames") +
                         "; wait $pid; echo \"exit $?\"");
  BOOST_TEST(contains(r.output, "exit 3"), r.output);
  BOOST_TEST(contains(r.output, "the frames folder " + (dir / "frames").string() +
                                    " was removed during the run: the frames written so far are gone; run it again "
                                    "(with --force)"),
             r.output);
  const auto m = manifest(dir);
  BOOST_TEST(m["status"] == "failed");
  BOOST_TEST(m.contains("write_failure"), m.dump(1));
}

BOOST_AUTO_TEST_CASE(a_file_size_limit_is_a_write_error_not_a_killed_process, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("limited-drum", faults_scene);
  const fs::path dir = scratch("file-size-limit");
  // 8 KiB: run.json fits, the first frame (200 grains, ~25 kB) does not.
  const Result r = shell("ulimit -f 8; \"$DRUMDEM\" run " + scene.string() + " --out " + dir.string() +
                         " --quiet --no-snapshot; echo \"exit $?\"");
  BOOST_TEST(contains(r.output, "exit 3"), r.output);  // not 153, killed by SIGXFSZ
  BOOST_TEST(contains(r.output, "File too large"), r.output);
  BOOST_TEST(contains(r.output, "no checkpoint had been written yet: run it again (with --force)"), r.output);
  BOOST_TEST(manifest(dir)["status"] == "failed");
  BOOST_TEST(temporaries_in(dir) == 0);
}

BOOST_AUTO_TEST_SUITE_END()
