#include "studies/analysis_figures.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "studies/gnuplot.hpp"

namespace drumdem {

void write_angles_csv(const RunFrames& run, const SurfaceAnalysis& s, const std::filesystem::path& file) {
  std::ofstream f(file);
  f.precision(10);
  f << "time,angle_global_deg,angle_bottom_deg,angle_mid_deg,angle_top_deg\n";
  for (std::size_t k = 0; k < s.angle_frames.size(); ++k)
    f << run.frames[static_cast<std::size_t>(s.angle_frames[k])].time << "," << s.global_angle_per_frame[k] << ","
      << s.bottom_angle_per_frame[k] << "," << s.mid_angle_per_frame[k] << "," << s.top_angle_per_frame[k] << "\n";
}

void write_analysis_figures(const RunFrames& run, const SurfaceAnalysis& s, const VelocityProfile& p,
                            const std::filesystem::path& dir) {
  const double R = *run.drum_radius;
  const Frame& last = run.frames.back();
  const std::string grains = grains_plot(last, dir / "snapshot.bin", R, 0.5 * run.mean_diameter());
  {
    std::ofstream f(dir / "surface.csv");
    f << "x,y,frame\n";
    for (const auto& pt : s.points) f << pt.x << "," << pt.y << "," << pt.frame << "\n";
  }
  {
    std::ofstream f(dir / "profile.csv");
    f << "depth_over_R,velocity,velocity_uncertainty,samples\n";
    for (std::size_t k = 0; k < p.depth.size(); ++k)
      f << p.depth[k] / R << "," << p.velocity[k] << ","
        << (p.velocity_uncertainty[k] ? *p.velocity_uncertainty[k] : 0.0) << "," << p.samples[k] << "\n";
    std::ofstream g(dir / "profile_derivative.csv");
    g << "depth_over_R,derivative\n";
    for (std::size_t k = 0; k < p.derivative.size(); ++k)
      g << p.derivative_depth[k] / R << "," << p.derivative[k] << "\n";
  }
  write_angles_csv(run, s, dir / "angles.csv");
  const double a = s.global.slope, b = s.global.intercept, n = std::sqrt(1 + a * a);
  const double mx = -a * b / (1 + a * a), my = b / (1 + a * a);
  std::ostringstream snap;
  snap << "set terminal pngcairo size 900,860 enhanced font 'Sans,11'\nset output 'snapshot.png'\n"
       << "set size ratio -1\nset xrange [" << -1.05 * R << ":" << 1.05 * R << "]\nset yrange [" << -1.05 * R << ":"
       << 1.05 * R << "]\n"
       << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset cblabel 'speed |v| (m/s)'\nset key top left\n"
       << "set title 'last analysed frame (t = " << last.time << " s): mean surface and its normal'\n"
       << "set object 1 circle at 0,0 size " << R << " front fillstyle empty border lc rgb 'black' lw 2\n"
       << "set palette defined (0 '#2c3e91', 0.35 '#1fa187', 0.7 '#f7d13d', 1 '#d7301f')\n"
       << "plot " << grains << ", "
       << "[" << -R << ":" << R << "] " << a << "*x+" << b << " with lines lw 2 lc rgb 'black' title 'fitted surface', "
       << "'+' using (" << mx << "+($0/100.0)*" << p.wall_depth << "*" << a / n << "):(" << my << "-($0/100.0)*"
       << p.wall_depth << "/" << n
       << ") every ::0::100 with lines lw 2 lc rgb 'blue' title 'normal (velocity profile)'\n";
  run_gnuplot(dir / "snapshot.gp", snap.str());

  auto line = [](const LineFit& f) {
    std::ostringstream o;
    o.precision(10);
    o << f.slope << "*x+" << f.intercept;
    return o.str();
  };
  std::ostringstream surf;
  surf << "set terminal pngcairo size 900,600 enhanced font 'Sans,11'\nset output 'surface.png'\nset datafile "
          "separator ','\n"
       << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset key top left\nset grid\n"
       << "set title 'surface points of all frames and the local fits'\n"
       << "plot 'surface.csv' every ::1 using 1:2 with points pt 7 ps 0.4 lc rgb 'gray50' title 'highest grain per "
          "column', "
       << line(s.bottom) << " lw 2 title sprintf('bottom %.1f deg', " << s.bottom.angle_degrees() << "), "
       << line(s.mid) << " lw 2 title sprintf('mid %.1f deg', " << s.mid.angle_degrees() << "), " << line(s.top)
       << " lw 2 title sprintf('top %.1f deg', " << s.top.angle_degrees() << "), " << line(s.global)
       << " dt 2 lc rgb 'black' title sprintf('global %.1f deg', " << s.global.angle_degrees() << ")\n";
  run_gnuplot(dir / "surface.gp", surf.str());

  std::ostringstream prof;
  prof << "set terminal pngcairo size 900,600 enhanced font 'Sans,11'\nset output 'profile.png'\nset datafile "
          "separator ','\n"
       << "set xlabel 'depth d/R (0 = surface)'\nset ylabel 'down-slope velocity, drum frame (m/s)'\nset y2label "
          "'dv/d(depth) (1/s)'\n"
       << "set ytics nomirror\nset y2tics\nset grid\nset key top right\n"
       << "set title 'velocity profile along the normal through the middle of the surface'\n"
       << "plot 'profile.csv' every ::1 using 1:2:3 with yerrorlines pt 7 lw 2 title 'velocity', "
       << "'profile_derivative.csv' every ::1 using 1:2 axes x1y2 with linespoints pt 6 title 'derivative'\n";
  run_gnuplot(dir / "profile.gp", prof.str());

  std::ostringstream theta;
  theta << "set terminal pngcairo size 900,500 enhanced font 'Sans,11'\nset output 'theta_mid.png'\nset datafile "
           "separator ','\n"
        << "set xlabel 't (s)'\nset ylabel 'angle (deg)'\nset grid\nset key top right\n"
        << "set title 'central and global surface angles, frame by frame'\n"
        << "plot 'angles.csv' every ::1 using 1:4 with linespoints pt 7 title '{/Symbol q}_{mid}', "
        << "'angles.csv' every ::1 using 1:2 with linespoints pt 6 title 'global'\n";
  run_gnuplot(dir / "theta_mid.gp", theta.str());
}

}  // namespace drumdem
