// `drumdem run` end to end: what it writes, reproducibility, refusals and numerical faults.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace fs = std::filesystem;

namespace {

const std::string small_drum = small_drum_scene("0.05", "100");

}  // namespace

BOOST_AUTO_TEST_SUITE(run_command)

BOOST_AUTO_TEST_CASE(writes_frames_paraview_manifest_and_snapshot, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("small", small_drum);
  const fs::path out = scratch("out");
  const Result r = run_drumdem("run " + scene.string() + " --out " + out.string());
  BOOST_TEST_INFO(r.output);
  BOOST_TEST(r.status == 0);
  BOOST_TEST(first_line(out / "frames/frame_000000.csv") == "id,x,y,vx,vy,omega,radius");
  BOOST_TEST(first_line(out / "frames/index.csv") == "frame,time,file");
  BOOST_TEST(fs::exists(out / "frames/frame_000005.csv"));
  BOOST_TEST(fs::exists(out / "frames/frame_000005.vtp"));
  BOOST_TEST(!fs::exists(out / "frames/frame_000006.csv"));
  BOOST_TEST(contains(slurp(out / "frames.pvd"), "file=\"frames/frame_000005.vtp\""));
  BOOST_TEST(fs::file_size(out / "snapshot.png") > 1000u);
  const auto manifest = nlohmann::json::parse(slurp(out / "run.json"));
  BOOST_TEST(manifest["status"] == "completed");
  BOOST_TEST(manifest["steps"] == 10000);
  BOOST_TEST(manifest["grains"] == 200);
  BOOST_TEST(manifest["integrator"]["force_evaluations_per_step"] == 1);
  BOOST_TEST(contains(manifest["integrator"]["velocity_feeding"].get<std::string>(), "v_n"));
  BOOST_TEST(manifest["derived"]["steps_per_collision"].get<double>() > 60.0);
  BOOST_TEST(manifest["derived"]["froude"].get<double>() > 0.0);
  BOOST_TEST(manifest["grain_steps_per_second"].get<double>() > 0.0);
  BOOST_TEST(manifest["active_effects"].size() == 5u);  // spring, dashpot, friction, gravity, wall
  // The restitution achieved on an isolated collision at this dt, next to the requested one.
  const auto& achieved = manifest["achieved_restitution"];
  BOOST_TEST(achieved["requested"].get<double>() == 0.9);
  BOOST_TEST(achieved["closed_form"].get<double>() == 0.9, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(std::abs(achieved["achieved_mean"].get<double>() - 0.9) < 0.005);
  BOOST_TEST(achieved["achieved_mean"].get<double>() != 0.9);  // measured, not copied
  BOOST_TEST(achieved["achieved_min"].get<double>() <= achieved["achieved_max"].get<double>());
  BOOST_TEST(fs::file_size(out / "frames/index.csv") > 0u);
  // 6 frames listed, times 0 .. 0.05 s
  std::ifstream index(out / "frames/index.csv");
  int lines = 0;
  for (std::string line; std::getline(index, line);) ++lines;
  BOOST_TEST(lines == 7);
}

BOOST_AUTO_TEST_CASE(same_scene_and_seed_give_identical_frames, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("repro", small_drum);
  const fs::path a = scratch("a"), b = scratch("b"), c = scratch("c");
  BOOST_TEST(run_drumdem("run " + scene.string() + " --out " + a.string() + " --no-snapshot --quiet").status == 0);
  BOOST_TEST(run_drumdem("run " + scene.string() + " --out " + b.string() + " --no-snapshot --quiet").status == 0);
  BOOST_TEST(run_drumdem("run " + scene.string() + " --out " + c.string() + " --no-snapshot --quiet --set run.seed=8")
                 .status == 0);
  for (int f = 0; f <= 5; ++f) {
    const std::string name = "frames/frame_00000" + std::to_string(f) + ".csv";
    BOOST_TEST(slurp(a / name) == slurp(b / name));
  }
  BOOST_TEST(slurp(a / "frames/frame_000005.csv") != slurp(c / "frames/frame_000005.csv"));
}

BOOST_AUTO_TEST_CASE(an_existing_run_is_kept_unless_forced, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("keep", small_drum);
  const fs::path out = scratch("keep");
  BOOST_TEST(
      run_drumdem("run " + scene.string() + " --out " + out.string() + " --no-snapshot --quiet --set run.duration=0.01")
          .status == 0);
  const Result again = run_drumdem("run " + scene.string() + " --out " + out.string() + " --quiet");
  BOOST_TEST(again.status == 2);
  BOOST_TEST(contains(again.output, "already holds a run"));
  BOOST_TEST(run_drumdem("run " + scene.string() + " --out " + out.string() +
                         " --quiet --no-snapshot --force --set run.duration=0.01")
                 .status == 0);
}

// The analysis subtracts the drum's full-speed motion: frames of its spin-up are refused.
BOOST_AUTO_TEST_CASE(analyse_refuses_frames_of_the_drums_spin_up, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("spin-up", small_drum);
  const fs::path out = scratch("spin-up");
  BOOST_TEST_REQUIRE(run_drumdem("run " + scene.string() + " --out " + out.string() +
                                 " --no-snapshot --quiet --set run.duration=0.1 --set run.fps=40 --set "
                                 "run.transient=0.05 --set drum.spin_up=0.05")
                         .status == 0);
  const Result early = run_drumdem("analyse " + out.string() + " --skip 0.02");
  BOOST_TEST(early.status != 0);
  BOOST_TEST(contains(early.output, "its drum spins up for 0.05 s (drum.spin_up); allowed: --skip >= 0.05"),
             early.output);
}

BOOST_AUTO_TEST_CASE(bad_input_writes_nothing, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("bad", small_drum);
  const fs::path out = scratch("bad-out");
  const Result r = run_drumdem("run " + scene.string() + " --out " + out.string() + " --set contact.restitution=2");
  BOOST_TEST(r.status == 2);
  BOOST_TEST(contains(r.output, "contact.restitution = 2 is out of range; allowed: (0, 1]"));
  BOOST_TEST(!fs::exists(out));
}

BOOST_AUTO_TEST_CASE(coarse_dt_is_refused_unless_allowed, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("coarse", small_drum);
  const fs::path out = scratch("coarse-out");
  const Result r = run_drumdem("run " + scene.string() + " --out " + out.string() + " --set integrator.dt=5e-5");
  BOOST_TEST(r.status == 2);
  BOOST_TEST(contains(r.output, "in only 6.28"));
  BOOST_TEST(contains(r.output, "--allow-coarse-dt"));
  BOOST_TEST(!fs::exists(out));
  const Result allowed = run_drumdem("run " + scene.string() + " --out " + out.string() +
                                     " --quiet --no-snapshot --allow-coarse-dt --set integrator.dt=5e-5");
  BOOST_TEST(allowed.status == 0);
}

BOOST_AUTO_TEST_CASE(a_blow_up_stops_with_a_diagnostic_and_keeps_the_frames, *boost::unit_test::label("integration")) {
  // 20 m/s head-on with the thesis's soft contact: the overlap passes 20% of a radius.
  const std::string violent = R"(
name = "violent"
gravity = 0
[contact]
stiffness = 200.0
restitution = 0.9
[integrator]
dt = 5e-6
[run]
duration = 0.01
fps = 20000
[[grains]]
x = -0.0006
y = 0
vx = 10
radius = 5e-4
mass = 4e-6
[[grains]]
x = 0.0006
y = 0
vx = -10
radius = 5e-4
mass = 4e-6
)";
  const fs::path scene = write_scene("violent", violent);
  const fs::path out = scratch("violent-out");
  const Result r = run_drumdem("run " + scene.string() + " --out " + out.string());
  BOOST_TEST_INFO(r.output);
  BOOST_TEST(r.status == 3);
  BOOST_TEST(contains(r.output, "grain 0 overlaps grain 1"));
  BOOST_TEST(contains(r.output, "try integrator.dt ="));
  const auto manifest = nlohmann::json::parse(slurp(out / "run.json"));
  BOOST_TEST(manifest["status"] == "failed");
  const int step = manifest["fault"]["step"].get<int>();
  BOOST_TEST(step >= 2);  // contact begins in step 2
  BOOST_TEST(step <= 5);  // 20% of a radius is 1e-4 m, two steps at 20 m/s
  BOOST_TEST(contains(r.output, "step " + std::to_string(step) + " (t = "));
  BOOST_TEST(manifest["fault"]["grain"] == 0);
  BOOST_TEST(manifest["frames"] == 1);
  BOOST_TEST(first_line(out / "frames/index.csv") == "frame,time,file");
  BOOST_TEST(contains(slurp(out / "frames/index.csv"), "frame_000000.csv"));
  BOOST_TEST(first_line(out / "frames/frame_000000.csv") == "id,x,y,vx,vy,omega,radius");
  BOOST_TEST(contains(r.output, "% of its radius (allowed: 20%)"));
  // The overlap reported is past the limit, and not by more than the last step could add: the
  // grains close at 20 m/s, 1e-4 m a step, a fifth of a radius.
  const auto reported = [](const std::string& output) {
    const auto end = output.find("% of its radius");
    const auto by = output.rfind(" by ", end);
    BOOST_TEST_REQUIRE((end != std::string::npos && by != std::string::npos), output);
    return std::stod(output.substr(by + 4, end - by - 4));
  };
  BOOST_TEST(reported(r.output) > 20.0);
  BOOST_TEST(reported(r.output) < 40.0);
  // The limit is the scene's: at half a radius the same collision runs further and says so (the
  // grains would overlap by four radii at the dashpot-free closest approach, 20 m/s x sqrt(m/2k)).
  const fs::path looser = scratch("violent-out-looser");
  const Result later =
      run_drumdem("run " + scene.string() + " --out " + looser.string() + " --set contact.overlap_fault_fraction=0.5");
  BOOST_TEST(later.status == 3, later.output);
  BOOST_TEST(contains(later.output, "% of its radius (allowed: 50%)"), later.output);
  BOOST_TEST(reported(later.output) > 50.0);
  BOOST_TEST(reported(later.output) < 70.0);
  BOOST_TEST(nlohmann::json::parse(slurp(looser / "run.json"))["fault"]["step"].get<int>() > step);
}

