// `drumdem study` end to end on the small drum: outputs, resume after an interruption equals an
// uninterrupted study, MPI over two ranks equals one process, and bad study files are refused.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <algorithm>
#include <map>
#include <random>
#include <set>

#include <Eigen/Core>
#if __has_include(<gnu/libc-version.h>)
#include <gnu/libc-version.h>
#endif
#include <nlohmann/json.hpp>
#include <toml.hpp>

#include "app/build_fingerprint.hpp"
#include "drumdem/engine_fingerprint.hpp"
#include "physics/parallel.hpp"
#include "studies/study_file.hpp"

namespace {

// Two schemes x two dts on the 400-grain drum, 0.6 s per run: about ten seconds in all.
std::string small_study() {
  return std::string(R"(
name = "test-study"
scene = ")") +
         DRUMDEM_SOURCE_DIR + R"(/scenes/small-drum.toml"
allow_coarse_dt = true
seeds = [1]
verification = "none"

[set]
"run.duration" = 0.6
"run.transient" = 0.2
"fill.settle" = 0.1

[sweep]
"integrator.scheme" = ["position-leapfrog", "velocity-leapfrog"]
"integrator.dt" = [1e-5, 2e-5]

[reference]
"integrator.scheme" = "position-leapfrog"

[tolerance]
angle_global_deg = 2.0
surface_velocity = 0.02
velocity_profile = 0.02
)";
}

// points.csv without the columns that measure time: everything else must match bit for bit.
std::string without_timings(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::string line, out;
  std::vector<std::size_t> drop;
  bool header = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (header) {
      for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k] == "wall_seconds" || cells[k] == "grain_steps_per_second") drop.push_back(k);
      header = false;
    }
    for (std::size_t k = 0; k < cells.size(); ++k)
      if (std::find(drop.begin(), drop.end(), k) == drop.end()) out += cells[k] + ",";
    out += "\n";
  }
  return out;
}

// study.json's observables and errors of every configuration (timings and the text that quotes
// them left out).
nlohmann::json outcomes(const fs::path& dir) {
  const auto j = nlohmann::json::parse(slurp(dir / "study.json"));
  nlohmann::json out = nlohmann::json::array();
  for (const auto& c : j["configurations"]) out.push_back({c["settings"], c["status"], c["observables"], c["error"]});
  return out;
}

struct UninterruptedStudy {
  fs::path file = write_scene("test-study", small_study());
  fs::path dir = scratch("study-straight");
  Result result;
  UninterruptedStudy() {
    result = run_drumdem("study " + file.string() + " --out " + dir.string() + " --jobs 2 --select-dt --quiet");
    BOOST_TEST_REQUIRE(result.status == 0, result.output);
  }
};

}  // namespace

BOOST_AUTO_TEST_SUITE(study)

// The engine fingerprint decides whether a study reuses a finished run, so it is made from what
// a run's bits depend on besides the engine's sources and the compiler: the C library (as of the
// last configure, which every scripts/build.sh runs: after a glibc upgrade without one this test
// fails, saying the fingerprint is stale), the toml11 the scene reader was compiled against,
// Eigen's version and the link options.
BOOST_AUTO_TEST_CASE(the_engine_fingerprint_is_made_from_the_c_library_and_the_scene_reader_too,
                     *boost::unit_test::label("unit")) {
  const std::string made_from = drumdem::engine_fingerprint_build;
#ifdef __GLIBC__
  const std::string libc = std::string("; glibc ") + gnu_get_libc_version() + ";";
#else
  const std::string libc = "; libc unknown;";
#endif
  const std::string toml11 = "; toml11 " + std::to_string(TOML11_VERSION_MAJOR) + "." +
                             std::to_string(TOML11_VERSION_MINOR) + "." + std::to_string(TOML11_VERSION_PATCH) + ";";
  const std::string eigen = "; Eigen " + std::to_string(EIGEN_WORLD_VERSION) + "." +
                            std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION);
  BOOST_TEST(made_from.find(libc) != std::string::npos, made_from << " does not name " << libc);
  BOOST_TEST(made_from.find(toml11) != std::string::npos, made_from << " does not name " << toml11);
  BOOST_TEST_REQUIRE(made_from.size() >= eigen.size());
  BOOST_TEST(made_from.substr(made_from.size() - eigen.size()) == eigen, made_from << " does not end with " << eigen);
  BOOST_TEST(made_from.find("; link: ") != std::string::npos, made_from);
}

// Every study shipped in studies/ loads (its keys and sweeps, and every point's scene with its
// overrides: load_study refuses a point whose scene is refused) and states what it costs. A
// shipped study broken by a renamed scene key or a narrowed range would otherwise show only when
// someone runs it.
BOOST_AUTO_TEST_CASE(every_shipped_study_loads_and_states_its_run_time, *boost::unit_test::label("unit")) {
  std::set<std::string> loaded;
  for (const auto& e : fs::directory_iterator(fs::path(DRUMDEM_SOURCE_DIR) / "studies")) {
    if (e.path().extension() != ".toml") continue;
    const std::string name = e.path().filename().string();
    try {
      const drumdem::Study s = drumdem::load_study(e.path());
      BOOST_TEST(!s.points.empty(), name);
      BOOST_TEST(!s.expected_run_time.empty(), name << " gives no expected_run_time");
      loaded.insert(name);
    } catch (const std::exception& x) {
      BOOST_ERROR(name << " is refused: " << x.what());
    }
  }
  BOOST_TEST(loaded.count("thesis-section4.toml") == 1u);
  BOOST_TEST(loaded.count("friction-rolling-dt-cohesive-stiff.toml") == 1u);
  BOOST_TEST(loaded.size() >= 20u);
}

