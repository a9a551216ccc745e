#include "studies/study_report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>

#include "integrators/integrators.hpp"
#include "io/atomic_file.hpp"
#include "studies/gnuplot.hpp"
#include "studies/thesis_claims.hpp"

namespace drumdem {

namespace {

using json = nlohmann::ordered_json;

// An uncertainty study.json may hold as null (none known, studies/richardson.hpp): "n/a" in a
// table, and a figure draws no error bar or band for it.
std::string uncertainty_text(const json& u) {
  return u.is_null() ? std::string("n/a") : format_significant(u.get<double>(), 2);
}
double uncertainty_or_zero(const json& u) { return u.is_null() ? 0.0 : u.get<double>(); }

std::string settings_text(const Configuration& c) {
  std::string s;
  for (const auto& [key, label] : c.settings) s += (s.empty() ? "" : ", ") + key + " = " + label;
  return s;
}

// Figures use non-enhanced text, so names with underscores print as they are.
std::string gp_title(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '"' || c == '\'' ? '`' : c;
  return out;
}

// A log x range a little wider than the data, and plain tick labels.
std::string dt_axis(const std::vector<Configuration>& configs) {
  double low = 1e300, high = 0;
  for (const auto& c : configs)
    if (c.dt > 0) low = std::min(low, c.dt), high = std::max(high, c.dt);
  if (!(high > 0)) return "";
  std::set<double> dts;
  for (const auto& c : configs)
    if (c.dt > 0) dts.insert(c.dt);
  std::ostringstream s;
  s << "set logscale x\nset xrange [" << low / 1.4 << ":" << high * 1.4 << "]\nset format x '%g'\nset xtics (";
  for (auto it = dts.begin(); it != dts.end(); ++it) s << (it == dts.begin() ? "" : ", ") << *it;
  s << ")\n";
  return s.str();
}

// The two work-precision panels (error against wall time, against force evaluations; log-log,
// the tolerance drawn) for the plot commands given: STEM.gp drawing STEM.png.
void draw_work_precision(const Study& study, const std::string& stem, const std::string& against,
                         const std::string& error_label, const std::string& plot_wall, const std::string& plot_evals,
                         const std::filesystem::path& out) {
  const std::string& obs = study.work_precision_observable;
  double tol = 0;
  for (const auto& [k, t] : study.tolerances)
    if (k == obs) tol = t;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1400,560 noenhanced font ',11'\nset output '" << stem << ".png'\n"
     << "set multiplot layout 1,2 title \"" << gp_title(study.name) << ": error of " << gp_title(obs) << against
     << "\"\n"
     << "set logscale xy\nset grid\nset key bottom left\nset ylabel '" << error_label << " (" << gp_title(obs) << ")'\n"
     << "set arrow from graph 0, first " << tol << " to graph 1, first " << tol << " nohead dt 2 lc rgb 'gray40'\n"
     << "set label 'tolerance' at graph 0.02, first " << tol * 1.15 << " tc rgb 'gray40'\n"
     << "set xlabel 'wall time of the run (s)'\nplot " << plot_wall << "\n"
     << "set xlabel 'force evaluations'\nplot " << plot_evals << "\nunset multiplot\n";
  run_gnuplot(out / (stem + ".gp"), gp.str());
}

void work_precision_figure(const Study& study, const std::vector<Configuration>& configs, const Configuration& ref,
                           const std::filesystem::path& out) {
  const std::string& obs = study.work_precision_observable;
  const auto families = curves(configs, "integrator.dt");
  std::ofstream data(out / "work_precision.dat");
  data << "# " << obs << ": wall_seconds force_evaluations |error| error_uncertainty dt; one block per family\n";
  std::string plot_wall, plot_evals;
  int block = 0;
  for (const auto& [name, members] : families) {
    std::ostringstream rows;
    for (const auto* c : members) {
      if (c == &ref || !c->completed() || !c->error.count(obs) || !c->error.at(obs).value) continue;
      rows << c->wall_seconds << " " << c->force_evaluations << " " << std::abs(*c->error.at(obs).value) << " "
           << c->error.at(obs).uncertainty.value_or(0) << " " << c->dt << "\n";
    }
    // A family without a single point (all failed, or only the reference) gets no block: gnuplot
    // numbers the blocks that hold data, so an empty one would shift every index after it.
    if (rows.str().empty()) continue;
    data << "# " << name << "\n" << rows.str() << "\n\n";
    const std::string sep = plot_wall.empty() ? "" : ", ";
    plot_wall += sep + "'work_precision.dat' index " + std::to_string(block) +
                 " using 1:3:4 with yerrorlines lw 2 pt 7 title \"" + gp_title(name) + "\"";
    plot_evals += sep + "'work_precision.dat' index " + std::to_string(block) +
                  " using 2:3:4 with yerrorlines lw 2 pt 7 title \"" + gp_title(name) + "\"";
    ++block;
  }
  if (plot_wall.empty()) return;
  data.close();  // gnuplot reads it next
  draw_work_precision(study, "work_precision", " against the reference (" + gp_title(settings_text(ref)) + ")",
                      "|error|", plot_wall, plot_evals, out);
}

void sensitivity_figure(const Study& study, const std::vector<Configuration>& configs, const Configuration& ref,
                        const std::filesystem::path& out) {
  const std::string axis = axis_key(study);
  if (axis.empty()) return;
  const auto families = curves(configs, axis);
  std::vector<std::string> observables;
  for (const auto& [name, tol] : study.tolerances) observables.push_back(name);
  std::ofstream data(out / "sensitivity.dat");
  data << "# " << axis
       << ", then per observable: value (error for velocity_profile) and uncertainty; one block per curve\n# ";
  for (const auto& o : observables) data << o << " " << o << "_u ";
  data << "\n";
  std::vector<std::string> drawn;  // the families with a block in sensitivity.dat, in its order
  for (const auto& [name, members] : families) {
    std::ostringstream rows;
    for (const auto* c : members) {
      if (!c->completed()) continue;
      rows << axis_value(*c, axis);
      for (const auto& o : observables) {
        const Measured m =
            o == "velocity_profile" ? c->error.at(o) : (c->observables.count(o) ? c->observables.at(o) : Measured{});
        rows << " " << (m.value ? *m.value : NAN) << " " << m.uncertainty.value_or(0);
      }
      rows << "\n";
    }
    if (rows.str().empty()) continue;  // as in work_precision_figure: no empty block
    data << "# " << name << "\n" << rows.str() << "\n\n";
    drawn.push_back(name);
  }
  if (drawn.empty()) return;
  const int columns = static_cast<int>(std::min<std::size_t>(observables.size(), 3));
  const int rows = static_cast<int>((observables.size() + 2) / 3);
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 520 * columns << "," << 430 * rows
     << " noenhanced font ',10'\nset output 'sensitivity.png'\n"
     << "set multiplot layout " << rows << "," << columns << " title \"" << gp_title(study.name)
     << ": observables against " << gp_title(axis) << " (reference band: its value +- tolerance)\"\n"
     << "set grid\nset key below font ',8'\nset xlabel '" << gp_title(axis) << "'\n";
  if (axis == "integrator.dt") gp << dt_axis(configs);
  for (std::size_t k = 0; k < observables.size(); ++k) {
    const std::string& o = observables[k];
    double tol = study.tolerances[k].second;
    const double centre =
        o == "velocity_profile" ? 0.0 : (ref.observables.count(o) ? ref.observables.at(o).value.value_or(NAN) : NAN);
    gp << "set ylabel '" << gp_title(o == "velocity_profile" ? "RMS profile difference (m/s)" : o) << "'\n";
    gp << "unset object\n";
    if (std::isfinite(centre))
      gp << "set object 1 rect from graph 0, first " << centre - tol << " to graph 1, first " << centre + tol
         << " fc rgb '#dddddd' fs solid 0.5 noborder behind\n";
    gp << "plot ";
    for (std::size_t block = 0; block < drawn.size(); ++block)
      gp << (block ? ", " : "") << "'sensitivity.dat' index " << block << " using 1:" << 2 + 2 * k << ":" << 3 + 2 * k
         << " with yerrorlines lw 2 pt 7 title \"" << gp_title(drawn[block]) << "\"";
    gp << "\n";
  }
  gp << "unset multiplot\n";
  data.close();  // gnuplot reads it next
  run_gnuplot(out / "sensitivity.gp", gp.str());
}

void profiles_figure(const Study& study, const std::vector<Configuration>& configs, const Configuration& ref,
                     const std::filesystem::path& out) {
  std::ofstream data(out / "profiles.dat");
  data << "# depth/R velocity(m/s, rotating frame, down-slope) uncertainty; one block per configuration\n";
  std::ostringstream plot;
  int block = 0;
  for (const auto& c : configs) {
    if (!c.completed() || c.profile_velocity.empty()) continue;
    data << "# " << settings_text(c) << "\n";
    for (std::size_t k = 0; k < c.profile_velocity.size(); ++k)
      data << c.profile_depth[k] << " " << c.profile_velocity[k] << " " << c.profile_uncertainty[k] << "\n";
    data << "\n\n";
    plot << (block ? ", " : "") << "'profiles.dat' index " << block << " using 1:2 with linespoints "
         << (&c == &ref ? "lw 4 lc rgb 'black'" : "lw 1") << " pt 7 ps 0.5 title \"" << gp_title(settings_text(c))
         << (&c == &ref ? " (reference)" : "") << "\"";
    ++block;
  }
  if (!block) return;
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1000,700 noenhanced font ',10'\nset output 'profiles.png'\n"
     << "set title \"" << gp_title(study.name) << ": velocity profiles across the flowing layer\"\n"
     << "set xlabel 'depth below the surface / R'\nset ylabel 'down-slope velocity, rotating frame (m/s)'\n"
     << "set grid\nset key top right font ',8'\nplot " << plot.str() << "\n";
  data.close();  // gnuplot reads it next
  run_gnuplot(out / "profiles.gp", gp.str());
}

// Work-precision on the verification references: error against the analytic collision and the
// CVODE reference, against force evaluations per collision (N steps x evaluations per step).
void verification_work_precision_figure(const Verification& v, const std::filesystem::path& out) {
  std::string cvode_problem;
  for (const auto& l : v.ladders)
    if (l.problem.find("CVODE") != std::string::npos && cvode_problem.empty()) cvode_problem = l.problem;
  struct Panel {
    std::string problem, metric, title;
    double restitution, phase;
  };
  std::vector<Panel> panels = {
      {"collision", "restitution", "analytic two-grain collision, eps = 0.9: restitution error", 0.9, 1.0 / 3.0}};
  std::string cvode_metric;
  for (const auto& l : v.ladders)
    if (l.problem == cvode_problem) cvode_metric = l.metric;
  if (!cvode_problem.empty())
    panels.push_back({cvode_problem, cvode_metric, cvode_problem + ": " + cvode_metric + " error", -1, -1});
  std::ofstream data(out / "verification_work_precision.dat");
  std::ostringstream gp;
  gp << "set terminal pngcairo size " << 620 * panels.size()
     << ",520 noenhanced font ',10'\nset output 'verification_work_precision.png'\n"
     << "set multiplot layout 1," << panels.size()
     << " title 'Work-precision on references (from the verification catalogue)'\n"
     << "set logscale xy\nset grid\nset key bottom left font ',8'\nset xlabel 'force evaluations per collision time'\n"
     << "set ylabel '|error|'\nset format y '%g'\n";
  int block = 0;
  for (const auto& panel : panels) {
    std::ostringstream plot;
    int drawn = 0;
    for (const auto& l : v.ladders) {
      if (l.problem != panel.problem || l.metric != panel.metric) continue;
      if (panel.restitution > 0 &&
          (std::abs(l.restitution - panel.restitution) > 1e-9 || std::abs(l.onset_phase - panel.phase) > 1e-9))
        continue;
      const int evals = std::visit([](const auto& s) { return std::decay_t<decltype(s)>::force_evaluations_per_step; },
                                   make_integrator(l.scheme));
      data << "# " << panel.problem << " " << l.scheme << "\n";
      for (std::size_t k = 0; k < l.error.size(); ++k)
        if (l.error[k] > 0) data << l.steps_per_collision[k] * evals << " " << l.error[k] << "\n";
      data << "\n\n";
      plot << (drawn++ ? ", " : "") << "'verification_work_precision.dat' index " << block++
           << " using 1:2 with linespoints lw 2 pt 7 title '" << l.scheme << "'";
    }
    gp << "set title \"" << gp_title(panel.title) << "\"\n";
    if (drawn) gp << "plot " << plot.str() << "\n";
  }
  gp << "unset multiplot\n";
  data.close();  // gnuplot reads it next
  run_gnuplot(out / "verification_work_precision.gp", gp.str());
}

json measured_json(const Measured& m) {
  return {{"value", m.value ? json(*m.value) : json(nullptr)},
          {"uncertainty", m.uncertainty ? json(*m.uncertainty) : json(nullptr)}};
}

void write_points_csv(const Study& study, const std::vector<nlohmann::json>& points, const std::filesystem::path& out) {
  std::ostringstream csv;
  csv << "index,id";
  for (const auto& [key, values] : study.sweep) csv << "," << key;
  csv << ",seed,status";
  for (const auto& name : study_observables())
    if (name != "velocity_profile") csv << "," << name << "," << name << "_uncertainty";
  csv << ",wall_seconds,grain_steps_per_second,force_evaluations,steps,simulated_time\n";
  for (const auto& p : study.points) {
    const auto& r = points[static_cast<std::size_t>(p.index)];
    csv << p.index << "," << p.id;
    for (const auto& [key, value] : p.settings) csv << "," << value.label;
    csv << "," << p.seed << "," << r.value("status", "missing");
    for (const auto& name : study_observables()) {
      if (name == "velocity_profile") continue;
      const auto v = r.contains("observables") ? json_optional_number(r["observables"], name) : std::nullopt;
      const auto u = r.contains("uncertainties") ? json_optional_number(r["uncertainties"], name) : std::nullopt;
      csv << "," << (v ? format_significant(*v, 17) : "") << "," << (u ? format_significant(*u, 17) : "");
    }
    csv << "," << format_significant(json_number(r, "wall_seconds"), 6) << ","
        << format_significant(json_number(r, "grain_steps_per_second"), 6) << ","
        << format_significant(json_number(r, "force_evaluations"), 17) << ","
        << format_significant(json_number(r, "steps"), 17) << ","
        << format_significant(json_number(r, "simulated_time"), 17) << "\n";
  }
  write_file_atomically(out / "points.csv", csv.str());
}

void write_study_json(const Study& study, const std::vector<nlohmann::json>& points, const StudyAnalysis& analysis,
                      const StudyReportSettings& settings, const std::filesystem::path& out) {
  const Configuration* ref = analysis.reference();
  json j;
  j["study"] = {{"name", study.name},
                {"file", study.file.string()},
                {"description", study.description},
                {"expected_run_time", study.expected_run_time},
                {"scene", study.scene.string()},
                {"set", study.base_overrides()},
                {"seeds", study.seeds},
                {"ranks", settings.ranks > 0 ? json(settings.ranks) : json()},  // null: not one setting
                {"jobs", settings.jobs > 0 ? json(settings.jobs) : json()},
                {"threads", settings.threads > 0 ? json(settings.threads) : json()},
                {"points_pending", settings.pending}};  // > 0: a partial report (--report-only reads the points)
  for (const auto& [key, values] : study.sweep) {
    json list = json::array();
    for (const auto& v : values) list.push_back(v.label);
    j["study"]["sweep"][key] = list;
  }
  for (const auto& [name, tol] : study.tolerances) j["study"]["tolerance"][name] = tol;
  j["reference"] = ref ? json{{"configuration", ref->index}, {"settings", settings_text(*ref)}} : json(nullptr);
  json cs = json::array();
  for (const auto& c : analysis.configurations) {
    json e = {{"index", c.index}, {"settings", settings_text(c)}, {"status", std::string(to_string(c.status))}};
    if (!c.diagnostic.empty()) e["diagnostic"] = c.diagnostic;
    e["dt"] = c.dt;
    e["wall_seconds"] = c.wall_seconds;
    e["force_evaluations"] = c.force_evaluations;
    e["grain_steps_per_second"] = c.grain_steps_per_second;
    for (const auto& [name, m] : c.observables) e["observables"][name] = measured_json(m);
    for (const auto& [name, m] : c.error) {
      e["error"][name] = measured_json(m);
      e["error"][name]["within_tolerance"] = c.within.at(name);
      e["error"][name]["resolved"] = c.resolved.at(name);
      e["error"][name]["conclusive"] = c.conclusive.at(name);
    }
    cs.push_back(e);
  }
  j["configurations"] = cs;
  j["dt_selection"] = analysis.selection;
  j["convergence"] = analysis.convergence;
  j["points"] = points;
  write_file_atomically(out / "study.json", j.dump(1) + "\n");
}

// Per observable with a fitted ladder, convergence_OBSERVABLE.png: for each dt family, the
// measured values against dt with the fitted f0 + C dt^p and the limit's 2-sigma band (left), and
// |f - f0| against dt on log-log axes with the fitted slope and slopes 1 and 2 for reference
// (right).
void convergence_figures(const StudyAnalysis& analysis, const std::filesystem::path& out) {
  std::map<std::string, std::vector<const json*>> by_observable;
  for (const auto& c : analysis.convergence)
    if (c.contains("order")) by_observable[c["observable"].get<std::string>()].push_back(&c);
  for (const auto& [observable, entries] : by_observable) {
    const std::string stem = "convergence_" + observable;
    std::ofstream data(out / (stem + ".dat"));
    data << "# dt value its_uncertainty |value - limit| uncertainty_with_the_limit's; one block per family\n";
    std::ostringstream gp;
    gp << "set terminal pngcairo size 1200," << 420 * entries.size() << " noenhanced font ',10'\nset output '" << stem
       << ".png'\nset multiplot layout " << entries.size() << ",2 title \"" << gp_title(observable)
       << ": convergence as " << gp_title(entries.front()->at("refined").get<std::string>())
       << " -> 0 (fit f0 + C h^p; band: the limit +- 2 sigma)\"\nset grid\nset key top left\n";
    const std::string axis = gp_title(entries.front()->at("refined").get<std::string>()) +
                             (entries.front()->at("refined") == "integrator.dt" ? " (s)" : " (m)");
    for (std::size_t b = 0; b < entries.size(); ++b) {
      const json& c = *entries[b];
      data << "# " << c["family"].get<std::string>() << "\n";
      for (const auto& level : c["levels_against_limit"])
        data << level["dt"].get<double>() << " " << level["value"].get<double>() << " "
             << uncertainty_or_zero(level["value_uncertainty"]) << " "
             << std::abs(level["error_against_limit"].get<double>()) << " " << uncertainty_or_zero(level["uncertainty"])
             << "\n";
      data << "\n\n";
      const double f0 = c["limit"].get<double>(), u0 = uncertainty_or_zero(c["limit_uncertainty"]),
                   p = c["order"].get<double>();
      const auto& finest = c["levels_against_limit"][0];
      const double C = (finest["value"].get<double>() - f0) / std::pow(finest["dt"].get<double>(), p);
      const std::string family = gp_title(c["family"].get<std::string>());
      const double coarsest = c["levels_against_limit"].back()["dt"].get<double>();
      gp << "f" << b << "(x) = " << f0 << " + " << C << " * x**" << p << "\n"
         << "unset logscale\nset logscale x\nset xrange [" << finest["dt"].get<double>() / 4 << ":" << coarsest * 1.5
         << "]\nset format x '%g'\nset xlabel '" << axis << "'\nset ylabel '" << gp_title(observable)
         << "'\nset object 1 rect from graph 0, first " << f0 - 2 * u0 << " to graph 1, first " << f0 + 2 * u0
         << " fc rgb '#dddddd' fs solid 0.5 noborder behind\n"
         << "plot '" << stem << ".dat' index " << b << " using 1:2:3 with yerrorbars pt 7 title \"" << family << "\", f"
         << b << "(x) lw 2 title sprintf('fit: p = %.2f', " << p << "), " << f0
         << " dt 2 lc rgb 'black' title 'limit'\nunset object 1\n"
         << "set logscale xy\nset ylabel '|value - limit|'\n"
         << "plot '" << stem << ".dat' index " << b << " using 1:4:5 with yerrorbars pt 7 title \"" << family
         << "\", abs(" << C << ") * x**" << p << " lw 2 title sprintf('fitted slope %.2f', " << p << "), abs(" << C
         << ") * " << finest["dt"].get<double>() << "**" << p << " * (x / " << finest["dt"].get<double>()
         << ") dt 3 lc rgb 'gray50' title 'slope 1', abs(" << C << ") * " << finest["dt"].get<double>() << "**" << p
         << " * (x / " << finest["dt"].get<double>() << ")**2 dt 4 lc rgb 'gray30' title 'slope 2'\n";
    }
    gp << "unset multiplot\n";
    data.close();  // gnuplot reads it next
    run_gnuplot(out / (stem + ".gp"), gp.str());
  }
}

// work_precision_limit.png: as work_precision.png, with each run's error measured against its
// family's extrapolated limit instead of against the reference run.
void work_precision_limit_figure(const Study& study, const StudyAnalysis& analysis, const std::filesystem::path& out) {
  const std::string& obs = study.work_precision_observable;
  std::ofstream data(out / "work_precision_limit.dat");
  data << "# " << obs
       << ": wall_seconds force_evaluations |error against the limit| uncertainty dt; one block per family\n";
  std::string plot_wall, plot_evals;
  int block = 0;
  for (const auto& c : analysis.convergence) {
    if (c["observable"] != obs || !c.contains("levels_against_limit")) continue;
    data << "# " << c["family"].get<std::string>() << "\n";
    for (const auto& l : c["levels_against_limit"])
      data << l["wall_seconds"].get<double>() << " " << l["force_evaluations"].get<double>() << " "
           << std::abs(l["error_against_limit"].get<double>()) << " " << uncertainty_or_zero(l["uncertainty"]) << " "
           << l["dt"].get<double>() << "\n";
    data << "\n\n";
    const std::string sep = plot_wall.empty() ? "" : ", ";
    const std::string title = gp_title(c["family"].get<std::string>());
    plot_wall += sep + "'work_precision_limit.dat' index " + std::to_string(block) +
                 " using 1:3:4 with yerrorlines lw 2 pt 7 title \"" + title + "\"";
    plot_evals += sep + "'work_precision_limit.dat' index " + std::to_string(block) +
                  " using 2:3:4 with yerrorlines lw 2 pt 7 title \"" + title + "\"";
    ++block;
  }
  if (plot_wall.empty()) return;
  data.close();  // gnuplot reads it next
  draw_work_precision(study, "work_precision_limit", " against its extrapolated dt -> 0 limit",
                      "|error against the limit|", plot_wall, plot_evals, out);
}

void write_figures(const Study& study, const StudyAnalysis& analysis, const Verification* verification,
                   const std::filesystem::path& out) {
  convergence_figures(analysis, out);
  if (study.sweeps("integrator.dt") && !study.work_precision_observable.empty())
    work_precision_limit_figure(study, analysis, out);
  if (const Configuration* ref = analysis.reference()) {
    if (study.sweeps("integrator.dt")) work_precision_figure(study, analysis.configurations, *ref, out);
    sensitivity_figure(study, analysis.configurations, *ref, out);
    profiles_figure(study, analysis.configurations, *ref, out);
  }
  if (verification) verification_work_precision_figure(*verification, out);
}

// The selection measured against the dt -> 0 limit, for --select-dt and the report.
void against_limit_summary(std::ostream& s, const json& f) {
  if (!f.contains("against_limit") || f["against_limit"].is_null()) {
    s << "    against the dt -> 0 limit: no observable's ladder could be extrapolated (see report.md)\n";
    return;
  }
  const json& a = f["against_limit"];
  s << "    against the dt -> 0 limit (" << a["fitted"].get<std::string>() << "): ";
  if (a["recommended_dt"].is_null())
    s << "no dt within tolerance";
  else
    s << "largest dt within tolerance " << format_significant(a["recommended_dt"].get<double>()) << " s";
  if (a.contains("limited_by")) s << "; next coarser: " << a["limited_by"].get<std::string>();
  if (a["certified"].get<bool>())
    s << "; certified (the finest dt's GCI is within every tolerance)";
  else if (a["dt_to_certify"].is_null())
    s << "; NOT certified (" << a["not_certified_by"].get<std::string>() << "), and no dt that would certify it "
      << "can be predicted: " << a["dt_to_certify_why"].get<std::string>();
  else
    s << "; NOT certified (" << a["not_certified_by"].get<std::string>() << "): a finest dt of "
      << format_significant(a["dt_to_certify"].get<double>(), 3) << " s would certify it, a "
      << short_number(thesis_duration) << "-s run there costing about "
      << format_significant(a["wall_seconds_for_50_s_at_dt_to_certify"].get<double>() / 60.0, 3) << " min";
  s << "\n";
}

void timestep_section(std::ostream& md, const Study& study, const StudyAnalysis& analysis,
                      const StudyReportSettings& settings) {
  md << "## Recommended timestep\n\n"
     << "Largest dt whose every observable stays within its tolerance of the reference ("
     << settings_text(*analysis.reference()) << "), at that dt and at every finer one, and what a thesis-length run ("
     << short_number(thesis_duration) << " s simulated) then costs here:\n\n"
     << "| family | recommended dt (s) | " << short_number(thesis_duration) << "-s run at it | "
     << short_number(thesis_duration) << "-s run at dt = " << short_number(thesis_dt)
     << " s | saving | next coarser dt |\n|---|---|---|---|---|---|\n";
  for (const auto& f : analysis.selection) {
    md << "| " << f["family"].get<std::string>() << " | ";
    if (f["recommended_dt"].is_null()) {
      md << "none | | | | " << f["why"].get<std::string>() << " |\n";
      continue;
    }
    md << format_significant(f["recommended_dt"].get<double>()) << " | "
       << format_significant(f["wall_seconds_for_50_s"].get<double>() / 60.0, 3) << " min | "
       << format_significant(f["wall_seconds_for_50_s_at_thesis_dt"].get<double>() / 60.0, 3) << " min ("
       << f["thesis_cost_how"].get<std::string>() << ") | " << format_significant(f["saving_factor"].get<double>(), 3)
       << "x | " << (f.contains("limited_by") ? f["limited_by"].get<std::string>() : "all tried dts pass") << " |\n";
  }
  md << "\nThe same selection measured against each observable's dt -> 0 limit (extrapolated from this "
        "family's own dts, next section) rather than against the finest run:\n\n";
  for (const auto& f : analysis.selection) {
    std::ostringstream line;
    against_limit_summary(line, f);
    md << "- *" << f["family"].get<std::string>()
       << "*: " << line.str().substr(line.str().find("against the dt -> 0 limit"));
  }
  for (const auto& f : analysis.selection)
    if (f.contains("noise_limited"))
      md << "\n*" << f["family"].get<std::string>() << "*: the comparison of " << f["noise_limited"].get<std::string>()
         << " is noise-limited (twice its uncertainty exceeds the tolerance): the selection says only that no error "
            "beyond the tolerance was shown; longer runs or more seeds would sharpen it.";
  md << "\nTolerances: ";
  for (const auto& [name, tol] : study.tolerances) md << "`" << name << "` " << format_significant(tol) << "; ";
  if (settings.ranks > 0)
    md << "wall times on " << settings.ranks << " rank(s) x " << settings.jobs << " concurrent run(s) per rank"
       << (settings.threads > 0 ? ", each given " + std::to_string(settings.threads) + " thread(s)" : "");
  else  // points that ran in ways that differ, or do not say (before run_setup, or a reused run)
    md << "wall times of runs made with differing or unrecorded ranks, concurrent runs and threads (each point.json's "
          "`run_setup` says how its run was made)";
  md << " (concurrent runs share the memory bus: single-run timings are a little lower).\n\n";
}

void verification_section(std::ostream& md, const Study& study, const Verification& verification) {
  int total = 0, failed = 0;
  std::map<std::string, std::pair<int, int>> groups;
  for (const auto& l : verification.ladders) {
    ++total, failed += !l.pass;
    auto& g = groups["convergence ladders"];
    ++g.first, g.second += l.pass;
  }
  for (const auto& c : verification.checks) {
    ++total, failed += !c.pass;
    auto& g = groups[c.group];
    ++g.first, g.second += c.pass;
  }
  md << "## Verification summary (" << study.verification << " catalogue)\n\n"
     << total - failed << " of " << total << " checks passed";
  if (failed) md << " (**" << failed << " failed**)";
  md << "; the full report with every figure comes from `drumdem verify --out DIR`.\n\n| group | passed "
        "|\n|---|---|\n";
  for (const auto& [name, g] : groups) md << "| " << name << " | " << g.second << " / " << g.first << " |\n";
  md << "\n![work-precision on the references](verification_work_precision.png)\n\n"
     << "Error against the analytic two-grain collision and against a CVODE reference (rtol 1e-12) on a small "
        "scene, per force evaluation: the cost of accuracy where the exact answer is known.\n\n";
}

void work_precision_section(std::ostream& md, const Study& study, const StudyAnalysis& analysis) {
  const std::string& obs = study.work_precision_observable;
  double tol = 0;
  for (const auto& [k, t] : study.tolerances)
    if (k == obs) tol = t;
  md << "## Work-precision on the drum\n\n![work-precision](work_precision.png)\n\n"
     << "Error of `" << obs << "` against the reference, with its uncertainty (block averaging";
  if (study.seeds.size() > 1) md << " and " << study.seeds.size() << " seeds";
  md << "), against wall time and against force evaluations. The drum is chaotic: statistics are compared, never "
        "trajectories; an error below its error bar is noise, not accuracy.\n\n";
  if (const Configuration* cheapest = cheapest_within_tolerance(analysis.configurations, obs))
    md << "Cheapest run with |error of `" << obs << "`| <= " << format_significant(tol) << ": **"
       << settings_text(*cheapest) << "**, " << format_significant(cheapest->wall_seconds, 3) << " s wall for "
       << format_significant(cheapest->simulated_time, 3) << " s simulated ("
       << format_significant(cheapest->force_evaluations, 3) << " force evaluations).\n\n";
  md << "| family | cheapest within tolerance | wall (s) | force evaluations |\n|---|---|---|---|\n";
  for (const auto& [family, c] : cheapest_within_tolerance_per_family(analysis.configurations, obs))
    if (c)
      md << "| " << family << " | dt = " << format_significant(c->dt) << " s | "
         << format_significant(c->wall_seconds, 3) << " | " << format_significant(c->force_evaluations, 3) << " |\n";
  md << "\n";
}

void sensitivity_section(std::ostream& md, const Study& study, const StudyAnalysis& analysis) {
  const Configuration* ref = analysis.reference();
  md << "## Sensitivity\n\n![sensitivity](sensitivity.png)\n\n"
     << "Each observable against " << axis_key(study) << "; grey band: reference +- tolerance. In the table, "
     << "an error is **bold** when it is resolved (beyond twice its uncertainty, the observable still changes), "
     << "marked with a cross when it is shown to exceed the tolerance (|error| > tolerance + 2 u), and with ? when "
        "the "
     << "comparison is noise-limited (2 u > tolerance).\n\n| configuration | status | wall (s) |";
  for (const auto& [name, tol] : study.tolerances) md << " " << name << " | error |";
  md << "\n|---|---|---|";
  for (std::size_t k = 0; k < study.tolerances.size(); ++k) md << "---|---|";
  md << "\n";
  for (const auto& c : analysis.configurations) {
    md << "| " << settings_text(c) << (&c == ref ? " (reference)" : "") << " | " << to_string(c.status) << " | "
       << format_significant(c.wall_seconds, 3) << " |";
    for (const auto& [name, tol] : study.tolerances) {
      if (!c.completed()) {
        md << " | |";
        continue;
      }
      if (name == "velocity_profile")
        md << " (profile) |";
      else if (c.observables.count(name))
        md << " " << format_significant(c.observables.at(name).value) << " +- "
           << format_significant(c.observables.at(name).uncertainty, 2) << " |";
      else
        md << " n/a |";
      const Measured& e = c.error.at(name);
      const std::string v = format_significant(e.value, 3) + " +- " + format_significant(e.uncertainty, 2);
      md << " " << (c.resolved.at(name) ? "**" + v + "**" : v) << (c.within.at(name) ? "" : " x")
         << (c.conclusive.at(name) ? "" : " ?") << " |";
    }
    md << "\n";
  }
  md << "\n";
  for (const auto& c : analysis.configurations)
    if (!c.completed()) md << "- " << settings_text(c) << ": " << to_string(c.status) << ": " << c.diagnostic << "\n";
}

void stops_changing_section(std::ostream& md, const Study& study, const StudyAnalysis& analysis) {
  md << "\n### Where each observable stops changing\n\nThe coarsest dt up to which (from the finest) "
        "the error against the reference stays within twice its uncertainty:\n\n| family |";
  for (const auto& [name, tol] : study.tolerances) md << " " << name << " |";
  md << "\n|---|";
  for (std::size_t k = 0; k < study.tolerances.size(); ++k) md << "---|";
  md << "\n";
  for (const auto& [family, row] : where_observables_stop_changing(study, analysis)) {
    md << "| " << family << " |";
    for (const auto& s : row) {
      switch (s.kind) {
        case StopsChanging::Kind::no_uncertainty:
          md << " no uncertainty |";
          break;
        case StopsChanging::Kind::still_changing:
          md << " still changing at dt = " << format_significant(s.dt) << " s |";
          break;
        case StopsChanging::Kind::up_to_dt:
          md << " dt <= " << format_significant(s.dt) << " s |";
          break;
      }
    }
    md << "\n";
  }
}

void reference_run_section(std::ostream& md, const Study& study, const Configuration& ref) {
  const std::string ref_id = study
                                 .points[static_cast<std::size_t>(
                                     std::find_if(study.points.begin(), study.points.end(),
                                                  [&](const StudyPoint& p) { return p.configuration == ref.index; }) -
                                     study.points.begin())]
                                 .id;
  md << "\n## Reference run\n\n![snapshot](points/" << ref_id << "/run/snapshot.png)\n\n"
     << "![velocity profiles](profiles.png)\n\nAll runs, analyses and figures: `points/<id>/run/` "
        "(run.json, frames, analysis/measurements.json); one row per run in points.csv.\n";
}

// What the report opens with: for the dynamic angle and theta_mid, where each family's dt -> 0
// limit lies, how fast the runs approach it, and how far the thesis's dt and the recommended
// one are from it.
void glance_section(std::ostream& md, const StudyAnalysis& analysis) {
  if (analysis.convergence.empty() || analysis.convergence.front()["refined"] != "integrator.dt") return;
  auto gci_at = [](const json& entry, double dt) -> std::string {
    for (const auto& level : entry["levels_against_limit"])
      if (std::abs(level["dt"].get<double>() - dt) <= 1e-9 * dt)
        return level["gci"].is_null() ? "n/a (coarsest dt)" : format_significant(level["gci"].get<double>(), 2);
    return "n/a (not run)";
  };
  std::ostringstream rows;
  for (const auto& c : analysis.convergence) {
    const std::string observable = c["observable"].get<std::string>();
    if (observable != "angle_global_deg" && observable != "angle_mid_deg") continue;
    if (!c.contains("order")) {
      rows << "| " << c["family"].get<std::string>() << " | " << observable << " | " << c["verdict"].get<std::string>()
           << " | | | | |\n";
      continue;
    }
    std::optional<double> recommended;
    for (const auto& f : analysis.selection)
      if (f["family"] == c["family"] && f.contains("against_limit") && !f["against_limit"].is_null() &&
          !f["against_limit"]["recommended_dt"].is_null())
        recommended = f["against_limit"]["recommended_dt"].get<double>();
    rows << "| " << c["family"].get<std::string>() << " | " << observable << " | "
         << format_significant(c["limit"].get<double>()) << " +- " << uncertainty_text(c["limit_uncertainty"]) << " | "
         << format_significant(c["order"].get<double>(), 3) << " +- " << uncertainty_text(c["order_uncertainty"])
         << " | " << gci_at(c, thesis_dt) << " | "
         << (recommended ? short_number(*recommended) + " s: " + gci_at(c, *recommended) : std::string("none")) << " | "
         << (c["certified"].get<bool>() ? "yes" : "no") << " |\n";
  }
  if (rows.str().empty()) return;
  md << "## At a glance: the dynamic angle and theta_mid against their dt -> 0 limit\n\n"
     << "| family | observable | limit (deg) | observed order | GCI at dt = " << short_number(thesis_dt)
     << " s (deg) | recommended dt (against the limit): its GCI (deg) | finest dt certified |\n"
     << "|---|---|---|---|---|---|---|\n"
     << rows.str() << "\nMethod and every observable: section *Discretisation error* below.\n\n";
}

// The dt -> 0 limit of each observable, estimated from the study's own ladder: what the error
// against the finest run leaves out.
void convergence_section(std::ostream& md, const Study& study, const StudyAnalysis& analysis) {
  if (analysis.convergence.empty()) return;
  const std::string key = analysis.convergence.front()["refined"].get<std::string>();
  const std::string h = key.substr(key.find('.') + 1);
  md << "## Discretisation error: the " << h << " -> 0 limit (Richardson extrapolation)\n\n"
     << "Per family and observable, a weighted fit of f(h) = f0 + C h^p (h = " << key
     << ") to every completed level gives the observed order p and the extrapolated limit f0 with their standard "
        "uncertainties; the GCI (grid convergence index, Roache; Celik et al. 2008) of the finest level is "
        "Fs |f1 - f2| / (r^p - 1), Fs = 1.25 in the asymptotic range, 3 otherwise. *certified*: the finest "
        "level's GCI is within the tolerance. *"
     << h
     << " for tolerance*: where the fitted |C| h^p equals the tolerance (n/a where p is known to no better than a "
        "quarter of itself, or has no error bar).\n\n"
     << "| family | observable | verdict | p | limit f0 | GCI of finest " << h << " | asymptotic | certified | " << h
     << " for tolerance |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : analysis.convergence) {
    md << "| " << c["family"].get<std::string>() << " | " << c["observable"].get<std::string>() << " | "
       << c["verdict"].get<std::string>();
    if (c.contains("order"))
      md << " | " << format_significant(c["order"].get<double>(), 3) << " +- "
         << uncertainty_text(c["order_uncertainty"]) << " | " << format_significant(c["limit"].get<double>()) << " +- "
         << uncertainty_text(c["limit_uncertainty"]) << " | " << format_significant(c["gci_finest"].get<double>(), 3)
         << " | " << (c["asymptotic"].get<bool>() ? "yes" : "no") << " | "
         << (c["certified"].get<bool>() ? "yes" : "**no**") << " | "
         << (c["dt_for_tolerance"].is_null() ? std::string("n/a") : short_number(c["dt_for_tolerance"].get<double>()))
         << " |\n";
    else
      md << " | | | | | | |\n";
  }
  std::set<std::string> drawn;
  for (const auto& c : analysis.convergence)
    if (c.contains("order")) drawn.insert(c["observable"].get<std::string>());
  for (const auto& observable : drawn) md << "\n![" << observable << "](convergence_" << observable << ".png)\n";
  if (key == "integrator.dt" && drawn.count(study.work_precision_observable))
    md << "\n![work-precision against the limit](work_precision_limit.png)\n";
  md << "\nWhere the verdict is not *converging*, the reason:\n\n";
  for (const auto& c : analysis.convergence)
    if (!c.contains("order"))
      md << "- " << c["family"].get<std::string>() << ", " << c["observable"].get<std::string>() << ": "
         << c["explanation"].get<std::string>() << "\n";
  md << "\n";
}

void write_report_md(const Study& study, const StudyAnalysis& analysis, const Verification* verification,
                     const StudyReportSettings& settings, const std::filesystem::path& out) {
  const Configuration* ref = analysis.reference();
  std::ostringstream md;
  md << "# Study: " << study.name << "\n\n";
  if (!study.description.empty()) md << study.description << "\n\n";
  if (settings.pending > 0)
    md << "**A partial report**: " << settings.pending << " of " << study.points.size()
       << " points have not finished (not run yet, or interrupted: `--report-only` on an unfinished study); they "
          "are listed as pending, and every number below is from the points finished so far: the reference, the "
          "errors, the extrapolated limits and the dt selection may all change once the rest has run. Running the "
          "study again runs the rest.\n\n";
  glance_section(md, analysis);
  if (!ref)
    md << "**No reference**: no configuration matching [reference] completed; errors cannot be computed.\n\n";
  else if (!analysis.selection.empty())
    timestep_section(md, study, analysis, settings);
  convergence_section(md, study, analysis);
  if (verification) verification_section(md, study, *verification);
  if (ref && study.sweeps("integrator.dt")) work_precision_section(md, study, analysis);
  if (ref) {
    sensitivity_section(md, study, analysis);
    if (study.sweeps("integrator.dt")) stops_changing_section(md, study, analysis);
    reference_run_section(md, study, *ref);
  }
  write_file_atomically(out / "report.md", md.str());
}

}  // namespace

