#pragma once
// Small helpers shared by the test suites.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>
#include <variant>

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

namespace fs = std::filesystem;

// The alternatives of a std::variant as a std::tuple: Boost.Test's templated cases take their
// type list from it, so a scheme added to AnyIntegrator is tested without editing a test.
template <class Variant>
struct alternatives_of;
template <class... Alternatives>
struct alternatives_of<std::variant<Alternatives...>> {
  using type = std::tuple<Alternatives...>;
};

// What a drumdem command (or a shell script) printed, and its exit status.
struct Result {
  int status;
  std::string output;
};

// A fresh path under this test process's scratch directory.
inline fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("drumdem-test-" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

inline fs::path write_scene(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name + ".toml");
  std::ofstream(p) << text;
  return p;
}

// Runs a bash script with $DRUMDEM set to the binary under test.
inline Result shell(const std::string& script) {
  const fs::path log = scratch("log.txt");
  const fs::path file = scratch("script.sh");
  std::ofstream(file) << "DRUMDEM='" << DRUMDEM_BINARY << "'\n" << script << "\n";
  const std::string command = "bash " + file.string() + " > " + log.string() + " 2>&1";
  const int raw = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WEXITSTATUS(raw), text.str()};
}

inline Result run_drumdem(const std::string& args) { return shell("\"$DRUMDEM\" " + args); }

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string first_line(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  return line;
}

// The 200-grain drum the run and restart tests share: radius 0.012 m at 40 rpm, seed 7, with
// the simulated duration and frame rate each test needs.
inline std::string small_drum_scene(const std::string& duration, const std::string& fps) {
  return R"(
name = "small-drum"
[drum]
radius = 0.012
rpm = 40
[fill]
count = 200
radius = 5e-4
spread = 0.1
mass = 4e-6
[contact]
stiffness = 200.0
restitution = 0.9
friction = 0.6
[integrator]
dt = 5e-6
[run]
duration = )" +
         duration + "\nfps = " + fps + "\nseed = 7\n";
}
