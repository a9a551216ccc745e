// The hostile-input catalogue: every file under tests/bad-input/ starts with the line
// "# error: MESSAGE", the exact first line drumdem must print after "drumdem: error: " ({file}
// stands for the file's path, {dir} for its folder, {root} for the repository). Each is checked through the command
// line (exit status 2, bounded time and memory) and, for scenes, through the parser in-process.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iterator>

#include "integrators/integrators.hpp"
#include "integrators/stability.hpp"
#include "scene/initial_state.hpp"
#include "scene/scene.hpp"
#include "scene/toml_text.hpp"
#include "studies/study_file.hpp"

namespace {

const fs::path catalogue = fs::path(DRUMDEM_SOURCE_DIR) / "tests" / "bad-input";

std::vector<fs::path> files(const std::string& kind) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(catalogue / kind))
    if (e.path().extension() == ".toml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size())
    s.replace(at, from.size(), to);
  return s;
}

std::string expected_error(const fs::path& file) {
  const std::string line = first_line(file);
  const std::string prefix = "# error: ";
  BOOST_TEST_REQUIRE(line.rfind(prefix, 0) == 0, file.filename() << " does not start with '# error: '");
  std::string message = line.substr(prefix.size());
  message = replace_all(message, "{file}", file.string());
  message = replace_all(message, "{dir}", file.parent_path().string());
  return replace_all(message, "{root}", fs::path(DRUMDEM_SOURCE_DIR).lexically_normal().string());
}

std::string first_line_of(const std::string& text) { return text.substr(0, text.find('\n')); }

long max_rss_kb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// Runs drumdem on a bad file with a wall-time bound and, outside sanitizer builds (whose
// shadow memory needs terabytes of address space), a 2 GiB address-space bound.
void check_command(const std::string& subcommand, const fs::path& file) {
  const std::string expected = expected_error(file);
  const fs::path out = scratch("bad-out");
#ifdef DRUMDEM_SANITIZED
  const std::string limit;
#else
  const std::string limit = "ulimit -v 2097152; ";
#endif
  const Result r =
      shell(limit + "timeout 30 \"$DRUMDEM\" " + subcommand + " '" + file.string() + "' --out '" + out.string() + "'");
  BOOST_TEST(r.status == 2, file.filename() << ": exit status " << r.status << "\n" << r.output);
  BOOST_TEST(first_line_of(r.output) == "drumdem: error: " + expected, file.filename());
  // Whatever the command would write (a run: run.json, frames, checkpoint; a study: study.json,
  // points/, reports) goes under --out: a refused file leaves nothing there, not even the folder.
  std::string written;
  if (fs::exists(out))
    for (const auto& e : fs::recursive_directory_iterator(out))
      written += " " + e.path().lexically_relative(out).string();
  BOOST_TEST(!fs::exists(out),
             file.filename() << " wrote before refusing:" << (written.empty() ? " an empty --out folder" : written));
}

// Entries in a folder, whatever their names: the catalogue's own listing filters by extension,
// and a count from it could not notice a file it skipped.
std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

BOOST_AUTO_TEST_SUITE(bad_input)

BOOST_AUTO_TEST_CASE(the_catalogue_has_at_least_thirty_scenes_and_ten_studies) {
  BOOST_TEST(files("scenes").size() >= 30u);
  BOOST_TEST(files("studies").size() >= 10u);
}

BOOST_AUTO_TEST_CASE(every_bad_scene_gets_its_exact_error_from_drumdem_run, *boost::unit_test::label("integration")) {
  for (const auto& f : files("scenes")) check_command("run", f);
}

BOOST_AUTO_TEST_CASE(every_bad_study_gets_its_exact_error_from_drumdem_study, *boost::unit_test::label("integration")) {
  for (const auto& f : files("studies")) check_command("study", f);
}

