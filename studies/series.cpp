#include "studies/series.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "measure/dury.hpp"
#include "studies/gnuplot.hpp"

namespace drumdem {

namespace {

struct SeriesRun {
  std::filesystem::path dir;
  double rpm = 0, froude = 0, bond = 0, friction = 0, radius = 0;
  nlohmann::json m;
};

nlohmann::json read_json(const std::filesystem::path& file, const std::string& hint) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string() + hint);
  return nlohmann::json::parse(in);
}

double value(const nlohmann::json& m, const std::string& key) {
  return m.contains(key) && m[key].is_number() ? m[key].get<double>() : NAN;
}

// One figure: y against x, one block (and legend entry) per value of the group key.
void group_figure(const std::vector<SeriesRun>& runs, const std::filesystem::path& dir, const std::string& stem,
                  const std::string& x_key, const std::string& x_label,
                  const std::vector<std::pair<std::string, std::string>>& ys, const std::string& y_label,
                  const std::string& group_key, const std::string& group_label) {
  auto field = [](const SeriesRun& r, const std::string& key) {
    if (key == "froude") return r.froude;
    if (key == "bond") return r.bond;
    if (key == "friction") return r.friction;
    if (key == "rpm") return r.rpm;
    return value(r.m, key);
  };
  std::map<double, std::vector<const SeriesRun*>> groups;
  for (const auto& r : runs) groups[field(r, group_key)].push_back(&r);
  std::ofstream data(dir / (stem + ".dat"));
  data << "# " << x_key;
  for (const auto& y : ys) data << " " << y.first;
  data << "; one block per " << group_key << "\n";
  for (auto& [g, members] : groups) {
    std::sort(members.begin(), members.end(), [&](auto* a, auto* b) { return field(*a, x_key) < field(*b, x_key); });
    data << "# " << group_key << " = " << g << "\n";
    for (const auto* r : members) {
      data << field(*r, x_key);
      for (const auto& y : ys) data << " " << (std::isfinite(field(*r, y.first)) ? field(*r, y.first) : NAN);
      data << "\n";
    }
    data << "\n\n";
  }
  data.close();
  bool any = false;
  for (const auto& r : runs)
    for (const auto& y : ys) any = any || std::isfinite(field(r, y.first));
  std::ostringstream s;
  s << "set terminal pngcairo size 800,560 enhanced font 'Sans,11'\nset output '" << stem
    << ".png'\nset grid\nset key outside right\n"
    << "set xlabel '" << x_label << "'\nset ylabel '" << y_label << "'\nset datafile missing 'nan'\n";
  if (!any) {  // every value null (no plug flow in any run, say): say so instead of plotting nothing
    s << "set label 1 'no run has a value for this measure' at graph 0.5, 0.5 center\nset yrange [0:1]\nplot 0 notitle "
         "lc rgb 'white'\n";
    run_gnuplot(dir / (stem + ".gp"), s.str());
    return;
  }
  s << "plot ";
  int block = 0, style = 1;
  for (const auto& [g, members] : groups) {
    for (std::size_t k = 0; k < ys.size(); ++k, ++style)
      s << (block || k ? ", " : "") << "'" << stem << ".dat' index " << block << " using 1:" << k + 2
        << " with linespoints pt " << (style % 12 + 1) << " title '" << ys[k].second
        << (groups.size() > 1 ? ", " + group_label + " = " +
                                    [&group = g] {  // clang 14 cannot capture a structured binding
                                      std::ostringstream o;
                                      o << group;
                                      return o.str();
                                    }()
                              : std::string(""))
        << "'";
    ++block;
  }
  s << "\n";
  run_gnuplot(dir / (stem + ".gp"), s.str());
}

}  // namespace