// [[sweep]] tables are a union of grids: rpm at two Bo, Bo at one rpm, sharing (30 rpm, Bo 0).
// The shared configuration is run once, every point has a value for every key, and the study's
// swept values are the union in order of appearance.
BOOST_AUTO_TEST_CASE(sweep_tables_are_a_union_of_grids_without_repeats, *boost::unit_test::label("unit")) {
  const std::string text =
      std::string("name = \"grids\"\nscene = \"") + DRUMDEM_SOURCE_DIR + R"(/scenes/small-drum.toml"
seeds = [1, 2]
verification = "none"

[set]
"cohesion.range" = 5e-4

[[sweep]]
"drum.rpm" = [10.0, 30.0, 50.0]
"cohesion.bond" = [0.0, 5.0]

[[sweep]]
"drum.rpm" = [30.0]
"cohesion.bond" = [0.0, 2.0, 10.0]

[tolerance]
angle_global_deg = 1.0
)";
  const drumdem::Study s = drumdem::load_study_from_string(text, fs::path(DRUMDEM_SOURCE_DIR) / "studies" / "x.toml");
  BOOST_TEST(s.configurations == 6 + 2);  // (30, 0) is in both grids
  BOOST_TEST(s.points.size() == 16u);
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& p : s.points) {
    BOOST_TEST_REQUIRE(p.settings.size() == 2u);
    BOOST_TEST(p.settings[0].first == "cohesion.bond");  // sorted key order
    if (p.seed == 1) BOOST_TEST(seen.emplace(p.settings[0].second.label, p.settings[1].second.label).second);
  }
  BOOST_TEST(seen.count({"0", "30"}) == 1u);
  BOOST_TEST(seen.count({"10", "30"}) == 1u);
  BOOST_TEST(seen.count({"5", "10"}) == 1u);
  BOOST_TEST(seen.count({"2", "50"}) == 0u);  // a union, not the product of the unions
  std::string bonds;
  for (const auto& v : s.sweep[0].second) bonds += v.label + " ";
  BOOST_TEST(bonds == "0 5 2 10 ");
  BOOST_TEST(s.points.back().configuration == 7);
}

namespace {
// `drumdem study --plan` on a one-point study (one per seed of `seeds`) of 1000-s runs of `scene`
// without settling, `sets` added to its [set] table: the grain-steps and the minutes it prints (and
// its output).
struct Plan {
  double grain_steps = 0, minutes = 0;
  std::string output;
};
Plan plan_of(const std::string& scene, const std::string& sets, const std::string& arguments,
             const std::string& seeds = "[1]") {
  const std::string text = R"(
name = "plan"
scene = ")" + std::string(DRUMDEM_SOURCE_DIR) +
                           "/scenes/" + scene + R"("
allow_coarse_dt = true
seeds = )" + seeds + R"(
verification = "none"

[set]
"run.duration" = 1000.0
"fill.settle" = 0.0
)" + sets + R"(
[sweep]
"integrator.dt" = [1e-5]

[tolerance]
angle_global_deg = 2.0
)";
  const Result r = run_drumdem("study " + write_scene("plan", text).string() + " --out " + scratch("plan").string() +
                               " --plan " + arguments);
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  const auto about = r.output.find("about ");
  BOOST_TEST_REQUIRE(about != std::string::npos, r.output);
  const auto points = r.output.find("points, ");
  BOOST_TEST_REQUIRE(points != std::string::npos, r.output);
  return {std::stod(r.output.substr(points + 8)), std::stod(r.output.substr(about + 6)), r.output};
}
}  // namespace

// --plan prices a grain-step by its friction law (app/study_command.cpp, relative_step_cost):
// the same grain-steps take 2.74/2.24 as long with static friction and 2.74/1.60 with rolling
// resistance on top, the measured one-core throughputs. No settling, so the run is all the work;
// 1000 s runs make the printed minutes (one decimal) precise to 0.3 %.
BOOST_AUTO_TEST_CASE(plan_prices_each_friction_law_by_its_measured_cost, *boost::unit_test::label("unit")) {
  const std::string cundall_strack = "\"contact.friction_model\" = \"cundall-strack\"\n";
  const Plan slip = plan_of("small-drum.toml", "", "");
  const Plan with_static = plan_of("small-drum.toml", cundall_strack, "");
  const Plan rolling = plan_of("small-drum.toml", cundall_strack + "\"rolling.friction\" = 0.1\n", "");
  BOOST_TEST(with_static.grain_steps == slip.grain_steps);
  BOOST_TEST(rolling.grain_steps == slip.grain_steps);
  BOOST_TEST(with_static.minutes / slip.minutes == 2.74 / 2.24, boost::test_tools::tolerance(0.005));
  BOOST_TEST(rolling.minutes / slip.minutes == 2.74 / 1.60, boost::test_tools::tolerance(0.005));
}