// Every bad scene is refused in-process by the stage of drumdem run that refuses it before
// writing anything (app/run_scene.cpp): the parser, the scheme's name (which the run prefixes
// with the file), the grains' placement, or a contact spring's stability limit. A file accepted by all three fails, and
// so does a file in the folder that the listing skipped.
BOOST_AUTO_TEST_CASE(the_scene_parser_refuses_each_in_process_without_allocating_absurd_sizes) {
  const long before = max_rss_kb();
  std::size_t refused = 0, refused_by_parser = 0;
  for (const auto& f : files("scenes")) {
    std::string message = "(accepted)";
    try {
      const drumdem::Scene scene = drumdem::load_scene(f);
      try {
        drumdem::make_integrator(scene.integrator.scheme);
      } catch (const drumdem::SceneError& e) {
        throw drumdem::SceneError(f.string() + ": " + e.what());
      }
      drumdem::refuse_unstable_contact_springs(scene, drumdem::initial_grains(scene));
    } catch (const drumdem::SceneError& e) {
      message = first_line_of(e.what());
      ++refused;
    }
    BOOST_TEST(message == expected_error(f), f.filename() << ": " << message);
    try {
      drumdem::load_scene(f);
    } catch (const drumdem::SceneError&) {
      ++refused_by_parser;
    }
  }
  BOOST_TEST_MESSAGE(refused << " bad scenes refused in-process, " << refused_by_parser << " of them by the parser");
  BOOST_TEST(refused == entries(catalogue / "scenes"));
  BOOST_TEST(max_rss_kb() - before < 200 * 1024,
             "the parser grew the process by " << (max_rss_kb() - before) / 1024 << " MiB");
}

BOOST_AUTO_TEST_CASE(the_study_parser_refuses_each_in_process) {
  std::size_t refused = 0;
  for (const auto& f : files("studies")) {
    try {
      drumdem::load_study(f);
      BOOST_TEST(false, f.filename() << " was accepted");
    } catch (const drumdem::StudyError& e) {
      BOOST_TEST(first_line_of(e.what()) == expected_error(f), f.filename());
      ++refused;
    }
  }
  BOOST_TEST(refused == entries(catalogue / "studies"));
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(fuzz_regressions)

// Each input X once crashed or hung a fuzz target; X.expected says what the parser must do with
// it now: "refused: " and the first line of its SceneError ({file} for the input's path), or
// "accepted" for an input that is valid TOML and a valid scene. Every other file in the folder
// but the README must be such an input, and there must be at least one.
BOOST_AUTO_TEST_CASE(fuzz_regressions_are_refused_cleanly) {
  const fs::path folder = catalogue.parent_path() / "fuzz-regressions";
  std::size_t replayed = 0, expectations = 0;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().filename() == "README.md") continue;
    if (e.path().extension() == ".expected") {
      ++expectations;
      continue;
    }
    fs::path expectation_file = e.path();
    expectation_file += ".expected";
    BOOST_TEST_REQUIRE(fs::exists(expectation_file), e.path().filename() << " has no " << expectation_file.filename());
    const std::string expected = replace_all(first_line_of(slurp(expectation_file)), "{file}", e.path().string());
    std::string outcome = "accepted", escaped;
    try {
      drumdem::load_scene_from_string(slurp(e.path()), {}, e.path().string());
    } catch (const drumdem::SceneError& refusal) {
      outcome = "refused: " + first_line_of(refusal.what());
    } catch (const std::exception& other) {
      escaped = other.what();
    }
    BOOST_TEST(escaped.empty(), e.path().filename() << " raised something other than SceneError: " << escaped);
    BOOST_TEST(outcome == expected, e.path().filename() << ": " << outcome);
    ++replayed;
  }
  BOOST_TEST_MESSAGE(replayed << " fuzz regression inputs replayed");
  BOOST_TEST(replayed >= 1u);
  BOOST_TEST(replayed == expectations, "each input has its .expected and each .expected its input");
  BOOST_TEST(replayed + expectations + 1 == entries(folder), "files in " << folder << " that are neither");
}

BOOST_AUTO_TEST_SUITE_END()

// The limits of src/scene/toml_text.hpp on documents too large to keep in the catalogue, built
// here in memory. Each must be refused with its message within a second: the time bound is a
// generous one for "no hang" (the project's rule for timing asserts), not a benchmark; the scan
// itself takes milliseconds, and toml11 took seconds to minutes on the long lines, or crashed on
// the deep ones.
BOOST_AUTO_TEST_SUITE(toml_limits)

