// Measurements on synthetic frames whose answers are known.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "io/frame_writer.hpp"
#include "measure/dury.hpp"
#include "measure/profile.hpp"
#include "measure/run_frames.hpp"
#include "measure/statistics.hpp"
#include "measure/surface.hpp"

namespace fs = std::filesystem;
using namespace drumdem;

namespace {

constexpr double R = 0.05, r = 5e-4;

// A pile filling the drum below the surface y = height(x): grains on a hexagonal lattice of
// spacing 2r inside the disk of radius R - r.
Grains pile(const std::function<double(double)>& height) {
  Grains g;
  const double s = 2 * r, h = s * std::sqrt(3.0) / 2;
  for (int row = 0; - R + r + row * h < R; ++row) {
    const double y = -R + r + row * h;
    for (double x = -R + (row % 2 ? r : 0); x < R; x += s)
      if (x * x + y * y < (R - r) * (R - r) && y <= height(x)) g.add(x, y, 0, 0, 0, r, 4e-6, 0.5);
  }
  return g;
}

// Writes a run directory with these frames, as drumdem run would.
fs::path write_run(const std::string& name, const std::vector<Grains>& frames, bool drum = true, double rpm = 30.0) {
  const fs::path dir = fs::temp_directory_path() / ("drumdem-measure-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  FrameWriter writer(dir);
  for (std::size_t k = 0; k < frames.size(); ++k)
    writer.write(frames[k], static_cast<int>(k), 0.25 * static_cast<double>(k));
  writer.write_indexes();
  const double omega = rpm * 2 * std::numbers::pi / 60;
  std::ofstream manifest(dir / "run.json");
  if (drum)
    manifest << "{\"status\": \"completed\", \"scene\": {\"drum\": {\"radius\": 0.05, \"rpm\": " << rpm
             << "}, \"contact\": {\"friction\": 0.6}, \"run\": {\"transient\": 0}}, \"derived\": {\"froude\": "
             << omega * omega * R / 9.81 << ", \"bond\": 0}}";
  else
    manifest << "{\"scene\": {\"run\": {\"transient\": 0}}, \"derived\": {\"froude\": 0, \"bond\": 0}}";
  return dir;
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

BOOST_AUTO_TEST_SUITE(measure)

// Frames and index re-saved by another tool (CRLF line ends, a byte-order mark, trailing blank
// lines) read back to the same numbers; a wrong header is still refused with its line.
BOOST_AUTO_TEST_CASE(frames_with_crlf_a_bom_and_trailing_blank_lines_read_the_same) {
  const fs::path dir = write_run("foreign-csv", {pile([](double) { return 0.0; }), pile([](double x) { return x; })});
  const RunFrames plain = read_run(dir, 0);
  auto resave = [](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), out = "\xEF\xBB\xBF";
    for (char c : text) out += c == '\n' ? std::string("\r\n") : std::string(1, c);
    std::ofstream(file, std::ios::binary) << out << "\r\n\r\n";
  };
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    if (e.path().extension() == ".csv") resave(e.path());
  const RunFrames foreign = read_run(dir, 0);
  BOOST_TEST_REQUIRE(foreign.frames.size() == plain.frames.size());
  for (std::size_t k = 0; k < plain.frames.size(); ++k) {
    BOOST_TEST(foreign.frames[k].time == plain.frames[k].time);
    BOOST_TEST(foreign.frames[k].x == plain.frames[k].x);
    BOOST_TEST(foreign.frames[k].radius == plain.frames[k].radius);
  }
  std::ofstream(dir / "frames" / "frame_000000.csv", std::ios::binary) << "\xEF\xBB\xBFid;x;y\r\n";
  BOOST_CHECK_EXCEPTION(read_run(dir, 0), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("frame_000000.csv:1: expected the header id,x,y,vx,vy,omega,radius") !=
           std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(straight_surface_angles_are_recovered) {
  for (double angle : {10.0, 25.0, 35.0}) {
    const double a = std::tan(radians(angle));
    const auto dir = write_run("straight", {pile([&](double x) { return a * x; })});
    const SurfaceAnalysis s = analyse_surface(read_run(dir, 0));
    BOOST_TEST_CONTEXT("angle " << angle) {
      BOOST_TEST(std::abs(s.global.angle_degrees() - angle) < 0.5);
      BOOST_TEST(std::abs(s.bottom.angle_degrees() - angle) < 0.5);
      BOOST_TEST(std::abs(s.mid.angle_degrees() - angle) < 0.5);
      BOOST_TEST(std::abs(s.top.angle_degrees() - angle) < 0.5);
      BOOST_TEST(s.points.size() > 50u);
    }
  }
}

BOOST_AUTO_TEST_CASE(s_shaped_surface_gives_ordered_local_angles) {
  // Slope 20 deg at the centre, flatter at the bottom (left), steeper at the top (right):
  // y = tan(20) x + c x^3 has slope tan(20) + 3 c x^2 ... use a convex profile instead:
  // y = tan(20) x + k x^2, slope grows with x.
  const double a = std::tan(radians(20.0)), k = 4.0;
  const auto dir = write_run("convex", {pile([&](double x) { return a * x + k * x * x; })});
  const SurfaceAnalysis s = analyse_surface(read_run(dir, 0));
  BOOST_TEST(s.bottom.angle_degrees() < s.mid.angle_degrees() - 2.0);
  BOOST_TEST(s.mid.angle_degrees() < s.top.angle_degrees() - 2.0);
  BOOST_TEST(std::abs(s.mid.angle_degrees() - 20.0) < 2.0);  // the centre slope
}

BOOST_AUTO_TEST_CASE(an_oscillating_surface_gives_its_fluctuations) {
  // theta_mid(t) = 25 + 3 sin(2 pi k / 8) degrees over 16 frames: sigma of a sampled sine.
  std::vector<Grains> frames;
  std::vector<double> angles;
  for (int k = 0; k < 16; ++k) {
    const double angle = 25.0 + 3.0 * std::sin(2 * std::numbers::pi * k / 8.0);
    angles.push_back(angle);
    const double a = std::tan(radians(angle));
    frames.push_back(pile([&](double x) { return a * x; }));
  }
  const auto dir = write_run("oscillating", frames);
  const SurfaceAnalysis s = analyse_surface(read_run(dir, 0));
  BOOST_TEST(s.mid_angle_per_frame.size() == 16u);
  BOOST_TEST(std::abs(standard_deviation(s.mid_angle_per_frame) - standard_deviation(angles)) < 0.3);
  BOOST_TEST(std::abs(s.global.angle_degrees() - 25.0) < 0.5);
  // A still surface does not fluctuate; this one does, by about d-scale height changes.
  const auto still = write_run("still", std::vector<Grains>(4, pile([](double x) { return 0.3 * x; })));
  BOOST_TEST(analyse_surface(read_run(still, 0)).fluctuation_over_d == 0.0);
  BOOST_TEST(s.fluctuation_over_d > 0.5);
}

// A pile below a line at `angle` whose grains turn with the drum (omega) plus a down-slope
// flow v_down(depth) in the drum's frame.
Grains flowing_pile(double angle, double omega, const std::function<double(double)>& down) {
  const double a = std::tan(radians(angle)), n = std::sqrt(1 + a * a);
  Grains g = pile([&](double x) { return a * x; });
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double depth = (g.x[i] * a - g.y[i]) / n;  // the line passes through the axis
    const double v = down(depth);
    g.vx[i] = -omega * g.y[i] - v / n;
    g.vy[i] = omega * g.x[i] - v * a / n;
  }
  return g;
}

BOOST_AUTO_TEST_CASE(linear_shear_plus_rotation_profile_is_recovered) {
  const double omega = 3.14159, V = 0.3, h = 0.012;
  auto shear = [&](double s) { return s < h ? V * (1 - s / h) : 0.0; };
  const auto dir = write_run("shear", {flowing_pile(25.0, omega, shear), flowing_pile(25.0, omega, shear)});
  RunFrames run = read_run(dir, 0);
  run.drum_angular_velocity = omega;
  const SurfaceAnalysis s = analyse_surface(run);
  const VelocityProfile p = velocity_profile(run, s);
  const double d = 2 * r;
  for (std::size_t k = 0; k < p.depth.size(); ++k) BOOST_TEST_CONTEXT("bin at depth " << p.depth[k]) {
      BOOST_TEST(std::abs(p.velocity[k] - shear(p.depth[k])) < V * d / h);
    }
  BOOST_TEST(std::abs(p.surface_velocity - V) < V * d / h);
  // The lab-frame down-slope velocity V (1 - s/h) - omega s vanishes at s = h V / (V + omega h).
  BOOST_REQUIRE(p.flowing_layer_depth.has_value());
  BOOST_TEST(std::abs(*p.flowing_layer_depth - h * V / (V + omega * h)) < d / 2);
  BOOST_TEST(!p.plug_flow_depth.has_value());  // linear: no inflection
  BOOST_TEST(std::abs(p.wall_depth - R) < d);  // the line passes (nearly) through the axis
  BOOST_TEST(p.samples.size() == p.depth.size());
  for (int count : p.samples) BOOST_TEST(count > 0);
}

BOOST_AUTO_TEST_CASE(plug_flow_inflection_depth_is_recovered) {
  // A plug moving at V down to about 6 mm, then a smooth decay: the steepest slope is at 6 mm.
  const double V = 0.3, plug = 0.006, width = 0.0015, h = 0.015;
  auto logistic = [&](double s) { return 1.0 / (1.0 + std::exp((s - plug) / width)); };
  auto profile = [&](double s) { return s < h ? V * (logistic(s) - logistic(h)) / (logistic(0) - logistic(h)) : 0.0; };
  const auto dir = write_run("plug", {flowing_pile(30.0, 2.0, profile)});
  RunFrames run = read_run(dir, 0);
  run.drum_angular_velocity = 2.0;
  const VelocityProfile p = velocity_profile(run, analyse_surface(run));
  BOOST_REQUIRE(p.plug_flow_depth.has_value());
  BOOST_TEST(std::abs(*p.plug_flow_depth - plug) < 2 * r * 1.5);
}

BOOST_AUTO_TEST_CASE(isoperimetric_ratio_of_known_shapes) {
  // Half disk: 4 pi (pi R^2 / 2) / (pi R + 2 R)^2 = 2 pi^2 / (pi + 2)^2.
  const SurfaceAnalysis half = analyse_surface(read_run(write_run("half", {pile([](double) { return 0.0; })}), 0));
  BOOST_TEST(std::abs(isoperimetric_ratio(half, R) -
                      2 * std::pow(std::numbers::pi, 2) / std::pow(std::numbers::pi + 2, 2)) < 0.01);
  // The segment below y = -R/2: area R^2 (pi/3 - sqrt(3)/4), perimeter R (2 pi / 3 + sqrt(3)).
  const SurfaceAnalysis low = analyse_surface(read_run(write_run("low", {pile([](double) { return -R / 2; })}), 0));
  const double area = R * R * (std::numbers::pi / 3 - std::sqrt(3.0) / 4),
               length = R * (2 * std::numbers::pi / 3 + std::sqrt(3.0));
  BOOST_TEST(std::abs(isoperimetric_ratio(low, R) - 4 * std::numbers::pi * area / (length * length)) < 0.01);
}

BOOST_AUTO_TEST_CASE(bad_inputs_are_clear_errors) {
  const auto no_drum = write_run("no-drum", {pile([](double x) { return 0.2 * x; })}, false);
  BOOST_CHECK_EXCEPTION(analyse_surface(read_run(no_drum, 0)), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("needs a drum") != std::string::npos;
  });
  const auto some = write_run("some", {pile([](double x) { return 0.2 * x; })});
  BOOST_CHECK_EXCEPTION(analyse_surface(read_run(some, 10.0)), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("no frames") != std::string::npos;
  });
  BOOST_CHECK_EXCEPTION(
      read_run(fs::temp_directory_path() / "drumdem-no-such-run", 0), std::runtime_error,
      [](const std::runtime_error& e) { return std::string(e.what()).find("run.json") != std::string::npos; });
  // A frame listed in the index but missing on disk.
  const auto missing =
      write_run("missing", {pile([](double x) { return 0.2 * x; }), pile([](double x) { return 0.2 * x; })});
  fs::remove(missing / "frames" / "frame_000001.csv");
  BOOST_CHECK_EXCEPTION(read_run(missing, 0), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("frame_000001.csv") != std::string::npos;
  });
  // Grains only deep in the drum, none near a surface band: a handful of grains.
  Grains few;
  few.add(0, -0.049, 0, 0, 0, r, 4e-6, 0.5);
  few.add(0.001, -0.049, 0, 0, 0, r, 4e-6, 0.5);
  const auto sparse = write_run("sparse", {few});
  BOOST_CHECK_EXCEPTION(analyse_surface(read_run(sparse, 0)), std::runtime_error, [](const std::runtime_error& e) {
    return std::string(e.what()).find("surface") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(block_standard_error_of_correlated_frames) {
  // Constant blocks: no spread between blocks, no error; alternating blocks: the spread.
  BOOST_TEST(*block_standard_error(std::vector<double>(10, 2.0)) == 0.0);
  const std::vector<double> v{1, 1, 3, 3, 1, 1, 3, 3, 1, 1};
  BOOST_TEST(*block_standard_error(v) == standard_deviation({1, 3, 1, 3, 1}) / std::sqrt(5.0),
             boost::test_tools::tolerance(1e-12));
  BOOST_TEST(!block_standard_error({1.0}).has_value());
}

BOOST_AUTO_TEST_CASE(analyse_command_writes_measurements_and_figures, *boost::unit_test::label("integration")) {
  std::vector<Grains> frames;
  for (int k = 0; k < 6; ++k)
    frames.push_back(
        flowing_pile(28.0 + 0.5 * (k % 2), 3.14159, [](double s) { return s < 0.01 ? 0.3 * (1 - s / 0.01) : 0.0; }));
  const auto dir = write_run("command", frames);
  const std::string command = std::string(DRUMDEM_BINARY) + " analyse " + dir.string() + " > /dev/null";
  BOOST_TEST(std::system(command.c_str()) == 0);
  std::ifstream in(dir / "analysis" / "measurements.json");
  const auto m = nlohmann::json::parse(in);
  for (const char* key : {"angle_global_deg", "angle_bottom_deg", "angle_mid_deg", "angle_top_deg", "surface_velocity",
                          "flowing_layer_depth_over_R", "plug_flow_depth_over_R", "isoperimetric_ratio",
                          "fluct_spatiotemporal_over_d", "fluct_theta_mid_deg", "frames_used", "froude", "bond"})
    BOOST_TEST(m.contains(key), key);
  BOOST_TEST(m["frames_used"] == 6);
  BOOST_TEST(std::abs(m["angle_global_deg"].get<double>() - 28.25) < 0.5);
  BOOST_TEST(m["angle_global_deg_uncertainty"].get<double>() > 0.0);
  for (const char* figure :
       {"snapshot.png", "surface.png", "profile.png", "theta_mid.png", "profile.csv", "surface.csv"})
    BOOST_TEST(fs::exists(dir / "analysis" / figure), figure);
  // A drum-less run is a clear error, not a crash.
  const auto no_drum = write_run("command-no-drum", {pile([](double x) { return 0.2 * x; })}, false);
  BOOST_TEST(WEXITSTATUS(std::system(
                 (std::string(DRUMDEM_BINARY) + " analyse " + no_drum.string() + " 2> /dev/null").c_str())) == 1);
}

BOOST_AUTO_TEST_CASE(dury_fit_recovers_a_known_c) {
  const double c_true = 40.0;
  std::vector<DuryPoint> points;
  int k = 0;
  for (double bond : {0.0, 2.0, 10.0})
    for (double rpm : {10.0, 30.0, 50.0, 70.0, 90.0}) {
      DuryPoint p{rpm * 2 * std::numbers::pi / 60, 0.05, bond, 0.6, 0};
      // A deterministic +-0.05 deg scatter, so the fit is not trivially exact.
      p.angle_deg = dury_angle_deg(c_true, p) + 0.05 * ((k++ % 3) - 1);
      points.push_back(p);
    }
  const DuryFit fit = fit_dury(points, 1.0);
  BOOST_TEST(std::abs(fit.c - c_true) < 3 * fit.c_uncertainty + 0.02 * c_true);
  BOOST_TEST(fit.c_uncertainty > 0.0);
  BOOST_TEST(fit.residual_rms_deg < 0.06);
  BOOST_TEST(fit.points == 15);
  // Without rotation the model gives the static angle; cohesion raises it (f(Bo) > 0).
  BOOST_TEST(dury_angle_deg(c_true, {0, 0.05, 0, 0.6, 0}) == std::atan(0.6) * 180 / std::numbers::pi,
             boost::test_tools::tolerance(1e-9));
  BOOST_TEST(dury_static_tangent(10, 0.6) > dury_static_tangent(0, 0.6));
  // At high rotation tan(theta) grows like omega^(1/3): 8x omega, 2x slope.
  const DuryPoint slow{1e4, 0.05, 0, 0.6, 0}, fast{8e4, 0.05, 0, 0.6, 0};
  const double ratio = std::tan(dury_angle_deg(c_true, fast) * std::numbers::pi / 180) /
                       std::tan(dury_angle_deg(c_true, slow) * std::numbers::pi / 180);
  BOOST_TEST(std::abs(ratio - 2.0) < 0.05);
}

// Anchored on numbers computed by hand from MODEL.md's cubic, not by dury_angle_deg: choose the
// slope y' and solve the cubic for omega instead, omega = (y'^3 - y'^2 t0 + y' - t0) / (c R^2).
BOOST_AUTO_TEST_CASE(dury_model_and_fit_match_hand_computed_points) {
  // Bo = 0: t0 = mu = 0.6; y' = 1 (45 deg): c omega R^2 = 1 - 0.6 + 1 - 0.6 = 0.8, so with
  // c = 100 s/m^2 and R = 0.05 m, omega = 0.8 / 0.25 = 3.2 rad/s.
  BOOST_TEST(dury_angle_deg(100.0, {3.2, 0.05, 0, 0.6, 0}) == 45.0, boost::test_tools::tolerance(1e-9));
  // Bo = 10: f = (sqrt(pi)/2) 10 / 21 = 0.4220128216, t0 = 0.6 (1 + f) = 0.8532076930.
  BOOST_TEST(dury_static_tangent(10, 0.6) == 0.8532076930, boost::test_tools::tolerance(1e-9));
  // y' = 2 (63.434949 deg): c omega R^2 = 8 - 4 t0 + 2 - t0 = 10 - 5 t0 = 5.733961535, so
  // omega = 5.733961535 / 0.25 = 22.93584614 rad/s at c = 100.
  BOOST_TEST(dury_angle_deg(100.0, {22.93584614, 0.05, 10, 0.6, 0}) == 63.43494882, boost::test_tools::tolerance(1e-8));
  // A fit to points made the same way recovers c = 40 s/m^2: each point's omega from its
  // chosen slope, its angle atan(y') in degrees, with no call into the model.
  const double c = 40.0, radius = 0.05, mu = 0.6;
  std::vector<DuryPoint> points;
  for (double bond : {0.0, 2.0, 10.0}) {
    const double k = bond < 1 ? 1.0 : 2.0;
    const double t0 = mu * (1 + 0.5 * std::sqrt(std::numbers::pi) * bond / (1 + k * bond));
    for (double slope : {1.2, 1.5, 2.0, 2.5}) {
      const double omega = (slope * slope * slope - slope * slope * t0 + slope - t0) / (c * radius * radius);
      points.push_back({omega, radius, bond, mu, std::atan(slope) * 180 / std::numbers::pi});
    }
  }
  const DuryFit fit = fit_dury(points, 1.0);
  BOOST_TEST(fit.c == c, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(fit.residual_rms_deg < 1e-6);
}

BOOST_AUTO_TEST_CASE(series_gathers_runs_and_fits_the_model, *boost::unit_test::label("integration")) {
  std::vector<fs::path> runs;
  for (double rpm : {20.0, 40.0, 60.0}) {
    const double angle = 32.0 + rpm / 10;  // above the static atan(0.6) = 31 deg, as the model has it
    const auto dir = write_run(
        "series-" + std::to_string(static_cast<int>(rpm)),
        {flowing_pile(angle, rpm * 0.1047, [](double s) { return s < 0.01 ? 0.3 * (1 - s / 0.01) : 0.0; })}, true, rpm);
    BOOST_TEST(std::system((std::string(DRUMDEM_BINARY) + " analyse " + dir.string() + " > /dev/null").c_str()) == 0);
    runs.push_back(dir);
  }
  const fs::path out = runs.front().parent_path() / "series-out";
  std::ostringstream command;
  command << DRUMDEM_BINARY << " analyse --series --out " << out.string();
  for (const auto& r : runs) command << ' ' << r.string();
  command << " > /dev/null";
  BOOST_TEST(std::system(command.str().c_str()) == 0);
  std::ifstream csv(out / "series.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  BOOST_TEST(lines == 4);
  std::ifstream in(out / "series.json");
  const auto j = nlohmann::json::parse(in);
  BOOST_TEST(j["dury_fit"]["points"] == 3);
  BOOST_TEST(j["dury_fit"]["c"].get<double>() > 0.0);
  for (const char* f : {"angles_vs_froude.png", "angles_vs_bond.png", "angles_vs_friction.png", "profiles.png",
                        "plug_flow.png", "plug_flow_vs_bond.png", "isoperimetric.png", "isoperimetric_vs_bond.png",
                        "fluctuations.png", "fluctuations_vs_bond.png", "dury_fit.png"})
    BOOST_TEST(fs::exists(out / f), f);
  // A run that was not analysed is named in the error.
  const auto raw = write_run("series-raw", {pile([](double x) { return 0.3 * x; })});
  BOOST_TEST(WEXITSTATUS(std::system((std::string(DRUMDEM_BINARY) + " analyse --series --out " + out.string() + " " +
                                      raw.string() + " 2> /dev/null")
                                         .c_str())) == 1);
}

BOOST_AUTO_TEST_SUITE_END()