// --plan prices a point's threads by the measured two-thread gain (app/study_command.hpp,
// planning_gain_per_extra_thread) from parallel_grains up, and not below it (the 200-grain
// small drum runs on one thread whatever is asked).
BOOST_AUTO_TEST_CASE(plan_prices_threads_from_parallel_grains_up, *boost::unit_test::label("unit")) {
  auto minutes = [](const std::string& scene, int threads) {
    const Plan p = plan_of(scene, "", "--jobs 1 --threads " + std::to_string(threads));
    BOOST_TEST(contains(p.output, "of " + std::to_string(threads) + " thread(s)"), p.output);
    return p.minutes;
  };
  // Threads beyond the machine's cores add nothing (this VM and CI's have 2).
  const auto expected = [](int threads) {
    return 1.0 + 0.46 * (std::min(threads, std::max(1, drumdem::available_cores())) - 1);
  };
  BOOST_TEST(minutes("thesis-drum.toml", 1) / minutes("thesis-drum.toml", 2) == expected(2),
             boost::test_tools::tolerance(0.005));
  BOOST_TEST(minutes("thesis-drum.toml", 1) / minutes("thesis-drum.toml", 16) == expected(16),
             boost::test_tools::tolerance(0.005));
  BOOST_TEST(minutes("small-drum.toml", 1) == minutes("small-drum.toml", 2));
}

// Points that run at once with more kernel threads in all than the machine has cores get a note
// naming the counts and a --threads or --jobs that fits; a point below parallel_grains counts one
// thread (it runs on one), and jobs beyond the points run none.
BOOST_AUTO_TEST_CASE(a_study_with_more_threads_at_once_than_cores_says_so, *boost::unit_test::label("unit")) {
  const int cores = drumdem::available_cores();
  const std::string all = std::to_string(cores), twice = std::to_string(2 * cores);
  const std::string four_seeds = "[1, 2, 3, 4]";
  const Plan over = plan_of("thesis-drum.toml", "", "--jobs 2 --threads " + all, four_seeds);
  BOOST_TEST(contains(over.output, "2 point(s) at once x " + all + " thread(s) is " + twice + " kernel threads on " +
                                       all + " core(s)"),
             over.output);
  if (cores >= 2)
    BOOST_TEST(contains(over.output, "; --threads " + std::to_string(cores / 2) + " or --jobs 1 fits them"),
               over.output);
  const auto noted = [&](const std::string& scene, const std::string& arguments, const std::string& seeds) {
    return contains(plan_of(scene, "", arguments, seeds).output, "kernel threads on");
  };
  BOOST_TEST(!noted("thesis-drum.toml", "--jobs 1 --threads " + all, four_seeds));
  BOOST_TEST(!noted("thesis-drum.toml", "--jobs 2 --threads " + all, "[1]"));
  BOOST_TEST(!noted("small-drum.toml", "--jobs 1 --threads " + twice, four_seeds));
  // More jobs than cores, one thread each: only fewer jobs fit.
  std::string seeds = "[1";
  for (int k = 2; k <= cores + 1; ++k) seeds += ", " + std::to_string(k);
  const Plan jobs =
      plan_of("thesis-drum.toml", "", "--jobs " + std::to_string(cores + 1) + " --threads 1", seeds + "]");
  BOOST_TEST(contains(jobs.output, "; --jobs " + all + " fits them"), jobs.output);
}

BOOST_AUTO_TEST_CASE(small_drum_study_writes_points_report_figures_and_a_dt_selection,
                     *boost::unit_test::label("integration")) {
  UninterruptedStudy s;
  for (const char* f :
       {"study.json", "points.csv", "report.md", "work_precision.png", "sensitivity.png", "profiles.png"})
    BOOST_TEST(fs::exists(s.dir / f), f);
  const std::string csv = slurp(s.dir / "points.csv");
  BOOST_TEST(std::count(csv.begin(), csv.end(), '\n') == 5);  // header + 4 runs
  BOOST_TEST(contains(first_line(s.dir / "points.csv"),
                      "integrator.dt,integrator.scheme,seed,status,angle_global_deg,"
                      "angle_global_deg_uncertainty"));
  BOOST_TEST(contains(first_line(s.dir / "points.csv"), ",wall_seconds,grain_steps_per_second,force_evaluations,"));
  const auto j = nlohmann::json::parse(slurp(s.dir / "study.json"));
  BOOST_TEST(j["configurations"].size() == 4u);
  BOOST_TEST(j["reference"]["settings"] == "integrator.dt = 1e-05, integrator.scheme = position-leapfrog");
  for (const auto& c : j["configurations"]) {
    BOOST_TEST(c["status"] == "completed");
    BOOST_TEST(c["observables"]["angle_global_deg"]["value"].get<double>() > 5.0);
    BOOST_TEST(c["observables"]["angle_global_deg"]["uncertainty"].get<double>() > 0.0);
    BOOST_TEST(c["wall_seconds"].get<double>() > 0.0);
  }
  // The reference has no error; the other runs have a measured one.
  BOOST_TEST(j["configurations"][0]["error"]["angle_global_deg"]["value"] == 0.0);
  BOOST_TEST(j["configurations"][2]["error"]["angle_global_deg"]["value"] != 0.0);
  BOOST_TEST(j["dt_selection"].size() == 2u);
  for (const auto& f : j["dt_selection"]) BOOST_TEST(f.contains("recommended_dt"));
  // Force evaluations follow the schemes: one per step, plus one at start for velocity leapfrog.
  BOOST_TEST(j["points"][0]["force_evaluations"] == 60000);
  BOOST_TEST(j["points"][1]["force_evaluations"] == 60001);
  const std::string report = slurp(s.dir / "report.md");
  BOOST_TEST(contains(report, "## Recommended timestep"));
  BOOST_TEST(contains(report, "## Work-precision on the drum"));
  BOOST_TEST(contains(s.result.output, "scheme position-leapfrog: "), s.result.output);
}

