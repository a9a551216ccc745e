// Measurements on synthetic frames whose answers are known.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

#include "io/frame_writer.hpp"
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
  for (int row = 0; -R + r + row * h < R; ++row) {
    const double y = -R + r + row * h;
    for (double x = -R + (row % 2 ? r : 0); x < R; x += s)
      if (x * x + y * y < (R - r) * (R - r) && y <= height(x)) g.add(x, y, 0, 0, 0, r, 4e-6, 0.5);
  }
  return g;
}

// Writes a run directory with these frames, as drumdem run would.
fs::path write_run(const std::string& name, const std::vector<Grains>& frames, bool drum = true) {
  const fs::path dir = fs::temp_directory_path() / ("drumdem-measure-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  FrameWriter writer(dir);
  for (std::size_t k = 0; k < frames.size(); ++k) writer.write(frames[k], static_cast<int>(k), 0.25 * static_cast<double>(k));
  writer.write_indexes();
  std::ofstream(dir / "run.json") << (drum ? R"({"scene": {"drum": {"radius": 0.05, "rpm": 30.0}, "run": {"transient": 0}},
                                            "derived": {"froude": 0.05, "bond": 0}})"
                                           : R"({"scene": {"run": {"transient": 0}}, "derived": {"froude": 0, "bond": 0}})");
  return dir;
}

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

BOOST_AUTO_TEST_SUITE(measure)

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

BOOST_AUTO_TEST_CASE(bad_inputs_are_clear_errors) {
  const auto no_drum = write_run("no-drum", {pile([](double x) { return 0.2 * x; })}, false);
  BOOST_CHECK_EXCEPTION(analyse_surface(read_run(no_drum, 0)), std::runtime_error,
                        [](const std::runtime_error& e) { return std::string(e.what()).find("needs a drum") != std::string::npos; });
  const auto some = write_run("some", {pile([](double x) { return 0.2 * x; })});
  BOOST_CHECK_EXCEPTION(analyse_surface(read_run(some, 10.0)), std::runtime_error,
                        [](const std::runtime_error& e) { return std::string(e.what()).find("no frames") != std::string::npos; });
  BOOST_CHECK_EXCEPTION(read_run(fs::temp_directory_path() / "drumdem-no-such-run", 0), std::runtime_error,
                        [](const std::runtime_error& e) { return std::string(e.what()).find("run.json") != std::string::npos; });
  // Grains only deep in the drum, none near a surface band: a handful of grains.
  Grains few;
  few.add(0, -0.049, 0, 0, 0, r, 4e-6, 0.5);
  few.add(0.001, -0.049, 0, 0, 0, r, 4e-6, 0.5);
  const auto sparse = write_run("sparse", {few});
  BOOST_CHECK_EXCEPTION(analyse_surface(read_run(sparse, 0)), std::runtime_error,
                        [](const std::runtime_error& e) { return std::string(e.what()).find("surface") != std::string::npos; });
}

BOOST_AUTO_TEST_CASE(block_standard_error_of_correlated_frames) {
  // Constant blocks: no spread between blocks, no error; alternating blocks: the spread.
  BOOST_TEST(*block_standard_error(std::vector<double>(10, 2.0)) == 0.0);
  const std::vector<double> v{1, 1, 3, 3, 1, 1, 3, 3, 1, 1};
  BOOST_TEST(*block_standard_error(v) == standard_deviation({1, 3, 1, 3, 1}) / std::sqrt(5.0), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(!block_standard_error({1.0}).has_value());
}

BOOST_AUTO_TEST_SUITE_END()