namespace {

std::string repeat(const std::string& piece, std::size_t times) {
  std::string out;
  out.reserve(piece.size() * times);
  for (std::size_t k = 0; k < times; ++k) out += piece;
  return out;
}

// The first line of the error the parser gives, and the seconds it took.
std::pair<std::string, double> refusal(const std::function<void()>& parse) {
  const auto started = std::chrono::steady_clock::now();
  std::string message = "(accepted)";
  try {
    parse();
  } catch (const std::exception& e) {
    message = first_line_of(e.what());
  }
  return {message, std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()};
}

void check_scene_refused(const std::string& what, const std::string& text, const std::string& expected) {
  const auto [message, seconds] = refusal([&] { drumdem::load_scene_from_string(text, {}, "generated.toml"); });
  BOOST_TEST(message == "generated.toml: " + expected, what << ": " << message);
  BOOST_TEST(seconds < 1.0, what << " took " << seconds << " s to refuse");
}

void check_study_refused(const std::string& what, const std::string& text, const std::string& expected) {
  const fs::path file = fs::path(DRUMDEM_SOURCE_DIR) / "studies" / "generated.toml";
  const auto [message, seconds] = refusal([&] { drumdem::load_study_from_string(text, file); });
  BOOST_TEST(message == file.string() + ": " + expected, what << ": " << message);
  BOOST_TEST(seconds < 1.0, what << " took " << seconds << " s to refuse");
}

std::string too_deep(int line, int column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column) +
         ": arrays and inline tables nested more than 16 deep (limit: 16 levels, each part of a dotted key inside an "
         "inline table counting one)";
}

const std::string grains_hint = "; explicit [[grains]] lists longer than about 10^5 grains are not supported";

}  // namespace