BOOST_AUTO_TEST_CASE(an_interrupted_study_resumed_equals_an_uninterrupted_one,
                     *boost::unit_test::label("integration")) {
  UninterruptedStudy straight;
  const fs::path dir = scratch("study-interrupted");
  std::random_device device;
  const double delay = std::uniform_real_distribution<double>(1.0, 4.0)(device);
  const Result stop = shell("\"$DRUMDEM\" study " + straight.file.string() + " --out " + dir.string() +
                            " --jobs 2 --quiet & pid=$!; sleep " + std::to_string(delay) +
                            "; kill -INT $pid; wait $pid; echo \"exit $?\"");
  BOOST_TEST_MESSAGE("SIGINT after " << delay << " s: " << stop.output);
  // Either the interruption landed (exit 4) or the study had already finished (exit 0).
  BOOST_TEST((contains(stop.output, "exit 4") || contains(stop.output, "exit 0")), stop.output);
  const Result again = run_drumdem("study " + straight.file.string() + " --out " + dir.string() + " --jobs 2 --quiet");
  BOOST_TEST_REQUIRE(again.status == 0, again.output);
  BOOST_TEST(without_timings(dir / "points.csv") == without_timings(straight.dir / "points.csv"));
  BOOST_TEST(outcomes(dir) == outcomes(straight.dir));
  // Rerunning a finished study runs nothing again.
  const Result third = run_drumdem("study " + straight.file.string() + " --out " + dir.string());
  BOOST_TEST(third.status == 0);
  BOOST_TEST(contains(third.output, ": already done"), third.output);
  BOOST_TEST(!contains(third.output, ": completed ("), third.output);
}

// Each point runs in a process of its own: one killed there (by the kernel's out-of-memory
// killer, say; here SIGKILL by hand, once its run has written a checkpoint) fails alone, with the
// reason, and the study finishes the others. Running the study again resumes that point from its
// checkpoint and reuses the others, and the results are the uninterrupted study's.
BOOST_AUTO_TEST_CASE(a_point_whose_run_is_killed_fails_alone_and_a_rerun_resumes_it,
                     *boost::unit_test::label("integration")) {
  UninterruptedStudy straight;
  const fs::path dir = scratch("study-killed-point");
  const Result killed = shell("\"$DRUMDEM\" study " + straight.file.string() + " --out " + dir.string() +
                              " --jobs 1 --quiet & pid=$!; until c=$(ls " + dir.string() +
                              "/points/*/run/checkpoint.bin 2> /dev/null | head -n 1); [ -n \"$c\" ]; do sleep 0.02; "
                              "done; run=$(dirname \"$c\"); echo \"killing $run\"; pkill -KILL -f -- \"--out $run\"; "
                              "wait $pid; echo \"exit $?\"");
  BOOST_TEST_MESSAGE(killed.output);
  BOOST_TEST_REQUIRE(contains(killed.output, "exit 0"), killed.output);  // the study itself finished
  const std::string run = killed.output.substr(
      killed.output.find("killing ") + 8,
      killed.output.find('\n', killed.output.find("killing ")) - killed.output.find("killing ") - 8);
  const auto victim = nlohmann::json::parse(slurp(fs::path(run).parent_path() / "point.json"));
  BOOST_TEST(victim["status"] == "failed");
  BOOST_TEST(contains(victim["diagnostic"].get<std::string>(), "killed by signal 9 (SIGKILL)"), victim.dump(1));
  int completed = 0, points = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "points")) {
    if (e.path().filename() != "point.json") continue;
    ++points;
    completed += nlohmann::json::parse(slurp(e.path()))["status"] == "completed";
  }
  BOOST_TEST(points == 4);
  BOOST_TEST(completed == 3);  // the others went on

  const Result again = run_drumdem("study " + straight.file.string() + " --out " + dir.string());
  BOOST_TEST_REQUIRE(again.status == 0, again.output);
  BOOST_TEST(contains(again.output, "resumed; completed"), again.output);
  BOOST_TEST(contains(again.output, ": already done"), again.output);
  BOOST_TEST(without_timings(dir / "points.csv") == without_timings(straight.dir / "points.csv"));
  BOOST_TEST(outcomes(dir) == outcomes(straight.dir));
}

