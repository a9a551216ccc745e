#include "app/point_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "integrators/simulation.hpp"

extern char** environ;

namespace drumdem {

namespace {
std::vector<std::string> run_arguments(const RunOptions& o) {
  std::vector<std::string> args = {"drumdem", "run"};
  if (!o.scene.empty()) args.push_back(o.scene.string());
  if (!o.resume.empty()) {
    args.insert(args.end(), {"--resume", o.resume.string()});
  } else {
    args.insert(args.end(), {"--out", o.out.string()});
  }
  for (const auto& override_text : o.overrides) args.insert(args.end(), {"--set", override_text});
  if (o.force) args.push_back("--force");
  if (o.allow_coarse_dt) args.push_back("--allow-coarse-dt");
  if (!o.snapshot) args.push_back("--no-snapshot");
  if (!o.paraview) args.push_back("--no-paraview");
  if (o.quiet) args.push_back("--quiet");
  if (o.threads) args.insert(args.end(), {"--threads", std::to_string(*o.threads)});
  args.push_back("--as-study-point");
  return args;
}

void on_stop_signal(int) { request_stop(); }
}  // namespace

std::string PointProcess::ended_by() const {
  if (!signal) return "exit status " + std::to_string(exit_code);
  const char* name = sigabbrev_np(*signal);
  return "signal " + std::to_string(*signal) + (name ? " (SIG" + std::string(name) + ")" : std::string());
}

PointProcess run_in_own_process(const RunOptions& options, const std::filesystem::path& log_file) {
  const std::vector<std::string> args = run_arguments(options);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0)
    throw std::runtime_error(std::string("cannot start drumdem run for a point: ") + std::strerror(spawned));

  PointProcess p;
  bool passed_on = false;
  int status = 0;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (stop_requested() && !passed_on) {
      ::kill(pid, SIGINT);
      passed_on = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFSIGNALED(status))
    p.signal = WTERMSIG(status);
  else
    p.exit_code = WEXITSTATUS(status);
  std::ifstream in(log_file);
  std::stringstream text;
  text << in.rdbuf();
  p.log = text.str();
  return p;
}

void become_study_point() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const pid_t study = ::getppid();
  ::prctl(PR_SET_PDEATHSIG, SIGINT);
  if (::getppid() != study) request_stop();  // the study died before the line above
}

}  // namespace drumdem