std::string selection_summary(const json& selection) {
  std::ostringstream s;
  for (const auto& f : selection) {
    s << "  " << f["family"].get<std::string>() << ": ";
    if (f["recommended_dt"].is_null()) {
      s << f["why"].get<std::string>() << "\n";
      against_limit_summary(s, f);
      continue;
    }
    s << "largest dt within tolerance " << format_significant(f["recommended_dt"].get<double>()) << " s; a "
      << short_number(thesis_duration) << "-s run " << format_significant(f["wall_seconds_for_50_s"].get<double>(), 3)
      << " s wall vs " << format_significant(f["wall_seconds_for_50_s_at_thesis_dt"].get<double>(), 3)
      << " s at dt = " << short_number(thesis_dt) << " s (" << format_significant(f["saving_factor"].get<double>(), 3)
      << "x cheaper)";
    if (f.contains("limited_by")) s << "; next coarser: " << f["limited_by"].get<std::string>();
    if (f.contains("noise_limited")) s << "; noise-limited: " << f["noise_limited"].get<std::string>();
    s << "\n";
    against_limit_summary(s, f);
  }
  return s.str();
}

json write_study_report(const Study& study, const std::vector<nlohmann::json>& points, const Verification* verification,
                        const std::filesystem::path& out, const StudyReportSettings& settings,
                        const std::vector<nlohmann::json>* stand_in_points) {
  const StudyAnalysis analysis = analyse_study(study, points);
  write_points_csv(study, points, out);
  write_study_json(study, points, analysis, settings, out);
  write_figures(study, analysis, verification, out);
  write_report_md(study, analysis, verification, settings, out);
  if (study.claims == "thesis-section4") {
    std::optional<StudyAnalysis> stand_in_analysis;
    StandIns stand_ins;
    if (study.stand_ins && stand_in_points) {
      stand_in_analysis = analyse_study(*study.stand_ins, *stand_in_points);
      stand_ins = {study.stand_ins.get(), &*stand_in_analysis};
    }
    write_thesis_claims(study, analysis, out / "thesis-section4", stand_ins);
  }
  return analysis.selection;
}

}  // namespace drumdem