// Only where drumdem is built with MPI (CI installs Open MPI); without it there is no
// distributed path to compare.
#ifdef DRUMDEM_WITH_MPI
BOOST_AUTO_TEST_CASE(two_mpi_ranks_give_the_same_results_as_one_process, *boost::unit_test::label("integration")) {
  UninterruptedStudy serial;
  const fs::path dir = scratch("study-mpi");
  const Result mpi = shell(
      "export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1; "
      "mpirun -np 2 \"$DRUMDEM\" study " +
      serial.file.string() + " --out " + dir.string() + " 2>&1");
  BOOST_TEST_REQUIRE(mpi.status == 0, mpi.output);
  BOOST_TEST(contains(mpi.output, "on 2 rank(s)"), mpi.output);
  BOOST_TEST(contains(mpi.output, "[rank 1: "), mpi.output);
  BOOST_TEST(without_timings(dir / "points.csv") == without_timings(serial.dir / "points.csv"));
  BOOST_TEST(outcomes(dir) == outcomes(serial.dir));
  BOOST_TEST(nlohmann::json::parse(slurp(dir / "study.json"))["study"]["ranks"] == 2);
}
#endif

// Ctrl-C while gnuplot draws a point's figures: the terminal sends SIGINT to the whole process
// group. A stand-in gnuplot does exactly that once (kill -INT 0 in its own group, made with
// setsid) and then fails as a killed gnuplot would. The study must take it as an interruption
// (exit 4, the point left unfinished), not as a failed analysis, and a rerun must finish the
// point from its completed run.
BOOST_AUTO_TEST_CASE(ctrl_c_during_gnuplot_interrupts_the_study, *boost::unit_test::label("integration")) {
  std::string text = small_study();
  text.replace(text.find("\"integrator.scheme\" = [\"position-leapfrog\", \"velocity-leapfrog\"]"), 64,
               "\"integrator.scheme\" = [\"position-leapfrog\"]");
  text.replace(text.find("\"integrator.dt\" = [1e-5, 2e-5]"), 30, "\"integrator.dt\" = [2e-5]");
  const fs::path file = write_scene("gnuplot-interrupt-study", text);
  const fs::path dir = scratch("study-gnuplot-interrupt");
  const fs::path bin = scratch("fake-gnuplot-bin");
  fs::create_directories(bin);
  const fs::path mark = bin / "signalled";
  {
    std::ofstream fake(bin / "gnuplot");
    fake << "#!/bin/sh\nif [ ! -e '" << mark.string() << "' ]; then touch '" << mark.string()
         << "'; kill -INT 0; sleep 1; fi\nexit 1\n";
  }
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const Result stopped = shell("PATH='" + bin.string() + "':$PATH setsid \"$DRUMDEM\" study " + file.string() +
                               " --out " + dir.string() + "; echo \"exit $?\"");
  BOOST_TEST_REQUIRE(fs::exists(mark), "the stand-in gnuplot never ran: " << stopped.output);
  BOOST_TEST(contains(stopped.output, "exit 4"), stopped.output);
  int finished_points = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) finished_points += e.path().filename() == "point.json";
  BOOST_TEST(finished_points == 0, "a point was recorded as finished although its analysis was interrupted");

  const Result rerun = run_drumdem("study " + file.string() + " --out " + dir.string());
  BOOST_TEST_REQUIRE(rerun.status == 0, rerun.output);
  BOOST_TEST(contains(rerun.output, "run already done; completed"), rerun.output);
}

