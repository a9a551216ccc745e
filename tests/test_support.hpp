#pragma once
// Small helpers shared by the test suites.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

namespace fs = std::filesystem;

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