BOOST_AUTO_TEST_CASE(deep_long_and_many_are_refused_with_their_limit_within_a_second) {
  const std::size_t n = 10'000;
  check_scene_refused("array 10^4 deep", "x = " + repeat("[", n) + repeat("]", n) + "\n", too_deep(1, 21));
  check_scene_refused("inline table 10^4 deep", "x = " + repeat("{a=", n) + "1" + repeat("}", n) + "\n",
                      too_deep(1, 53));
  check_scene_refused("arrays and inline tables 10^4 deep", "x = " + repeat("[{a=", n) + "1" + repeat("}]", n) + "\n",
                      too_deep(1, 37));
  check_scene_refused("dotted keys in inline tables", "x = {a.a.a.a.a.a.a.a = {a.a.a.a.a.a.a.a = {b = 1}}}\n",
                      too_deep(1, 43));
  check_scene_refused("array 10^6 deep", "x = " + repeat("[", 1'000'000) + "\n", too_deep(1, 21));
  check_scene_refused("dotted key of 10^4 parts", repeat("a.", n) + "a = 1\n",
                      "line 1, column 65: a dotted key with more than 32 parts (limit: 32 parts)");
  check_scene_refused("dotted key of 10^4 quoted parts", repeat("\"a\".", n) + "a = 1\n",
                      "line 1, column 129: a dotted key with more than 32 parts (limit: 32 parts)");
  check_scene_refused("table header of 10^4 parts", "[" + repeat("a.", n) + "a]\n",
                      "line 1, column 66: a dotted key with more than 32 parts (limit: 32 parts)");
  check_scene_refused("key of 10^6 bytes", repeat("k", 1'000'000) + " = 1\n",
                      "line 1, column 1: a key of 1000000 bytes (limit: 256 bytes)");
  check_scene_refused("quoted key of 257 bytes", "[drum]\n'" + repeat("k", 257) + "' = 1\n",
                      "line 2, column 1: a key of 257 bytes (limit: 256 bytes)");
  check_scene_refused(
      "200 001 table headers", repeat("[[grains]]\n", 200'001),
      "line 200001, column 1: more than 200000 table headers (limit: 200000 tables" + grains_hint + ")");
  check_scene_refused("10^6 + 1 keys", repeat("a = 1\n", 1'000'001),
                      "line 1000001, column 3: more than 1000000 keys (limit: 1000000 keys" + grains_hint + ")");
  check_scene_refused("1 500 010 key parts", repeat("a.b.c.d.e.f.g.h.i.j = 1\n", 150'001),
                      "line 150001, column 1: more than 1500000 key parts in the file, a dotted key counting each "
                      "part (limit: 1500000" +
                          grains_hint + ")");
  check_scene_refused(
      "200 001 array elements", "x = [\n" + repeat("1,\n", 200'001) + "]\n",
      "line 200002, column 1: more than 200000 array elements in the file (limit: 200000" + grains_hint + ")");
  const std::string rereading =
      "too many keys and values on long lines: toml11 rereads a line for each key and value on it, here more than "
      "10000000 bytes in all over the lines longer than 1000 bytes (limit: 10000000; break long arrays over several "
      "lines, write long inline tables as [tables])";
  check_scene_refused("10^5 values on one line", "x = [" + repeat("1,", 100'000) + "]\n",
                      "line 1, column 1: " + rereading);
  check_scene_refused("inline table of 10^5 keys on one line", "x = {" + repeat("a=1,", 100'000) + "a=1}\n",
                      "line 1, column 1: " + rereading);
  check_scene_refused(
      "a file of 32 MiB and one byte",
      repeat("# a comment of 64 bytes, to make a file just too big to read...\n", 1 << 19) + "x",
      "line 524289, column 1: the file is longer than 33554432 bytes (limit: 33554432 bytes" + grains_hint + ")");
  {
    // A --set value is parsed on its own: the same limits.
    const auto [message, seconds] = refusal([&] {
      drumdem::load_scene_from_string("name = \"a\"\n", {drumdem::parse_override("name=" + repeat("[", n))},
                                      "set.toml");
    });
    BOOST_TEST(message == "--set name: " + too_deep(1, 17));
    BOOST_TEST(seconds < 1.0);
  }
  check_study_refused("study value 10^4 deep", "[sweep]\n\"integrator.dt\" = " + repeat("[", n) + repeat("]", n) + "\n",
                      too_deep(2, 35));
  check_study_refused("study dotted key of 10^4 parts", "[sweep]\n" + repeat("a.", n) + "a = [1]\n",
                      "line 2, column 65: a dotted key with more than 32 parts (limit: 32 parts)");
  check_study_refused("study of 1 MiB and one byte", repeat("# a comment of 32 bytes, ok....\n", 1 << 15) + "x",
                      "line 32769, column 1: the file is longer than 1048576 bytes (limit: 1048576 bytes)");
}

BOOST_AUTO_TEST_CASE(an_endless_file_is_read_only_up_to_the_size_limit, *boost::unit_test::label("integration")) {
  // /dev/zero was read whole (forever, or until memory ran out); now only the limit and a byte.
#ifdef DRUMDEM_SANITIZED
  const std::string limit;  // shadow memory needs terabytes of address space
#else
  const std::string limit = "ulimit -v 2097152; ";
#endif
  const Result scene = shell(limit + "timeout 30 \"$DRUMDEM\" run /dev/zero --out " + scratch("zero-out").string());
  BOOST_TEST(scene.status == 2, scene.output);
  BOOST_TEST(first_line_of(scene.output) ==
             "drumdem: error: /dev/zero: line 1, column 33554433: the file is longer than 33554432 bytes (limit: "
             "33554432 bytes" +
                 grains_hint + ")");
  const Result study = shell("timeout 30 \"$DRUMDEM\" study /dev/zero --out " + scratch("zero-out").string());
  BOOST_TEST(study.status == 2, study.output);
  BOOST_TEST(first_line_of(study.output) ==
             "drumdem: error: /dev/zero: line 1, column 1048577: the file is longer than 1048576 bytes (limit: 1048576 "
             "bytes)");
}

BOOST_AUTO_TEST_CASE(brackets_in_strings_and_comments_are_not_nesting) {
  // With a depth limit of 1, only the one array of each document below may open.
  drumdem::TomlLimits tight = drumdem::scene_toml_limits;
  tight.max_depth = 1;
  const std::string b = repeat("[", 70) + repeat("{", 70);
  const std::vector<std::string> documents = {
      "a = \"" + b + "\"\nx = [1]\n",
      "a = \"\\\"" + b + "\\\\\" # " + b + "\nx = [1]\n",
      "a = '" + b + "\\'\nx = [1]\n",
      "a = \"\"\"\n" + b + "\n\"\" \\\"\"\" " + b + "\n\"\"\"\"\"\nx = [1]\n",
      "a = '''\n" + b + "\n'' " + b + "\n'''''\nx = [1]\n",
      "# " + b + "\nx = [ # " + b + "\n  \"" + b + "\", '" + b + "', \"\"\"" + b + "\"\"\",\n]\n",
      "[t.\"" + b + "\".'" + b + "'] # " + b + "\n\"" + b + "\" = [1]\n",
      "x = [\"]]]]\", ']]]]', 1979-05-27 07:32:00, 1.5e-3, inf, true]\n",
  };
  for (const auto& text : documents) {
    const auto problem = drumdem::toml_structure_problem(text, tight);
    BOOST_TEST(!problem, text.substr(0, 60) << "...: " << problem.value_or(""));
  }
  // ... while a second level is refused, wherever it is.
  for (const std::string text : {"x = [[1]]\n", "x = [\n\"[\", [\n1]]\n", "x = {a = [1]}\n", "x = [ # ]\n {} ]\n"})
    BOOST_TEST(drumdem::toml_structure_problem(text, tight).has_value(), text);
}

BOOST_AUTO_TEST_CASE(an_explicit_list_of_100000_grains_loads) {
  // One [[grains]] table of eight keys per grain, every digit written: 22 MB. Under the
  // sanitizers (15 times slower) a tenth of it: that the limits let 10^5 grains through is the
  // release build's to check, that a long list is read cleanly is theirs.
#ifdef DRUMDEM_SANITIZED
  const int count = 10'000;
#else
  const int count = 100'000;
#endif
  std::string text =
      "name = \"grains\"\ngravity = 9.81\n[drum]\nradius = 1.0\n[contact]\nstiffness = 200.0\nrestitution = 0.9\n"
      "[integrator]\ndt = 5e-6\n[run]\nduration = 0.01\nfps = 100.0\n";
  char grain[512];
  for (int k = 0; k < count; ++k) {
    const double x = -0.6 + 0.003 * (k % 400) + 1.2345678901234567e-7, y = -0.6 + 0.003 * (k / 400);
    std::snprintf(grain, sizeof grain,
                  "\n[[grains]]\nx = %.17g\ny = %.17g\nvx = %.17g\nvy = %.17g\nomega = %.17g\nradius = %.17g\n"
                  "mass = %.17g\ninertia_factor = 0.5\n",
                  x, y, 0.1234567890123 * x, -0.1234567890123 * y, 1.2345678901234567, 1.0000000000000002e-3,
                  4.0000000000000001e-6);
    text += grain;
  }
  BOOST_TEST_MESSAGE(count << " grains: " << text.size() << " bytes of TOML");
  BOOST_TEST(text.size() > static_cast<std::size_t>(count) * 200);
  auto started = std::chrono::steady_clock::now();
  BOOST_TEST(!drumdem::toml_document_problem(text, drumdem::scene_toml_limits));
  const double scan = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  started = std::chrono::steady_clock::now();
  const drumdem::Scene scene = drumdem::load_scene_from_string(text, {}, "grains.toml");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  BOOST_TEST_MESSAGE(count << " grains: the limits checked in " << scan << " s; parsed (toml11) and validated in "
                           << seconds << " s");
  BOOST_TEST(scene.grains.size() == static_cast<std::size_t>(count));
  BOOST_TEST(scene.grains.back().y == -0.6 + 0.003 * ((count - 1) / 400));
}

BOOST_AUTO_TEST_SUITE_END()