// --remeasure measures the finished runs again (after a measurement was mended) and writes the
// report from them, running no point: a point.json whose observables were spoiled by hand gets
// the measured ones back, bit for bit, and the runs are not touched. A study file that would give
// a point other settings, or a point that never ran, is refused.
BOOST_AUTO_TEST_CASE(remeasure_measures_the_finished_runs_again_and_runs_no_point,
                     *boost::unit_test::label("integration")) {
  UninterruptedStudy s;
  const auto before = outcomes(s.dir);
  fs::path point;
  for (const auto& e : fs::directory_iterator(s.dir / "points")) point = e.path();  // any one
  const auto measured = nlohmann::json::parse(slurp(point / "point.json"));
  const std::string run_json = slurp(point / "run" / "run.json");
  auto spoiled = measured;
  spoiled["observables"]["angle_global_deg"] = 999.0;
  spoiled["identity"]["engine"] = "an older engine";  // the use: a mended measurement of old runs
  std::ofstream(point / "point.json") << spoiled.dump(1);

  const Result r = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --remeasure");
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  BOOST_TEST(contains(r.output, "every finished run measured again; no point run"), r.output);
  BOOST_TEST(contains(r.output, ": measured again: completed"), r.output);
  const auto again = nlohmann::json::parse(slurp(point / "point.json"));
  BOOST_TEST(again["observables"] == measured["observables"], again["observables"].dump());
  BOOST_TEST(again["uncertainties"] == measured["uncertainties"]);
  BOOST_TEST(again["identity"] == spoiled["identity"]);  // the run's, not this command's
  BOOST_TEST(again.contains("measured_by"));
  BOOST_TEST(slurp(point / "run" / "run.json") == run_json);  // not run again
  BOOST_TEST(outcomes(s.dir) == before);

  // A point with no completed run of its settings keeps its point.json as it is, byte for byte:
  // one whose run stopped at a fault, and one refused on a rerun (a refused run leaves the earlier
  // run's completed run.json in place), are not measured into completed points.
  std::vector<fs::path> others;
  for (const auto& e : fs::directory_iterator(s.dir / "points"))
    if (e.path() != point) others.push_back(e.path());
  std::sort(others.begin(), others.end());
  BOOST_TEST_REQUIRE(others.size() >= 2);
  const fs::path faulted = others[0], refused = others[1];
  auto run_of_faulted = nlohmann::json::parse(slurp(faulted / "run" / "run.json"));
  run_of_faulted["status"] = "failed";
  std::ofstream(faulted / "run" / "run.json") << run_of_faulted.dump(1);
  for (const auto& [where, status] : {std::pair{faulted, "failed"}, std::pair{refused, "refused"}}) {
    auto j = nlohmann::json::parse(slurp(where / "point.json"));
    j["status"] = status;
    for (const char* key : {"observables", "uncertainties", "profile"}) j.erase(key);
    j["diagnostic"] = std::string("written by the test: ") + status;
    std::ofstream(where / "point.json") << j.dump(1);
  }
  const std::string faulted_text = slurp(faulted / "point.json"), refused_text = slurp(refused / "point.json");
  const Result kept = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --remeasure");
  BOOST_TEST_REQUIRE(kept.status == 0, kept.output);
  BOOST_TEST(contains(kept.output, faulted.filename().string() + ": kept (failed: no completed run"), kept.output);
  BOOST_TEST(contains(kept.output, refused.filename().string() + ": kept (refused: no completed run"), kept.output);
  BOOST_TEST(contains(kept.output, point.filename().string() + ": measured again: completed"), kept.output);
  BOOST_TEST(slurp(faulted / "point.json") == faulted_text);
  BOOST_TEST(slurp(refused / "point.json") == refused_text);

  std::string longer = small_study();
  longer.replace(longer.find("\"run.duration\" = 0.6"), 20, "\"run.duration\" = 0.7");
  const Result changed = run_drumdem("study " + write_scene("changed-study", longer).string() + " --out " +
                                     s.dir.string() + " --remeasure");
  BOOST_TEST(changed.status != 0);
  BOOST_TEST(contains(changed.output, "this point ran with other settings than"), changed.output);
  BOOST_TEST(contains(changed.output, "its overrides differ"), changed.output);
  // The scene's text changed since (a comment is enough: the identity is the text).
  const fs::path other_scene =
      write_scene("small-drum", slurp(fs::path(DRUMDEM_SOURCE_DIR) / "scenes/small-drum.toml") + "# changed since\n");
  std::string moved = small_study();
  moved.replace(moved.find(std::string(DRUMDEM_SOURCE_DIR) + "/scenes/small-drum.toml"),
                std::string(DRUMDEM_SOURCE_DIR).size() + 23, other_scene.string());
  const Result rescened = run_drumdem("study " + write_scene("rescened-study", moved).string() + " --out " +
                                      s.dir.string() + " --remeasure");
  BOOST_TEST(rescened.status != 0);
  BOOST_TEST(contains(rescened.output, "its scene file's text differs"), rescened.output);

  // A run whose frames are gone fails its measurement: analysis_failed, with no stale numbers;
  // with its frames back, the next --remeasure makes it a completed point again (what the
  // command is for: a measurement that failed, mended).
  const fs::path frames_aside = scratch("remeasure-frames-aside");
  fs::remove_all(frames_aside);
  fs::rename(point / "run" / "frames", frames_aside);
  const Result unmeasurable = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --remeasure");
  BOOST_TEST(unmeasurable.status == 0, unmeasurable.output);
  const auto failed = nlohmann::json::parse(slurp(point / "point.json"));
  BOOST_TEST(failed["status"] == "analysis_failed", failed.dump(1));
  BOOST_TEST(failed.contains("diagnostic"));
  BOOST_TEST(!failed.contains("observables"), failed.dump(1));
  fs::rename(frames_aside, point / "run" / "frames");
  const Result mended = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --remeasure");
  BOOST_TEST(mended.status == 0, mended.output);
  const auto back = nlohmann::json::parse(slurp(point / "point.json"));
  BOOST_TEST(back["status"] == "completed", back.dump(1));
  BOOST_TEST(back["observables"] == measured["observables"], back.dump(1));
  BOOST_TEST(!back.contains("diagnostic"));
  fs::remove_all(point / "run" / "frames");

  fs::remove_all(point);
  const Result missing = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --remeasure");
  BOOST_TEST(missing.status != 0);
  BOOST_TEST(contains(missing.output, (point / "point.json").string() + ": no such file"), missing.output);
  BOOST_TEST(contains(missing.output, "run it first without --remeasure"), missing.output);
}

