#include "studies/gnuplot.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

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
  const std::string command = "cd " + quoted(script_path.parent_path().empty() ? "." : script_path.parent_path()) +
                              " && gnuplot " + quoted(script_path.filename()) + " 2>&1";
  const int status = std::system(command.c_str());
  if (status != 0)
    throw std::runtime_error("gnuplot failed on " + script_path.string() + " (status " + std::to_string(status) + ")");
}

void snapshot_figure(const std::filesystem::path& frame_csv, const std::filesystem::path& png, double drum_radius,
                     const std::string& title) {
  const auto data =
      std::filesystem::relative(std::filesystem::absolute(frame_csv), std::filesystem::absolute(png).parent_path());
  std::ostringstream s;
  s.precision(10);
  const double R = drum_radius * 1.05;
  s << "# drumdem snapshot: grains as disks coloured by speed, drum outline in black\n"
    << "set terminal pngcairo size 900,860 enhanced font 'Sans,11'\n"
    << "set output " << quoted(png.filename()) << "\n"
    << "set datafile separator ','\n"
    << "set size ratio -1\n"
    << "set xrange [" << -R << ":" << R << "]\nset yrange [" << -R << ":" << R << "]\n"
    << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset cblabel 'speed |v| (m/s)'\n"
    << "set title " << quoted(title) << " noenhanced\n"
    << "set palette defined (0 '#2c3e91', 0.35 '#1fa187', 0.7 '#f7d13d', 1 '#d7301f')\n"
    << "set object 1 circle at 0,0 size " << drum_radius << " front fillstyle empty border lc rgb 'black' lw 2\n"
    << "set key top left\n"
    << "plot " << quoted(data)
    << " every ::1 using 2:3:7:(sqrt($4**2+$5**2)) with circles lc palette fs solid 1.0 noborder title 'grains'\n";
  run_gnuplot(png.parent_path() / (png.stem().string() + ".gp"), s.str());
}

}  // namespace drumdem