// [grains] from = FRAME starts a run from an earlier run's frame: its frame 0 is that frame, byte
// for byte; a relative path is read from the scene's folder, whatever the working directory; the
// masses follow the table's rule (an areal density here).
BOOST_AUTO_TEST_CASE(a_scene_starts_from_an_earlier_runs_frame, *boost::unit_test::label("integration")) {
  const fs::path earlier = scratch("from-earlier");
  const fs::path first_scene = write_scene("from-first", small_drum);
  BOOST_TEST_REQUIRE(run_drumdem("run " + first_scene.string() + " --out " + earlier.string() + " --quiet").status ==
                     0);
  const fs::path folder = scratch("from-scenes");
  fs::create_directories(folder);
  const double density = 5.0;  // kg/m^2
  std::ofstream(folder / "from.toml") << "name = \"from-frame\"\n[drum]\nradius = 0.012\nrpm = 40\n"
                                      << "[grains]\nfrom = \"../from-earlier/frames/frame_000003.csv\"\ndensity = "
                                      << density << "\ninertia_factor = 0.4\n"
                                      << "[contact]\nstiffness = 200.0\nrestitution = 0.9\nfriction = 0.6\n"
                                      << "[integrator]\ndt = 5e-6\n[run]\nduration = 0.01\nfps = 100\n";
  const fs::path later = scratch("from-later");
  const Result r = shell("cd / && \"$DRUMDEM\" run " + (folder / "from.toml").string() + " --out " + later.string() +
                         " --quiet --no-snapshot");
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  BOOST_TEST(slurp(later / "frames" / "frame_000000.csv") == slurp(earlier / "frames" / "frame_000003.csv"));
  BOOST_TEST(slurp(later / "frames" / "frame_000001.csv") != slurp(later / "frames" / "frame_000000.csv"));
  const drumdem::Scene scene = drumdem::load_scene(folder / "from.toml");
  BOOST_TEST_REQUIRE(scene.grains.size() == 200u);
  for (const auto& g : scene.grains) {
    BOOST_TEST(g.mass == density * std::numbers::pi * g.radius * g.radius);
    BOOST_TEST(g.inertia_factor == 0.4);
  }
}

