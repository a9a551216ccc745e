// Measurements on synthetic frames whose answers are known.
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/frame_writer.hpp"
#include "measure/dury.hpp"
#include "measure/profile.hpp"
#include "measure/run_frames.hpp"
#include "measure/statistics.hpp"
#include "measure/surface.hpp"
#include "studies/analysis_figures.hpp"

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
double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// The same packing as pile(), its lattice shifted by (shift_x, shift_y), still clipped to the
// disk of radius R - r and below the surface.
Grains shifted_pile(const std::function<double(double)>& height, double shift_x, double shift_y) {
  Grains g;
  const double s = 2 * r, h = s * std::sqrt(3.0) / 2;
  for (int row = -1; - R + r + row * h + shift_y < R; ++row) {
    const double y = -R + r + row * h + shift_y;
    for (int k = -1; - R + (row % 2 ? r : 0) + shift_x + k * s < R; ++k) {
      const double x = -R + (row % 2 ? r : 0) + shift_x + k * s;
      if (x * x + y * y < (R - r) * (R - r) && y <= height(x)) g.add(x, y, 0, 0, 0, r, 4e-6, 0.5);
    }
  }
  return g;
}

// Frames of one pile whose lattice shifts by a different fraction of a spacing in each (x by
// the golden ratio's fractional multiples, y by k/count of a row): their mean column heights
// follow the pile's mean surface, as a run's many frames do, instead of one lattice's
// staircase, whose zigzag alone lengthens the perimeter (a straight 30-degree pile from one
// lattice measures 0.704 for its exact 0.747).
std::vector<Grains> lattice_phases(const std::function<double(double)>& height, int count) {
  const double golden = (std::sqrt(5.0) - 1) / 2, row = r * std::sqrt(3.0);
  std::vector<Grains> frames;
  for (int k = 0; k < count; ++k)
    frames.push_back(shifted_pile(height, std::fmod(k * golden, 1.0) * 2 * r, row * k / count));
  return frames;
}

// A pile surface y = f(x) with what the expected measurements need in closed form: the
// least-squares line of the continuous curve over [p, q] and its antiderivative.
struct ExactSurface {
  std::string name;
  std::function<double(double)> height, slope, antiderivative;
  std::function<double(double, double)> fitted_slope, mean_height;  // over [p, q]
};

// y = c0 + a x - k x^2, a dome (convex pile) for k > 0: a least-squares line over [p, q] has the
// chord's slope a - k (p + q); the mean of x^2 over [m - w, m + w] is m^2 + w^2 / 3.
ExactSurface dome(const std::string& name, double c0, double a, double k) {
  return {name,
          [=](double x) { return c0 + a * x - k * x * x; },
          [=](double x) { return a - 2 * k * x; },
          [=](double x) { return c0 * x + a * x * x / 2 - k * x * x * x / 3; },
          [=](double p, double q) { return a - k * (p + q); },
          [=](double p, double q) {
            const double m = (p + q) / 2, w = (q - p) / 2;
            return c0 + a * m - k * (m * m + w * w / 3);
          }};
}

// y = a x - c x^3, an S (flatter at both ends) for c > 0: over [m - w, m + w], with x = m + t,
// cov(x^3, t) / var(t) = 3 m^2 + <t^4>/<t^2> = 3 m^2 + 3 w^2 / 5, and <x^3> = m^3 + m w^2.
ExactSurface s_curve(const std::string& name, double a, double c) {
  return {name,
          [=](double x) { return a * x - c * x * x * x; },
          [=](double x) { return a - 3 * c * x * x; },
          [=](double x) { return a * x * x / 2 - c * x * x * x * x / 4; },
          [=](double p, double q) {
            const double m = (p + q) / 2, w = (q - p) / 2;
            return a - c * (3 * m * m + 3 * w * w / 5);
          },
          [=](double p, double q) {
            const double m = (p + q) / 2, w = (q - p) / 2;
            return a * m - c * (m * m * m + m * w * w);
          }};
}

