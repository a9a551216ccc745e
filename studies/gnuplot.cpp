#include "studies/gnuplot.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "measure/run_frames.hpp"

extern char** environ;  // the process environment, passed on to gnuplot

namespace drumdem {

namespace {
std::string quoted(const std::filesystem::path& p) {
  std::string out = "'";
  for (char c : p.string()) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}
}  // namespace

void run_gnuplot(const std::filesystem::path& script_path, const std::string& script) {
  {
    std::ofstream out(script_path);
    out << script;
    if (!out) throw std::runtime_error("cannot write " + script_path.string());
  }
  // Spawned, not std::system(): system() ignores SIGINT in the caller while the child runs, so a
  // Ctrl-C during a figure killed gnuplot and was lost to drumdem, which then went on (a study
  // marked the point's analysis failed instead of stopping). Here the signal reaches both.
  // gnuplot runs in the script's folder (its data paths are relative), stderr onto stdout.
  const std::filesystem::path folder = script_path.parent_path().empty() ? "." : script_path.parent_path();
  const std::string folder_text = folder.string(), script_name = script_path.filename().string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder_text.c_str());
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::string program = "gnuplot";
  char* argv[] = {program.data(), const_cast<char*>(script_name.c_str()), nullptr};
  pid_t child = 0;
  const int spawned = posix_spawnp(&child, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw std::runtime_error("cannot start gnuplot for " + script_path.string() + ": " + std::strerror(spawned));
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("lost the gnuplot process for " + script_path.string());
  if (WIFSIGNALED(status))
    throw std::runtime_error("gnuplot was stopped by signal " + std::to_string(WTERMSIG(status)) + " on " +
                             script_path.string());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("gnuplot failed on " + script_path.string() + " (status " +
                             std::to_string(WEXITSTATUS(status)) + ")");
}

std::string grains_plot(const Frame& grains, const std::filesystem::path& data, double drum_radius,
                        double mean_radius) {
  constexpr double plot_pixels = 800;  // the plot's side inside the 900 x 860 canvas, about
  const bool as_dots = 2.0 * mean_radius / (2.1 * drum_radius) * plot_pixels < 2.0;
  constexpr std::size_t most_dots = 250000;
  const std::size_t every = as_dots ? (grains.size() + most_dots - 1) / most_dots : 1;
  std::string bytes;
  bytes.reserve(32 * (grains.size() / every + 1));
  const auto put = [&](double v) { bytes.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (std::size_t i = 0; i < grains.size(); i += every) {
    put(grains.x[i]);
    put(grains.y[i]);
    put(grains.radius[i]);
    put(std::hypot(grains.vx[i], grains.vy[i]));
  }
  write_file_atomically(data, bytes);
  std::string plot = quoted(data.filename()) + " binary format='%double%double%double%double' ";
  if (!as_dots) return plot + "using 1:2:3:4 with circles lc palette fs solid 1.0 noborder title 'grains'";
  return plot + "using 1:2:4 with dots lc palette title " +
         (every == 1 ? std::string("'grains (dots)'") : "'one grain in " + std::to_string(every) + " (dots)'");
}

void snapshot_figure(const std::filesystem::path& frame, const std::filesystem::path& png, double drum_radius,
                     double mean_radius, const std::string& title) {
  const std::string grains =
      grains_plot(read_frame(frame), png.parent_path() / (png.stem().string() + ".bin"), drum_radius, mean_radius);
  const double R = drum_radius * 1.05;
  std::ostringstream s;
  s.precision(10);
  s << "# drumdem snapshot: grains as disks coloured by speed, drum outline in black\n"
    << "set terminal pngcairo size 900,860 enhanced font 'Sans,11'\n"
    << "set output " << quoted(png.filename()) << "\n"
    << "set size ratio -1\n"
    << "set xrange [" << -R << ":" << R << "]\nset yrange [" << -R << ":" << R << "]\n"
    << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset cblabel 'speed |v| (m/s)'\n"
    << "set title " << quoted(title) << " noenhanced\n"
    << "set palette defined (0 '#2c3e91', 0.35 '#1fa187', 0.7 '#f7d13d', 1 '#d7301f')\n"
    << "set object 1 circle at 0,0 size " << drum_radius << " front fillstyle empty border lc rgb 'black' lw 2\n"
    << "set key top left\n"
    << "plot " << grains << "\n";
  run_gnuplot(png.parent_path() / (png.stem().string() + ".gp"), s.str());
}

}  // namespace drumdem
