// The readers of files that other tools, or a user's hands, may have put in a run directory:
// run.json, frames/index.csv and the frames. Each refuses what it cannot read, naming the file,
// the line and what is wrong, and none can be made to read outside frames/, to hang on a device
// or a FIFO, or to hold an unbounded line in memory.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <sys/stat.h>

#include <limits>

#include "io/vtk_frame.hpp"
#include "measure/run_frames.hpp"

using drumdem::FrameError;
using drumdem::read_run;

namespace {

const std::string good_frame = "id,x,y,vx,vy,omega,radius\n0,0.001,-0.002,0,0,0,5e-4\n1,-0.001,-0.002,0,0,0,5e-4\n";

// A run directory with one frame (the text given), listed by an index.csv (the text given).
fs::path run_with(const std::string& name, const std::string& frame, const std::string& index,
                  const std::string& run_json = R"({"scene": {"drum": {"radius": 0.012, "rpm": 40}}})") {
  const fs::path dir = scratch(name);
  fs::create_directories(dir / "frames");
  std::ofstream(dir / "run.json") << run_json;
  std::ofstream(dir / "frames" / "frame_000000.csv", std::ios::binary) << frame;
  std::ofstream(dir / "frames" / "index.csv", std::ios::binary) << index;
  return dir;
}

std::string refusal(const fs::path& dir) {
  try {
    read_run(dir, 0);
  } catch (const FrameError& e) {
    return e.what();
  }
  return "read without complaint";
}

const std::string good_index = "frame,time,file\n0,0,frame_000000.csv\n";

}  // namespace

BOOST_AUTO_TEST_SUITE(readers)

BOOST_AUTO_TEST_CASE(a_well_formed_run_reads) {
  const auto run = read_run(run_with("good", good_frame, good_index), 0);
  BOOST_TEST_REQUIRE(run.frames.size() == 1u);
  BOOST_TEST(run.frames[0].size() == 2u);
  BOOST_TEST(*run.drum_radius == 0.012);
}

BOOST_AUTO_TEST_CASE(index_csv_names_only_files_in_frames) {
  for (const std::string file : {"/dev/zero", "../run.json", "../../../../etc/passwd", "..", "sub\\frame.csv", ""}) {
    const std::string why = refusal(run_with("escape", good_frame, "frame,time,file\n0,0," + file + "\n"));
    BOOST_TEST(contains(why, "index.csv:2: the frame file '" + file + "' is not a plain file name in frames/"), why);
  }
}

BOOST_AUTO_TEST_CASE(a_frame_that_is_not_a_regular_file_is_refused_without_reading_it) {
  const fs::path dir = run_with("fifo", good_frame, "frame,time,file\n0,0,pipe.csv\n");
  BOOST_TEST_REQUIRE(::mkfifo((dir / "frames" / "pipe.csv").c_str(), 0600) == 0);  // opening it would block
  BOOST_TEST(contains(refusal(dir), "pipe.csv is not a regular file"), refusal(dir));
  fs::create_directories(dir / "frames" / "dir.csv");
  std::ofstream(dir / "frames" / "index.csv") << "frame,time,file\n0,0,dir.csv\n";
  BOOST_TEST(contains(refusal(dir), "dir.csv is not a regular file"), refusal(dir));
}

BOOST_AUTO_TEST_CASE(a_line_longer_than_the_limit_is_refused_with_its_number) {
  const std::string long_line = "0," + std::string(drumdem::max_csv_line_bytes, '1') + ",0,0,0,0,5e-4\n";
  const std::string why = refusal(run_with("long-line", good_frame + long_line, good_index));
  BOOST_TEST(contains(why, "frame_000000.csv:4: the line is longer than 4096 bytes"), why);
  // A line just under the limit is a line like any other (here, one whose number is too long).
  const std::string under = "0," + std::string(drumdem::max_csv_line_bytes - 20, '1') + ",0,0,0,0,5e-4\n";
  BOOST_TEST(!contains(refusal(run_with("under", good_frame + under, good_index)), "longer than"));
}

BOOST_AUTO_TEST_CASE(numbers_must_be_finite_radii_positive_and_frame_numbers_integers) {
  const std::pair<std::string, std::string> frames[] = {
      {"2,nan,0,0,0,0,5e-4\n", "frame_000000.csv:4: 'nan' is not a finite number"},
      {"2,0,inf,0,0,0,5e-4\n", "frame_000000.csv:4: 'inf' is not a finite number"},
      {"2,0,0,0,0,0,0\n", "frame_000000.csv:4: radius 0 is not > 0"},
      {"2,0,0,0,0,0,-5e-4\n", "frame_000000.csv:4: radius -5e-4 is not > 0"},
      {"2,0,0,0,0,0\n", "frame_000000.csv:4: expected 7 columns"},
  };
  for (const auto& [row, expected] : frames) {
    const std::string why = refusal(run_with("numbers", good_frame + row, good_index));
    BOOST_TEST(contains(why, expected), why);
  }
  for (const std::string frame : {"1e99", "-1", "99999999999", "0.5"}) {
    const std::string why =
        refusal(run_with("frame-number", good_frame, "frame,time,file\n" + frame + ",0,frame_000000.csv\n"));
    BOOST_TEST(contains(why, "index.csv:2: the frame number '" + frame + "' is not an integer"), why);
  }
  const std::string why = refusal(run_with("time", good_frame, "frame,time,file\n0,nan,frame_000000.csv\n"));
  BOOST_TEST(contains(why, "index.csv:2: 'nan' is not a finite number"), why);
}