// --report-only on an unfinished study writes a partial report from the points finished so far,
// the others listed as pending, and says so; running the study then runs only those, and its
// report is whole again. With no point finished there is nothing to report, and it says so.
BOOST_AUTO_TEST_CASE(report_only_on_an_unfinished_study_reports_the_points_finished_so_far,
                     *boost::unit_test::label("integration")) {
  UninterruptedStudy s;
  const auto whole = outcomes(s.dir);
  const std::string whole_csv = without_timings(s.dir / "points.csv");
  std::vector<fs::path> points;
  for (const auto& e : fs::directory_iterator(s.dir / "points")) points.push_back(e.path());
  std::sort(points.begin(), points.end());
  BOOST_TEST_REQUIRE(points.size() == 4u);
  // The whole study's report says how its points ran: --jobs 2, and the threads each was given.
  const int threads = nlohmann::json::parse(slurp(points[0] / "point.json"))["run_setup"]["threads"].get<int>();
  BOOST_TEST_REQUIRE(threads >= 1);
  const std::string setting =
      "wall times on 1 rank(s) x 2 concurrent run(s) per rank, each given " + std::to_string(threads) + " thread(s)";
  BOOST_TEST(contains(slurp(s.dir / "report.md"), setting));
  BOOST_TEST(nlohmann::json::parse(slurp(s.dir / "study.json"))["study"]["threads"] == threads);
  // As an interrupted study leaves it: no study.json, one point never run, one killed (retry).
  fs::remove(s.dir / "study.json");
  const fs::path never = points[3], killed = points[2];
  fs::remove_all(never);
  auto interrupted = nlohmann::json::parse(slurp(killed / "point.json"));
  interrupted["status"] = "failed";
  interrupted["retry"] = true;
  interrupted["diagnostic"] = "its run was killed by signal 9 (written by the test)";
  std::ofstream(killed / "point.json") << interrupted.dump(1);

  const Result partial = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --report-only");
  BOOST_TEST_REQUIRE(partial.status == 0, partial.output);
  BOOST_TEST(contains(partial.output, "a partial report: 2 of 4 points finished so far"), partial.output);
  BOOST_TEST(contains(slurp(s.dir / "report.md"), "**A partial report**: 2 of 4 points have not finished"));
  const auto j = nlohmann::json::parse(slurp(s.dir / "study.json"));
  BOOST_TEST(j["study"]["points_pending"] == 2);
  // Its wall times are said to come from how the finished points ran (--jobs 2, and the threads
  // each run was given, which each point.json records), not from this command's defaults (one
  // job, every core).
  BOOST_TEST(contains(slurp(s.dir / "report.md"), setting));
  BOOST_TEST(j["study"]["jobs"] == 2);
  BOOST_TEST(j["study"]["threads"] == threads);
  std::map<std::string, nlohmann::json> by_id;
  for (const auto& p : j["points"]) by_id[p["id"].get<std::string>()] = p;
  BOOST_TEST(by_id[never.filename().string()]["status"] == "pending");
  BOOST_TEST(by_id[never.filename().string()]["diagnostic"] == "not run yet");
  BOOST_TEST(by_id[killed.filename().string()]["status"] == "pending");
  BOOST_TEST(contains(by_id[killed.filename().string()]["diagnostic"].get<std::string>(), "signal 9"));
  // The finished points are reported as they were measured: their configurations' outcomes are
  // the whole study's.
  const auto so_far = outcomes(s.dir);
  int pending = 0, same = 0;
  for (std::size_t k = 0; k < so_far.size(); ++k) {
    if (so_far[k][1] == "pending")
      ++pending;
    else
      same += so_far[k][2] == whole[k][2];
  }
  BOOST_TEST(pending == 2);
  BOOST_TEST(same == 2);
  // A second --report-only reads the points again (the partial study.json is not a finished one).
  const Result again = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --report-only");
  BOOST_TEST(contains(again.output, "a partial report: 2 of 4"), again.output);
  // A finished point that does not say how it ran (made before run_setup): no setting is claimed.
  auto unrecorded = nlohmann::json::parse(slurp(points[0] / "point.json"));
  BOOST_TEST_REQUIRE(unrecorded["run_setup"]["jobs"] == 2);
  unrecorded.erase("run_setup");
  std::ofstream(points[0] / "point.json") << unrecorded.dump(1);
  BOOST_TEST_REQUIRE(run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --report-only").status ==
                     0);
  const std::string unclaimed = slurp(s.dir / "report.md");
  BOOST_TEST(!contains(unclaimed, "rank(s) x"));
  BOOST_TEST(
      contains(unclaimed, "wall times of runs made with differing or unrecorded ranks, concurrent runs and threads"));
  BOOST_TEST(nlohmann::json::parse(slurp(s.dir / "study.json"))["study"]["jobs"].is_null());
  BOOST_TEST(nlohmann::json::parse(slurp(s.dir / "study.json"))["study"]["threads"].is_null());

  // Running the study runs the two others; the report is whole, and as the uninterrupted study's.
  const Result rest = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --jobs 2");
  BOOST_TEST_REQUIRE(rest.status == 0, rest.output);
  BOOST_TEST(contains(rest.output, "already done"), rest.output);
  BOOST_TEST(nlohmann::json::parse(slurp(s.dir / "study.json"))["study"]["points_pending"] == 0);
  BOOST_TEST(!contains(slurp(s.dir / "report.md"), "partial report"));
  // One of its points does not say how it ran (run_setup erased above): nor does the whole report.
  BOOST_TEST(contains(slurp(s.dir / "report.md"), "differing or unrecorded ranks, concurrent runs and threads"));
  BOOST_TEST(outcomes(s.dir) == whole);
  BOOST_TEST(without_timings(s.dir / "points.csv") == whole_csv);
  const Result finished = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --report-only");
  BOOST_TEST(contains(finished.output, "study.json; no point run"), finished.output);

  // A finished point whose settings are not the study file's now is refused, naming it.
  std::string longer = small_study();
  longer.replace(longer.find("\"run.duration\" = 0.6"), 20, "\"run.duration\" = 0.7");
  fs::remove(s.dir / "study.json");
  const Result changed = run_drumdem("study " + write_scene("changed-partial", longer).string() + " --out " +
                                     s.dir.string() + " --report-only");
  BOOST_TEST(changed.status != 0);
  BOOST_TEST(contains(changed.output, "point.json: this point ran with other settings than"), changed.output);
  // Nothing finished: nothing to report.
  fs::remove_all(s.dir / "points");
  const Result nothing = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --report-only");
  BOOST_TEST(nothing.status != 0);
  BOOST_TEST(contains(nothing.output, "has finished there yet"), nothing.output);
}