void write_series(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out) {
  if (dirs.empty()) throw std::runtime_error("--series needs at least one analysed run directory");
  std::vector<SeriesRun> runs;
  for (const auto& dir : dirs) {
    SeriesRun r;
    r.dir = dir;
    const auto manifest = read_json(dir / "run.json", ": is it a drumdem run directory?");
    r.m = read_json(dir / "analysis" / "measurements.json",
                    ": analyse the run first (drumdem analyse " + dir.string() + ")");
    const auto& scene = manifest.at("scene");
    if (!scene.contains("drum"))
      throw std::runtime_error(dir.string() + ": a drum-less run has no place in a drum series");
    r.rpm = scene["drum"]["rpm"].get<double>();
    r.radius = scene["drum"]["radius"].get<double>();
    r.friction = scene["contact"]["friction"].get<double>();
    r.bond = scene.contains("cohesion") ? scene["cohesion"]["bond"].get<double>() : 0.0;
    r.froude = manifest["derived"].value("froude", 0.0);
    runs.push_back(r);
  }
  std::filesystem::create_directories(out);

  std::ostringstream csv;
  const std::vector<std::string> keys{"angle_global_deg",
                                      "angle_global_deg_uncertainty",
                                      "angle_bottom_deg",
                                      "angle_mid_deg",
                                      "angle_top_deg",
                                      "surface_velocity",
                                      "flowing_layer_depth_over_R",
                                      "plug_flow_depth_over_R",
                                      "isoperimetric_ratio",
                                      "fluct_spatiotemporal_over_d",
                                      "fluct_theta_mid_deg",
                                      "frames_used"};
  csv << "run,rpm,froude,bond,friction";
  for (const auto& k : keys) csv << "," << k;
  csv << "\n";
  for (const auto& r : runs) {
    csv << r.dir.string() << "," << r.rpm << "," << r.froude << "," << r.bond << "," << r.friction;
    for (const auto& k : keys) csv << "," << value(r.m, k);
    csv << "\n";
  }
  write_file_atomically(out / "series.csv", csv.str());

  const std::vector<std::pair<std::string, std::string>> angles{{"angle_global_deg", "global"},
                                                                {"angle_bottom_deg", "bottom"},
                                                                {"angle_mid_deg", "mid"},
                                                                {"angle_top_deg", "top"}};
  group_figure(runs, out, "angles_vs_froude", "froude", "Froude number Fr", angles, "dynamic angle (deg)", "bond",
               "Bo");
  group_figure(runs, out, "angles_vs_bond", "bond", "Bond number Bo", angles, "dynamic angle (deg)", "froude", "Fr");
  group_figure(runs, out, "angles_vs_friction", "friction", "friction coefficient {/Symbol m}", angles,
               "dynamic angle (deg)", "bond", "Bo");
  group_figure(runs, out, "plug_flow", "froude", "Froude number Fr", {{"plug_flow_depth_over_R", "plug-flow depth"}},
               "depth / R", "bond", "Bo");
  group_figure(runs, out, "isoperimetric", "froude", "Froude number Fr", {{"isoperimetric_ratio", "4{/Symbol p}A/L^2"}},
               "isoperimetric ratio", "bond", "Bo");
  group_figure(runs, out, "plug_flow_vs_bond", "bond", "Bond number Bo",
               {{"plug_flow_depth_over_R", "plug-flow depth"}}, "depth / R", "froude", "Fr");
  group_figure(runs, out, "isoperimetric_vs_bond", "bond", "Bond number Bo",
               {{"isoperimetric_ratio", "4{/Symbol p}A/L^2"}}, "isoperimetric ratio", "froude", "Fr");
  group_figure(
      runs, out, "fluctuations_vs_bond", "bond", "Bond number Bo",
      {{"fluct_spatiotemporal_over_d", "<{/Symbol s}>/d"}, {"fluct_theta_mid_deg", "{/Symbol s}_{/Symbol q}mid (deg)"}},
      "fluctuation", "froude", "Fr");
  group_figure(
      runs, out, "fluctuations", "froude", "Froude number Fr",
      {{"fluct_spatiotemporal_over_d", "<{/Symbol s}>/d"}, {"fluct_theta_mid_deg", "{/Symbol s}_{/Symbol q}mid (deg)"}},
      "fluctuation", "bond", "Bo");

  // Velocity profiles of every run on one plot.
  {
    std::ostringstream s;
    s << "set terminal pngcairo size 900,600 enhanced font 'Sans,11'\nset output 'profiles.png'\nset datafile "
         "separator ','\nset grid\n"
      << "set xlabel 'depth d/R (0 = surface)'\nset ylabel 'down-slope velocity, drum frame (m/s)'\nset key top "
         "right\nplot ";
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto csv_path = std::filesystem::absolute(runs[k].dir / "analysis" / "profile.csv");
      std::ostringstream title;
      title << runs[k].rpm << " rpm, Bo " << runs[k].bond << ", {/Symbol m} " << runs[k].friction;
      s << (k ? ", " : "") << "'" << csv_path.string() << "' every ::1 using 1:2 with linespoints pt " << (k % 12 + 1)
        << " title '" << title.str() << "'";
    }
    s << "\n";
    run_gnuplot(out / "profiles.gp", s.str());
  }

  nlohmann::ordered_json j;
  j["runs"] = nlohmann::ordered_json::array();
  for (const auto& r : runs) j["runs"].push_back(r.dir.string());
  std::vector<DuryPoint> points;
  for (const auto& r : runs)
    if (std::isfinite(value(r.m, "angle_global_deg")))
      points.push_back(
          {r.rpm * 2 * std::numbers::pi / 60, r.radius, r.bond, r.friction, value(r.m, "angle_global_deg")});
  if (points.size() >= 2) {
    const DuryFit fit = fit_dury(points);
    j["dury_fit"] = {
        {"c", fit.c},
        {"c_uncertainty", fit.c_uncertainty},
        {"residual_rms_deg", fit.residual_rms_deg},
        {"points", fit.points},
        {"model", "tan(theta_0) = (1 + f(Bo)) mu; y'^3 - y'^2 tan(theta_0) + y' - c omega R^2 = tan(theta_0)"}};
    std::map<double, std::vector<DuryPoint>> by_bond;
    for (const auto& p : points) by_bond[p.bond].push_back(p);
    std::ofstream data(out / "dury_fit.dat");
    data << "# omega_rad_s angle_deg; per Bo: a block of measured points, then a block of the model curve\n";
    double omega_max = 0;
    for (const auto& p : points) omega_max = std::max(omega_max, p.omega);
    for (const auto& [bond, pts] : by_bond) {
      for (const auto& p : pts) data << p.omega << " " << p.angle_deg << "\n";
      data << "\n\n";
      for (int k = 0; k <= 100; ++k) {
        DuryPoint q = pts.front();
        q.omega = 1.2 * omega_max * k / 100.0;
        data << q.omega << " " << dury_angle_deg(fit.c, q) << "\n";
      }
      data << "\n\n";
    }
    data.close();
    std::ostringstream s;
    s << "set terminal pngcairo size 800,560 enhanced font 'Sans,11'\nset output 'dury_fit.png'\nset grid\nset key top "
         "left\n"
      << "set xlabel 'drum angular velocity {/Symbol w} (rad/s)'\nset ylabel 'global dynamic angle (deg)'\n"
      << "set title sprintf('cohesive Dury model, c = %.4g +- %.2g s/m^2, residual %.2f deg', " << fit.c << ", "
      << fit.c_uncertainty << ", " << fit.residual_rms_deg << ")\nplot ";
    int block = 0;
    for (const auto& entry : by_bond) {
      s << (block ? ", " : "") << "'dury_fit.dat' index " << block
        << " with points pt 7 ps 1.5 title 'measured, Bo = " << entry.first << "', '' index " << block + 1
        << " with lines lw 2 title 'model, Bo = " << entry.first << "'";
      block += 2;
    }
    s << "\n";
    run_gnuplot(out / "dury_fit.gp", s.str());
  }
  write_file_atomically(out / "series.json", j.dump(2) + "\n");
  std::printf("drumdem analyse --series: %zu runs -> %s\n", runs.size(), (out / "series.csv").c_str());
}

}  // namespace drumdem