// Bisection for the one sign change of f in [lo, hi].
double root(const std::function<double(double)>& f, double lo, double hi) {
  const bool low_negative = f(lo) < 0;
  for (int k = 0; k < 200; ++k) {
    const double mid = (lo + hi) / 2;
    ((f(mid) < 0) == low_negative ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

// Composite 5-point Gauss-Legendre quadrature on 200 panels: exact to round-off for the smooth
// integrands here, and computed nothing like the measurement's polygon.
double integral(const std::function<double(double)>& f, double p, double q) {
  static const double node[] = {0.0, 0.5384693101056831, 0.9061798459386640};
  static const double weight[] = {0.5688888888888889, 0.4786286704993665, 0.2369268850561891};
  const int panels = 200;
  const double width = (q - p) / panels;
  double sum = 0;
  for (int k = 0; k < panels; ++k) {
    const double centre = p + (k + 0.5) * width, half = width / 2;
    sum += weight[0] * f(centre);
    for (int j = 1; j < 3; ++j) sum += weight[j] * (f(centre - half * node[j]) + f(centre + half * node[j]));
  }
  return sum * width / 2;
}

// 4 pi A / L^2 of the part of the disk of radius R below the curve, the curve meeting the circle
// once at x < 0 and once at x > 0 (checked): A from the antiderivatives of f and of the circle's
// half-height sqrt(R^2 - x^2) (x s + R^2 asin(x / R)) / 2, L = the curve's length (quadrature)
// plus the wall's arc below it.
double exact_isoperimetric_ratio(const ExactSurface& surface) {
  const auto& f = surface.height;
  auto half_height = [](double x) { return std::sqrt(std::max(0.0, R * R - x * x)); };
  auto circle_area = [&](double x) { return (x * half_height(x) + R * R * std::asin(x / R)) / 2; };
  auto outside = [&](double x) { return x * x + f(x) * f(x) - R * R; };
  const double left = root(outside, -R, 0), right = root(outside, 0, R);
  for (int k = 1; k < 1000; ++k) {  // no other crossing
    const double x = -R + 2 * R * k / 1000;
    BOOST_TEST_REQUIRE((outside(x) < 0) == (x > left && x < right), surface.name << " at x = " << x);
  }
  double area = surface.antiderivative(right) - surface.antiderivative(left) + circle_area(right) - circle_area(left);
  // Beyond a crossing on the upper arc the curve is above the disk: the whole column is pile.
  if (f(left) > 0) area += 2 * (circle_area(left) - circle_area(-R));
  if (f(right) > 0) area += 2 * (circle_area(R) - circle_area(right));
  double arc = std::atan2(f(right), right) - std::atan2(f(left), left);  // down through the bottom
  if (arc < 0) arc += 2 * std::numbers::pi;
  const double length =
      integral([&](double x) { return std::sqrt(1 + std::pow(surface.slope(x), 2)); }, left, right) + R * arc;
  return 4 * std::numbers::pi * area / (length * length);
}

// The kept columns' span, and where the surface points lie in it: cut where the curve leaves
// the disk of radius R - r that holds the grain centres (a convex pile meets the lower wall
// inside the kept span, and the columns beyond are empty).
struct ColumnSpan {
  int first, last;
  double from() const { return -R + first * 2 * r; }  // the columns' extent, m
  double to() const { return -R + (last + 1) * 2 * r; }
};
struct Extent {
  double from, to;  // m
};
Extent points_extent(const ExactSurface& surface, const ColumnSpan& span) {
  auto outside = [&](double x) { return x * x + std::pow(surface.height(x), 2) - (R - r) * (R - r); };
  return {std::max(span.from(), root(outside, -R, 0)), std::min(span.to(), root(outside, 0, R))};
}

// The span the definition of surface.hpp keeps for the continuous curve: the least-squares line
// through the points meets the circle of radius R - d at x1 < x2, and the kept columns are those
// whose centre lies in [x1 + d, x2 - d]; iterated to its fixed point. The line runs through the
// surface grains' centres, which lie on average half a lattice row (0.43 mm) below the curve:
// without that depth the chord moves by as much, and the S's span gains a column.
ColumnSpan expected_span(const ExactSurface& surface) {
  const double d = 2 * r, centre_depth = r * std::sqrt(3.0) / 2;
  ColumnSpan span{1, static_cast<int>(std::ceil(2 * R / d)) - 2};
  for (int pass = 0; pass < 50; ++pass) {
    const Extent e = points_extent(surface, span);
    const double a = surface.fitted_slope(e.from, e.to);
    const double b = surface.mean_height(e.from, e.to) - centre_depth - a * (e.from + e.to) / 2;
    // x^2 + (a x + b)^2 = (R - d)^2
    const double qa = 1 + a * a, qb = 2 * a * b, qc = b * b - (R - d) * (R - d);
    const double disc = std::sqrt(qb * qb - 4 * qa * qc);
    const double x1 = (-qb - disc) / (2 * qa), x2 = (-qb + disc) / (2 * qa);
    span = {static_cast<int>(std::ceil((x1 + d + R) / d - 0.5)), static_cast<int>(std::floor((x2 - d + R) / d - 0.5))};
  }
  return span;
}

void check_span(const SurfaceAnalysis& s, const ExactSurface& surface) {
  const ColumnSpan expected = expected_span(surface);
  BOOST_TEST_MESSAGE(surface.name << ": kept columns " << s.first_column << ".." << s.last_column << ", expected "
                                  << expected.first << ".." << expected.last);
  BOOST_TEST(s.first_column == expected.first, surface.name);
  BOOST_TEST(s.last_column == expected.last, surface.name);
}

struct ExpectedAngles {
  double global, bottom, mid, top;  // degrees
};
// Over the measured span (checked on its own by check_span: the angles of a curved end depend
// on a column more or less, 1.4 degrees at the S's bottom). Local fits split the points by
// count; the columns are equally wide and (over the lattice phases) equally filled, so by count
// is by length: quarter, half, quarter of the points' extent.
ExpectedAngles expected_angles(const ExactSurface& surface, const ColumnSpan& span) {
  const Extent e = points_extent(surface, span);
  const double quarter = (e.to - e.from) / 4;
  auto angle = [&](double p, double q) { return degrees(std::atan(surface.fitted_slope(p, q))); };
  return {angle(e.from, e.to), angle(e.from, e.from + quarter), angle(e.from + quarter, e.to - quarter),
          angle(e.to - quarter, e.to)};
}

const ExactSurface straight_surface = dome("straight 30 deg", 0, std::tan(30 * std::numbers::pi / 180), 0);
const ExactSurface convex_surface = dome("convex", 0.004, std::tan(30 * std::numbers::pi / 180), 8.0);
const ExactSurface s_shaped_surface = s_curve("S-shaped", std::tan(30 * std::numbers::pi / 180), 150.0);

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

// The angles of curved piles against the least-squares lines of their continuous curves over
// the span the definition keeps (both computed in closed form above, independently of the
// measurement's discrete fits).
BOOST_AUTO_TEST_CASE(curved_surface_angles_match_their_exact_values) {
  for (const ExactSurface& surface : {straight_surface, convex_surface, s_shaped_surface}) {
    const SurfaceAnalysis s = analyse_surface(read_run(write_run("angles", lattice_phases(surface.height, 16)), 0));
    check_span(s, surface);
    const ExpectedAngles expected = expected_angles(surface, {s.first_column, s.last_column});
    BOOST_TEST_CONTEXT(surface.name) {
      BOOST_TEST_MESSAGE(surface.name << ": angle errors, deg: global " << s.global.angle_degrees() - expected.global
                                      << ", bottom " << s.bottom.angle_degrees() - expected.bottom << ", mid "
                                      << s.mid.angle_degrees() - expected.mid << ", top "
                                      << s.top.angle_degrees() - expected.top << " (exact " << expected.global << ", "
                                      << expected.bottom << ", " << expected.mid << ", " << expected.top << ")");
      // Measured errors (16 lattice phases): at most 0.11 deg (the S's bottom quarter), from the
      // grains' staircase under the curve; the bound is about three times that.
      const double tolerance = 0.3;
      BOOST_TEST(std::abs(s.global.angle_degrees() - expected.global) < tolerance);
      BOOST_TEST(std::abs(s.bottom.angle_degrees() - expected.bottom) < tolerance);
      BOOST_TEST(std::abs(s.mid.angle_degrees() - expected.mid) < tolerance);
      BOOST_TEST(std::abs(s.top.angle_degrees() - expected.top) < tolerance);
    }
  }
}

// A frame with too few surface points has no per-frame angles: the ones that follow keep the
// names of their own frames (angles.csv gives each row its frame's time from them).
BOOST_AUTO_TEST_CASE(the_per_frame_angles_name_their_frames_when_a_frame_has_none) {
  Grains few;  // five grains on the drum's floor: five surface points, fewer than a fit needs
  for (int k = -2; k <= 2; ++k) few.add(2 * r * k, -R + 2 * r, 0, 0, 0, r, 4e-6, 0.5);
  const auto dir = write_run("frame-without-angles",
                             {pile([](double x) { return 0.3 * x; }), few, pile([](double x) { return 0.4 * x; })});
  const SurfaceAnalysis s = analyse_surface(read_run(dir, 0));
  BOOST_TEST(s.angle_frames == (std::vector<int>{0, 2}), boost::test_tools::per_element());
  for (const auto* angles :
       {&s.global_angle_per_frame, &s.bottom_angle_per_frame, &s.mid_angle_per_frame, &s.top_angle_per_frame})
    BOOST_TEST(angles->size() == 2u);
  // The two piles' slopes are 0.3 and 0.4 (16.7 and 21.8 deg; fits within 0.3 deg, above).
  BOOST_TEST(std::abs(s.global_angle_per_frame[0] - degrees(std::atan(0.3))) < 0.3);
  BOOST_TEST(std::abs(s.global_angle_per_frame[1] - degrees(std::atan(0.4))) < 0.3);
  // angles.csv: frame 2's time (write_run: 0.25 s apart) on the second row, and each column the
  // angle it names, to the 10 digits written.
  const auto file = dir / "angles.csv";
  write_angles_csv(read_run(dir, 0), s, file);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  BOOST_TEST(line == "time,angle_global_deg,angle_bottom_deg,angle_mid_deg,angle_top_deg");
  for (std::size_t row = 0; row < 2; ++row) {
    BOOST_TEST_REQUIRE(static_cast<bool>(std::getline(in, line)));
    std::istringstream fields(line);
    std::vector<double> v(5);
    char comma = 0;
    fields >> v[0];
    for (std::size_t c = 1; c < 5; ++c) fields >> comma >> v[c];
    BOOST_TEST_CONTEXT("row " << row << ": " << line) {
      BOOST_TEST(v[0] == 0.5 * static_cast<double>(row));
      const double expected[] = {s.global_angle_per_frame[row], s.bottom_angle_per_frame[row],
                                 s.mid_angle_per_frame[row], s.top_angle_per_frame[row]};
      for (std::size_t c = 0; c < 4; ++c) BOOST_TEST(std::abs(v[c + 1] - expected[c]) < 1e-7 * std::abs(expected[c]));
    }
  }
  BOOST_TEST(!std::getline(in, line));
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

// The pile is closed where its own surface meets the wall. Closed where the global line meets
// it instead, the convex pile measured 0.67 for its exact 0.84: below the straight pile's value,
// the trend of the ratio with curvature reversed.
BOOST_AUTO_TEST_CASE(isoperimetric_ratio_of_curved_piles_matches_the_exact_value) {
  // Each bound about three times that pile's measured error: -0.0033 straight and -0.0031
  // convex, mostly the surface grains' centres lying half a row below the curve (the polygon
  // runs through centres: an area short by about 0.43 mm times the surface's length); -0.0006
  // for the S, where that shortfall and the ends' extrapolation nearly cancel.
  const std::vector<std::pair<ExactSurface, double>> piles = {
      {straight_surface, 0.01}, {convex_surface, 0.01}, {s_shaped_surface, 0.002}};
  for (const auto& [surface, tolerance] : piles) {
    const SurfaceAnalysis s = analyse_surface(read_run(write_run("ratio", lattice_phases(surface.height, 16)), 0));
    const double measured = isoperimetric_ratio(s, R), exact = exact_isoperimetric_ratio(surface);
    BOOST_TEST_MESSAGE(surface.name << ": isoperimetric ratio " << measured << ", exact " << exact << ", error "
                                    << measured - exact);
    BOOST_TEST(std::abs(measured - exact) < tolerance, surface.name << ": " << measured << " against " << exact);
  }
}

// A clump on the wall beyond the convex pile's foot, in one frame of 16, up to 6 mm above the
// wall (a cohesive run at Bo 20 has such, carried by the wall: 2.5e-6 s, 30 rpm in
// docs/thesis-section4-slip-dt-trends). Its columns are in the kept span but empty in the other
// frames: their mean height is the clump's, not the pile's, and the ends' parabola, fitted
// through that hump, met the wall 2.5 cm above the surface (that run measured 0.53, the same
// run at 5e-6 s 0.88). The pile ends where it is more often than not: the clump changes nothing.
BOOST_AUTO_TEST_CASE(a_clump_in_one_frame_beyond_the_foot_of_the_pile_leaves_the_isoperimetric_ratio) {
  std::vector<Grains> frames = lattice_phases(convex_surface.height, 16);
  const double exact = exact_isoperimetric_ratio(convex_surface);
  const SurfaceAnalysis clean = analyse_surface(read_run(write_run("clump-free", frames), 0));
  const int foot = clean.points.front().column;  // the points are sorted by x
  BOOST_TEST_MESSAGE("kept columns from " << clean.first_column << ", the pile's first at " << foot);
  BOOST_TEST_REQUIRE(foot - clean.first_column >= 3);
  const double d = 2 * r;
  for (int c = clean.first_column; c < foot; ++c) {
    const double x = -R + (c + 0.5) * d, wall = -std::sqrt((R - r) * (R - r) - x * x);
    for (double y = wall + r; y < wall + 0.006; y += d) frames[5].add(x, y, 0, 0, 0, r, 4e-6, 0.5);
  }
  const SurfaceAnalysis clumped = analyse_surface(read_run(write_run("clump", frames), 0));
  BOOST_TEST_REQUIRE(clumped.points.front().column < foot);  // the clump is among the surface points
  const double measured = isoperimetric_ratio(clumped, R);
  BOOST_TEST_MESSAGE("with the clump: " << measured << ", without " << isoperimetric_ratio(clean, R) << ", exact "
                                        << exact);
  BOOST_TEST(std::abs(measured - exact) < 0.01, measured << " against " << exact);  // the bound of the clean pile
  // The same, mirrored (x -> -x): the clump at the right end, trimmed there as on the left.
  for (Grains& frame : frames)
    for (std::size_t i = 0; i < frame.size(); ++i) frame.x[i] = -frame.x[i];
  const SurfaceAnalysis mirrored = analyse_surface(read_run(write_run("clump-mirrored", frames), 0));
  BOOST_TEST_REQUIRE(mirrored.points.back().x > -clean.points.front().x);  // the clump is kept in the span
  const double measured_mirrored = isoperimetric_ratio(mirrored, R);
  BOOST_TEST_MESSAGE("mirrored: " << measured_mirrored);
  BOOST_TEST(std::abs(measured_mirrored - exact) < 0.01, measured_mirrored << " against " << exact);
}

// Where the pile ends, exactly: the last column found in at least half of the frames. A tilted
// straight pile gets, beyond one end, a column 5 mm above the line in k of its frames: with k at
// half or more it is the pile's (the ratio is the one with it in every frame), below half it is
// not (the ratio is the one without it); and it moves the ratio, or this would prove nothing.
// Both ends, 16 frames (8 is half) and 15 (7 is not: a threshold of frames / 2 rounded down
// would keep it).
BOOST_AUTO_TEST_CASE(the_pile_ends_at_the_last_column_found_in_at_least_half_of_the_frames) {
  const double d = 2 * r;
  const auto line = [](double x) { return 0.3 * x - 0.1 * R; };
  const int columns = 80;  // x from -0.8 R to +0.8 R
  const auto x_of = [&](int c) { return -0.8 * R + (c + 0.5) * d; };
  for (const int sparse_column : {0, columns - 1})
    for (const int frames : {16, 15}) {
      const auto ratio_with_end_column_in = [&](int frames_with_it) {
        SurfaceAnalysis s;
        s.column_width = d;
        for (int frame = 0; frame < frames; ++frame)
          for (int c = 0; c < columns; ++c) {
            const bool sparse = c == sparse_column;
            if (!sparse || frame < frames_with_it)
              s.points.push_back({x_of(c), line(x_of(c)) + (sparse ? 0.005 : 0.0), frame, c});
          }
        return isoperimetric_ratio(s, R);
      };
      const double with_it = ratio_with_end_column_in(frames), without_it = ratio_with_end_column_in(0);
      const int half = (frames + 1) / 2;  // the fewest frames that are at least half
      BOOST_TEST_MESSAGE("end column " << sparse_column << ", " << frames << " frames: with it " << with_it
                                       << ", without " << without_it);
      BOOST_TEST(std::abs(with_it - without_it) > 1e-3);
      BOOST_TEST(std::abs(ratio_with_end_column_in(half) - with_it) < 1e-12,
                 frames << " frames, column " << sparse_column);
      BOOST_TEST(std::abs(ratio_with_end_column_in(half - 1) - without_it) < 1e-12,
                 frames << " frames, column " << sparse_column);
    }
}

// The fluctuations of curved piles, over 16 frames k in which something swings as
// sin(2 pi k / 8), whose sample standard deviation is sqrt(8 / 15) (its squares sum to 8):
//  - a convex pile whose tilt swings by 10% and an S whose curvature swings by 50%: each
//    frame's theta_mid is the least-squares angle of its curve over the central half of its
//    points (closed form), sigma their standard deviation;
//  - the pile moving up and down rigidly by 1.5 d, its lattice with it: each column's highest
//    grain moves by exactly the offset, so <sigma> / d = 1.5 sqrt(8 / 15);
//  - the pile sheared, y -> y + s x with s swinging by 0.05: each column's highest grain stays
//    the highest (rows are 0.87 mm apart, a column's grains move apart by at most 0.05 d) and
//    moves by s x, so a column's sigma is 0.05 sqrt(8 / 15) |x|, averaged over the central half
//    of the kept columns at their centres (which is what catches a mean over all of them).
BOOST_AUTO_TEST_CASE(curved_surface_fluctuations_match_their_exact_values) {
  const double slope = std::tan(radians(30)), golden = (std::sqrt(5.0) - 1) / 2, shear = 0.05;
  auto sample_deviation = [](const std::vector<double>& v) {  // written out, not the code's own
    const double n = static_cast<double>(v.size());
    double sum = 0, squares = 0;
    for (double x : v) sum += x;
    for (double x : v) squares += (x - sum / n) * (x - sum / n);
    return std::sqrt(squares / (n - 1));
  };
  using Family = std::function<ExactSurface(double)>;  // the surface at a phase sin(2 pi k / 8)
  const std::vector<std::pair<ExactSurface, Family>> families = {
      {convex_surface, [&](double swing) { return dome("convex frame", 0.004, slope * (1 + 0.1 * swing), 8.0); }},
      {s_shaped_surface, [&](double swing) { return s_curve("S frame", slope, 150.0 * (1 + 0.5 * swing)); }}};
  for (const auto& entry : families) {
    const ExactSurface& mean_surface = entry.first;  // named, not bound: clang 14 cannot capture a binding
    const Family& family = entry.second;
    std::vector<Grains> swinging, heaving, sheared;
    std::vector<ExactSurface> frames;
    for (int k = 0; k < 16; ++k) {
      const double phase = std::sin(2 * std::numbers::pi * k / 8);
      frames.push_back(family(phase));
      swinging.push_back(
          shifted_pile(frames.back().height, std::fmod(k * golden, 1.0) * 2 * r, r * std::sqrt(3.0) * k / 16));
      const double offset = 1.5 * 2 * r * phase;
      heaving.push_back(shifted_pile([&](double x) { return mean_surface.height(x) + offset; }, 0, offset));
      sheared.push_back(pile(mean_surface.height));
      for (std::size_t i = 0; i < sheared.back().size(); ++i)
        sheared.back().y[i] += shear * phase * sheared.back().x[i];
    }
    const SurfaceAnalysis s = analyse_surface(read_run(write_run("swinging", swinging), 0));
    check_span(s, mean_surface);
    std::vector<double> expected_mid;  // each frame's points split by count: its own extent
    for (const auto& frame : frames)
      expected_mid.push_back(expected_angles(frame, {s.first_column, s.last_column}).mid);
    BOOST_TEST_REQUIRE(s.mid_angle_per_frame.size() == 16u);
    const double sigma = standard_deviation(s.mid_angle_per_frame), expected_sigma = sample_deviation(expected_mid);
    BOOST_TEST_MESSAGE(mean_surface.name << ", swinging: sigma theta_mid " << sigma << " deg, exact " << expected_sigma
                                         << ", error " << sigma - expected_sigma);
    // Measured errors 0.052 deg (convex) and 0.039 deg (S); the bound is about three times them.
    BOOST_TEST(std::abs(sigma - expected_sigma) < 0.15, mean_surface.name);

    const SurfaceAnalysis h = analyse_surface(read_run(write_run("heaving", heaving), 0));
    const double expected_fluctuation = 1.5 * std::sqrt(8.0 / 15);
    BOOST_TEST_MESSAGE(mean_surface.name << ", heaving: <sigma>/d " << h.fluctuation_over_d << ", exact "
                                         << expected_fluctuation << ", error "
                                         << h.fluctuation_over_d - expected_fluctuation << "; sigma theta_mid "
                                         << standard_deviation(h.mid_angle_per_frame));
    // Exact but for round-off (5e-14 measured); one grain a row off in one column of one frame
    // would move it by about 1e-3.
    BOOST_TEST(std::abs(h.fluctuation_over_d - expected_fluctuation) < 1e-10, mean_surface.name);

    const SurfaceAnalysis t = analyse_surface(read_run(write_run("sheared", sheared), 0));
    check_span(t, mean_surface);
    const int kept = t.last_column - t.first_column + 1;
    double sum = 0;
    int central = 0;
    for (int c = t.first_column + kept / 4; c <= t.last_column - kept / 4; ++c, ++central)
      sum += std::abs(-R + (c + 0.5) * 2 * r);
    const double expected_sheared = shear * std::sqrt(8.0 / 15) * sum / central / (2 * r);
    BOOST_TEST_MESSAGE(mean_surface.name << ", sheared: <sigma>/d " << t.fluctuation_over_d << ", exact "
                                         << expected_sheared << ", error " << t.fluctuation_over_d - expected_sheared);
    // Measured errors -0.0013 (convex) and +0.0008 (S), from the highest grains lying up to r/2
    // off their column's centre; the bound is about three times them. Over all kept columns
    // instead of the central half, <sigma> would come out about twice as large.
    BOOST_TEST(std::abs(t.fluctuation_over_d - expected_sheared) < 0.004, mean_surface.name);
  }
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
       {"snapshot.png", "surface.png", "profile.png", "theta_mid.png", "profile.csv", "surface.csv", "angles.csv"})
    BOOST_TEST(fs::exists(dir / "analysis" / figure), figure);
  // The angles' time series: one row per frame at the frame's time (write_run: 0.25 s apart),
  // the global angle alternating 28 and 28.5 deg. The per-frame fits of these piles were
  // measured within 0.11 deg of their exact angles (above); bound 0.3.
  std::ifstream angles(dir / "analysis" / "angles.csv");
  std::string line;
  std::getline(angles, line);
  BOOST_TEST(line == "time,angle_global_deg,angle_bottom_deg,angle_mid_deg,angle_top_deg");
  int rows = 0;
  while (std::getline(angles, line)) {
    double time = 0, global = 0;
    char comma = 0;
    std::istringstream row(line);
    row >> time >> comma >> global;
    BOOST_TEST_CONTEXT("angles.csv row " << rows << ": " << line) {
      BOOST_TEST(time == 0.25 * rows);
      BOOST_TEST(std::abs(global - (28.0 + 0.5 * (rows % 2))) < 0.3);
    }
    ++rows;
  }
  BOOST_TEST(rows == 6);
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
