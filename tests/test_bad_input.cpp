// The hostile-input catalogue: every file under tests/bad-input/ starts with the line
// "# error: MESSAGE", the exact first line drumdem must print after "drumdem: error: " ({file}
// stands for the file's path, {dir} for its folder, {root} for the repository). Each is checked through the command
// line (exit status 2, bounded time and memory) and, for scenes, through the parser in-process.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <sys/resource.h>

#include <algorithm>

#include "scene/scene.hpp"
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
  BOOST_TEST(!fs::exists(out / "run.json"), file.filename() << " wrote a run before refusing");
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

BOOST_AUTO_TEST_CASE(the_scene_parser_refuses_each_in_process_without_allocating_absurd_sizes) {
  const long before = max_rss_kb();
  int refused_by_parser = 0;
  for (const auto& f : files("scenes")) {
    try {
      drumdem::load_scene(f);
      // Parses, but is refused later (grain placement, integrator name): the command test covers it.
    } catch (const drumdem::SceneError& e) {
      BOOST_TEST(first_line_of(e.what()) == expected_error(f), f.filename());
      ++refused_by_parser;
    }
  }
  BOOST_TEST(refused_by_parser >= 30);
  BOOST_TEST(max_rss_kb() - before < 200 * 1024,
             "the parser grew the process by " << (max_rss_kb() - before) / 1024 << " MiB");
}

BOOST_AUTO_TEST_CASE(the_study_parser_refuses_each_in_process) {
  for (const auto& f : files("studies")) {
    try {
      drumdem::load_study(f);
      BOOST_TEST(false, f.filename() << " was accepted");
    } catch (const drumdem::StudyError& e) {
      BOOST_TEST(first_line_of(e.what()) == expected_error(f), f.filename());
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()

BOOST_AUTO_TEST_SUITE(fuzz_regressions)

BOOST_AUTO_TEST_CASE(fuzz_regressions_are_refused_cleanly) {
  int replayed = 0;
  for (const auto& e : fs::directory_iterator(catalogue.parent_path() / "fuzz-regressions")) {
    if (e.path().extension() == ".md") continue;
    std::string escaped;
    try {
      drumdem::load_scene_from_string(slurp(e.path()), {}, e.path().string());
    } catch (const drumdem::SceneError&) {
    } catch (const std::exception& other) {
      escaped = other.what();
    }
    BOOST_TEST(escaped.empty(), e.path().filename() << " raised something other than SceneError: " << escaped);
    ++replayed;
  }
  BOOST_TEST_MESSAGE(replayed << " fuzz regression inputs replayed");
}

BOOST_AUTO_TEST_SUITE_END()