// run.frame_format = "vtk": binary .vtp frames only, which VTK's own reader reads with every value
// equal to the CSV frame of the same run (tests/vtk_reads_frame.py, python3-vtk9), which
// `drumdem analyse` measures exactly as it measures the CSV frames, and which [grains] from reads.
BOOST_AUTO_TEST_CASE(binary_vtk_frames_hold_the_csv_frames_values, *boost::unit_test::label("integration")) {
  const fs::path scene = write_scene("vtk-frames", small_drum_scene("0.06", "50"));
  const fs::path csv = scratch("frames-csv"), vtk = scratch("frames-vtk");
  const std::string quiet = " --quiet --no-snapshot --set run.transient=0.02";
  BOOST_TEST_REQUIRE(run_drumdem("run " + scene.string() + " --out " + csv.string() + quiet).status == 0);
  BOOST_TEST_REQUIRE(
      run_drumdem("run " + scene.string() + " --out " + vtk.string() + quiet + " --frame-format vtk").status == 0);
  BOOST_TEST(!fs::exists(vtk / "frames" / "frame_000003.csv"));
  BOOST_TEST(slurp(vtk / "frames" / "index.csv").find("frame_000003.vtp") != std::string::npos);
  for (const fs::path& run : {csv, vtk}) {  // the CSV run's ParaView companions too
    const Result r =
        shell("/usr/bin/python3 " + std::string(DRUMDEM_SOURCE_DIR) + "/tests/vtk_reads_frame.py " +
              (run / "frames" / "frame_000003.vtp").string() + " " + (csv / "frames" / "frame_000003.csv").string());
    BOOST_TEST(r.status == 0, r.output);
  }
  for (const fs::path& run : {csv, vtk}) BOOST_TEST_REQUIRE(run_drumdem("analyse " + run.string()).status == 0);
  nlohmann::json from_csv = nlohmann::json::parse(slurp(csv / "analysis" / "measurements.json"));
  nlohmann::json from_vtk = nlohmann::json::parse(slurp(vtk / "analysis" / "measurements.json"));
  from_csv.erase("run");
  from_vtk.erase("run");
  BOOST_TEST(from_csv.dump() == from_vtk.dump());

  const fs::path folder = scratch("vtk-from");
  fs::create_directories(folder);
  std::ofstream(folder / "from.toml") << "name = \"from-vtp\"\n[drum]\nradius = 0.012\nrpm = 40\n[grains]\nfrom = \""
                                      << (vtk / "frames" / "frame_000003.vtp").string() << "\"\nmass = 4e-6\n"
                                      << "[contact]\nstiffness = 200.0\nrestitution = 0.9\nfriction = 0.6\n"
                                      << "[integrator]\ndt = 5e-6\n[run]\nduration = 0.01\nfps = 100\n";
  const fs::path later = scratch("vtk-later");
  const Result started =
      run_drumdem("run " + (folder / "from.toml").string() + " --out " + later.string() + " --quiet");
  BOOST_TEST_REQUIRE(started.status == 0, started.output);
  BOOST_TEST(slurp(later / "frames" / "frame_000000.csv") == slurp(csv / "frames" / "frame_000003.csv"));
}

BOOST_AUTO_TEST_SUITE_END()