// A later build whose engine is this one's (cmake/EngineFingerprint.cmake: it changed only the
// measurement, say) reuses a finished run and measures it again with its own measurement, so a
// long study accumulates across builds; a run made by another engine is run again.
BOOST_AUTO_TEST_CASE(a_build_of_the_same_engine_reuses_the_runs_and_measures_them_again,
                     *boost::unit_test::label("integration")) {
  UninterruptedStudy s;
  std::vector<fs::path> points;
  for (const auto& e : fs::directory_iterator(s.dir / "points")) points.push_back(e.path());
  std::sort(points.begin(), points.end());
  BOOST_TEST_REQUIRE(points.size() >= 3);
  const fs::path elsewhere = points[0], foreign = points[1], untouched = points[2];
  const auto measured = nlohmann::json::parse(slurp(elsewhere / "point.json"));
  const auto ran = nlohmann::json::parse(slurp(elsewhere / "run" / "run.json"));
  BOOST_TEST(measured["identity"]["engine"] == ran["engine"]);
  // Made by this build: its version and its sources' fingerprint (two dirty trees of one commit differ).
  const std::string version = ran["drumdem_version"];
  BOOST_TEST(measured["measured_by"] == version + " sources " + drumdem::build_fingerprint);
  BOOST_TEST(std::string(drumdem::build_fingerprint) != ran["engine"].get<std::string>());
  auto spoiled = measured;
  spoiled["observables"]["angle_global_deg"] = 999.0;
  // A build of the same commit and engine whose other sources differ (its measurement, say).
  spoiled["measured_by"] = version + " sources 0000000000000000";
  std::ofstream(elsewhere / "point.json") << spoiled.dump(1);
  const std::string run_json = slurp(elsewhere / "run" / "run.json");
  for (const fs::path& file : {foreign / "point.json", foreign / "run" / "run.json"}) {
    auto j = nlohmann::json::parse(slurp(file));
    (j.contains("identity") ? j["identity"]["engine"] : j["engine"]) = "another engine";
    std::ofstream(file) << j.dump(1);
  }

  const Result again = run_drumdem("study " + s.file.string() + " --out " + s.dir.string() + " --jobs 2");
  BOOST_TEST_REQUIRE(again.status == 0, again.output);
  BOOST_TEST(contains(again.output, elsewhere.filename().string() + ": run already done; completed"), again.output);
  BOOST_TEST(contains(again.output, untouched.filename().string() + ": already done"), again.output);
  BOOST_TEST(!contains(again.output, foreign.filename().string() + ": run already done"), again.output);
  BOOST_TEST(!contains(again.output, foreign.filename().string() + ": already done"), again.output);
  const auto remeasured = nlohmann::json::parse(slurp(elsewhere / "point.json"));
  BOOST_TEST(remeasured["observables"] == measured["observables"], remeasured["observables"].dump());
  BOOST_TEST(remeasured["measured_by"] == measured["measured_by"]);
  BOOST_TEST(slurp(elsewhere / "run" / "run.json") == run_json);  // not run again
  const auto rerun = nlohmann::json::parse(slurp(foreign / "run" / "run.json"));
  BOOST_TEST(rerun["engine"] == ran["engine"]);
  BOOST_TEST(nlohmann::json::parse(slurp(foreign / "point.json"))["identity"]["engine"] == ran["engine"]);
}

BOOST_AUTO_TEST_SUITE_END()