BOOST_AUTO_TEST_CASE(run_json_must_name_its_drum_in_numbers) {
  BOOST_TEST(contains(
      refusal(run_with("drum", good_frame, good_index, R"({"scene": {"drum": {"radius": "big", "rpm": 40}}})")),
      "scene.drum.radius is \"big\", not a finite number"));
  BOOST_TEST(
      contains(refusal(run_with("drum", good_frame, good_index, R"({"scene": {"drum": {"rpm": 40}}})")), "run.json"));
  BOOST_TEST(contains(refusal(run_with("drum", good_frame, good_index, "[1, 2]")), "has no \"scene\" object"));
  BOOST_TEST(contains(refusal(run_with("drum", good_frame, good_index, "{\"scene\": ")), "run.json: "));
  const fs::path dir = run_with("json-dir", good_frame, good_index);
  fs::remove(dir / "run.json");
  fs::create_directories(dir / "run.json");
  BOOST_TEST(contains(refusal(dir), "run.json is not a regular file"), refusal(dir));
}

// The binary frame reader: what vtk_frame writes reads back bit for bit; every truncation of it,
// a count that disagrees with its blocks, and a NaN are refused with a FrameError, never read
// past the end (the sanitizer build runs this too) or accepted.
BOOST_AUTO_TEST_CASE(a_binary_frame_reads_back_exactly_and_a_damaged_one_is_refused) {
  drumdem::Grains g;
  g.add(0.001, -0.002, 0.25, -1.5, 30.0, 5e-4, 4e-6, 0.5);
  g.add(-0.001, -0.0021, 1.0 / 3.0, 0.0, -2.0, 4.5e-4, 4e-6, 0.5);
  const std::string bytes = drumdem::vtk_frame(g);
  const drumdem::Frame f = drumdem::parse_frame_vtp(bytes, "good.vtp");
  BOOST_TEST(f.x == g.x);
  BOOST_TEST(f.y == g.y);
  BOOST_TEST(f.vx == g.vx);
  BOOST_TEST(f.vy == g.vy);
  BOOST_TEST(f.omega == g.omega);
  BOOST_TEST(f.radius == g.radius);
  const auto why = [](const std::string& text) -> std::string {
    try {
      drumdem::parse_frame_vtp(text, "bad.vtp");
    } catch (const FrameError& e) {
      return e.what();
    }
    return "read without complaint";
  };
  // Every cut before the last block's end (the closing tags after it are not needed).
  const std::size_t data_end = bytes.rfind("\n</AppendedData>");
  for (std::size_t cut = 0; cut < data_end; ++cut)
    BOOST_TEST(why(bytes.substr(0, cut)) != "read without complaint", cut);
  std::string more = bytes;
  more.replace(more.find("NumberOfPoints=\"2\""), 18, "NumberOfPoints=\"3\"");
  BOOST_TEST(contains(why(more), "radius: its block holds 16 bytes; expected 24 for 3 grains"), why(more));
  std::string nan = bytes;
  const double not_a_number = std::numeric_limits<double>::quiet_NaN();
  const std::string data = "<AppendedData encoding=\"raw\">\n_";
  nan.replace(nan.find(data) + data.size() + 8, 8, reinterpret_cast<const char*>(&not_a_number),
              8);  // grain 0's radius
  BOOST_TEST(contains(why(nan), "radius of grain 0 is not finite"), why(nan));
  // Values the writer never writes: a radius of 0, an infinite x, a z off the plane.
  const auto with_double = [&](std::size_t array, std::size_t index, double value) {
    std::size_t at = bytes.find(data) + data.size();
    const std::size_t components[] = {1, 3, 1, 1, 3};  // radius, velocity, omega, id, Points
    for (std::size_t a = 0; a < array; ++a) at += 8 + 8 * components[a] * 2;
    std::string out = bytes;
    out.replace(at + 8 + 8 * index, 8, reinterpret_cast<const char*>(&value), 8);
    return out;
  };
  BOOST_TEST(contains(why(with_double(0, 0, 0.0)), "radius of grain 0 is not > 0"), why(with_double(0, 0, 0.0)));
  const double infinity = std::numeric_limits<double>::infinity();
  BOOST_TEST(contains(why(with_double(4, 3, infinity)), "x of grain 1 is not finite"),
             why(with_double(4, 3, infinity)));
  BOOST_TEST(contains(why(with_double(4, 5, 1e-3)), "z of grain 1 is not 0"), why(with_double(4, 5, 1e-3)));
  BOOST_TEST(contains(why(with_double(1, 2, 0.5)), "vz of grain 0 is not 0"), why(with_double(1, 2, 0.5)));
  // A layout the writer never writes: two components to the velocity, omega read from radius's block.
  std::string two = bytes;
  two.replace(two.find("NumberOfComponents=\"3\""), 22, "NumberOfComponents=\"2\"");
  BOOST_TEST(contains(why(two), "velocity: expected 3 component(s) a grain"), why(two));
  std::string moved = bytes;
  const std::size_t omega_tag = moved.find("Name=\"omega\"");
  const std::size_t offset_at = moved.find("offset=\"", omega_tag) + 8;
  moved.replace(offset_at, moved.find('"', offset_at) - offset_at, "0");
  BOOST_TEST(contains(why(moved), "omega: offset 0; drumdem writes it at"), why(moved));
}

BOOST_AUTO_TEST_SUITE_END()
