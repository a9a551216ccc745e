#include "studies/verification_report.hpp"

#include <sys/utsname.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <set>
#include <sstream>

#include "drumdem/version.hpp"
#include "integrators/integrators.hpp"
#include "io/atomic_file.hpp"
#include "studies/gnuplot.hpp"

namespace drumdem {

namespace {

std::string fmt(double v, const char* format = "%.3g") {
  if (!std::isfinite(v)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string phase_text(double phase) { return phase < 0 ? "-" : fmt(phase, "%.2f"); }

// Error of a ladder at the level closest to N steps per collision.
double error_near(const Ladder& l, double steps) {
  std::size_t best = 0;
  for (std::size_t k = 0; k < l.steps_per_collision.size(); ++k)
    if (std::abs(std::log(l.steps_per_collision[k] / steps)) < std::abs(std::log(l.steps_per_collision[best] / steps)))
      best = k;
  return l.error[best];
}

const Ladder* find(const Verification& v, const std::string& problem, const std::string& metric,
                   const std::string& scheme, double eps, double phase) {
  for (const auto& l : v.ladders)
    if (l.problem == problem && l.metric == metric && l.scheme == scheme && std::abs(l.restitution - eps) < 1e-12 &&
        std::abs(l.onset_phase - phase) < 1e-12)
      return &l;
  return nullptr;
}

std::string machine() {
  struct utsname u;
  if (uname(&u) != 0) return "unknown";
  return std::string(u.sysname) + " " + u.release + " " + u.machine;
}

// One figure: error against steps per collision, log-log, every scheme, with slopes 1 and 2.
void convergence_figure(const Verification& v, const std::filesystem::path& dir, const std::string& stem,
                        const std::string& problem, const std::string& metric, double phase, const std::string& title) {
  std::set<double> eps_set;
  for (const auto& l : v.ladders)
    if (l.problem == problem && l.metric == metric) eps_set.insert(l.restitution);
  const auto names = integrator_names();
  std::ofstream data(dir / (stem + ".dat"));
  data << "# steps_per_collision error; one block per (restitution, scheme): index = e * " << names.size() << " + s\n";
  std::vector<double> eps_list(eps_set.rbegin(), eps_set.rend());
  for (double eps : eps_list)
    for (const auto& scheme : names) {
      data << "# eps " << eps << " " << scheme << "\n";
      if (const Ladder* l = find(v, problem, metric, scheme, eps, phase))
        for (std::size_t k = 0; k < l->error.size(); ++k)
          data << l->steps_per_collision[k] << " " << (l->error[k] > 0 ? l->error[k] : 1e-17) << "\n";
      data << "\n\n";
    }
  data.close();
  std::ostringstream s;
  const int columns = eps_list.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((eps_list.size() + 1) / 2);
  s << "set terminal pngcairo size " << 600 * columns << "," << 460 * rows << " enhanced font 'Sans,10'\n"
    << "set output '" << stem << ".png'\n"
    << "set logscale xy\nset format y '10^{%L}'\nset grid\nset key bottom left font ',8'\n"
    << "set xlabel 'steps per collision N = t_c / dt'\nset ylabel '" << metric << " error'\n"
    << "set multiplot layout " << rows << "," << columns << " title '" << title << "'\n";
  for (std::size_t e = 0; e < eps_list.size(); ++e) {
    s << "set title 'restitution {/Symbol e} = " << eps_list[e] << "'\n";
    s << "plot ";
    for (std::size_t k = 0; k < names.size(); ++k)
      s << "'" << stem << ".dat' index " << e * names.size() + k << " using 1:2 with linespoints lw 1.5 pt " << (k + 4)
        << " title '" << names[k] << "', ";
    s << "0.1*(x/10)**-1 with lines dt 2 lc rgb 'gray40' title 'slope 1', 0.01*(x/10)**-2 with lines dt 3 lc rgb "
         "'gray20' title 'slope 2'\n";
  }
  s << "unset multiplot\n";
  run_gnuplot(dir / (stem + ".gp"), s.str());
}

void overlay_figure(const Verification& v, const std::filesystem::path& dir) {
  std::ofstream data(dir / "overlay_gap.dat");
  data << "# time_from_onset_s gap_m; block 0: analytic, then one block per scheme\n";
  for (std::size_t k = 0; k < v.analytic_time.size(); ++k)
    data << v.analytic_time[k] << " " << v.analytic_gap[k] << "\n";
  data << "\n\n";
  for (const auto& t : v.traces) {
    data << "# " << t.scheme << "\n";
    for (std::size_t k = 0; k < t.time.size(); ++k)
      if (t.time[k] < 1.4 * v.analytic_time.back()) data << t.time[k] << " " << t.gap[k] << "\n";
    data << "\n\n";
  }
  data.close();
  std::ostringstream s;
  s << "set terminal pngcairo size 900,560 enhanced font 'Sans,10'\nset output 'overlay_gap.png'\n"
    << "set xlabel 'time from contact onset (s)'\nset ylabel 'gap {/Symbol d} (m)'\nset grid\nset key bottom right\n"
    << "set title 'Two-grain collision, {/Symbol e} = " << v.trace_restitution << ", "
    << (v.traces.empty() ? 0.0 : v.traces.front().steps_per_collision)
    << " steps per collision, onset 1/3 into a step'\n"
    << "set xrange [" << v.analytic_time.front() << ":" << v.analytic_time.back() << "]\n"
    << "plot 'overlay_gap.dat' index 0 with lines lw 2 lc rgb 'black' title 'analytic (MODEL.md §5)'";
  for (std::size_t k = 0; k < v.traces.size(); ++k)
    s << ", '' index " << k + 1 << " with linespoints pt " << (k + 4) << " title '" << v.traces[k].scheme << "'";
  s << "\n";
  run_gnuplot(dir / "overlay_gap.gp", s.str());
}

// Why a measured order differs from the expected one by more than 0.5: each reason was found
// by inspecting the ladders (see the README's findings); a difference without one is flagged.
std::string explain_difference(const Ladder& l) {
  const bool predicted = l.scheme.find("-predicted") != std::string::npos;
  const bool leapfrog = l.scheme.find("leapfrog") != std::string::npos;
  if (l.fit.order < l.expected_order) return "**lower than expected: not explained**";
  if (l.metric == "velocity at t_c/2" && l.restitution == 1.0)
    return "the velocity passes through zero at t_c/2 for the elastic contact, where the first-order error term "
           "vanishes";
  if (l.metric == "restitution" && leapfrog && l.restitution == 1.0)
    return "a symplectic scheme's energy error is bounded and returns to about zero after a symmetric contact";
  if (l.metric == "restitution" || l.metric == "duration" ||
      (predicted && l.problem.find("CVODE") != std::string::npos))
    return "the O(dt) errors made where a contact begins and where it ends are equal and opposite here and cancel in "
           "the "
           "outgoing velocity and the duration; inside the contact the trajectory keeps its first-order error";
  if (predicted && l.onset_phase == 0.0)
    return "the onset falls on a step boundary: no step straddles it, and the peak comes before the end-of-contact "
           "jump";
  return "**higher than expected: not explained**";
}

}  // namespace

nlohmann::ordered_json verification_json(const Verification& v, bool quick) {
  nlohmann::ordered_json j;
  j["drumdem_version"] = version;
  j["mode"] = quick ? "quick" : "full";
  j["passed"] = v.passed();
  auto& ladders = j["ladders"];
  ladders = nlohmann::ordered_json::array();
  for (const auto& l : v.ladders) {
    nlohmann::ordered_json x;
    x["problem"] = l.problem;
    x["metric"] = l.metric;
    x["scheme"] = l.scheme;
    x["restitution"] = l.restitution;
    if (l.onset_phase >= 0) x["onset_phase"] = l.onset_phase;
    x["steps_per_collision"] = l.steps_per_collision;
    x["dt"] = l.dt;
    x["error"] = l.error;
    x["fitted_order"] = l.fit.valid() ? nlohmann::ordered_json(l.fit.order) : nlohmann::ordered_json(nullptr);
    x["fitted_order_stderr"] = l.fit.order_stderr;
    x["fit_window_steps_per_collision"] =
        l.fit.valid() ? nlohmann::ordered_json{l.steps_per_collision[l.fit.first], l.steps_per_collision[l.fit.last]}
                      : nlohmann::ordered_json(nullptr);
    nlohmann::ordered_json pairwise = nlohmann::ordered_json::array();
    for (double p : l.fit.pairwise)
      pairwise.push_back(std::isfinite(p) ? nlohmann::ordered_json(p) : nlohmann::ordered_json(nullptr));
    x["pairwise_orders"] = pairwise;
    x["expected_order"] = l.expected_order;
    x["why"] = l.why;
    x["order_margin"] = order_margin;
    if (!l.exact.empty()) x["exact"] = l.exact;
    if (!l.verdict.empty()) x["verdict"] = l.verdict;
    x["pass"] = l.pass;
    ladders.push_back(x);
  }
  auto& checks = j["checks"];
  checks = nlohmann::ordered_json::array();
  for (const auto& c : v.checks)
    checks.push_back({{"group", c.group},
                      {"name", c.name},
                      {"scheme", c.scheme},
                      {"measured", c.measured},
                      {"bound_applied", c.reference},
                      {"criterion", c.criterion},
                      {"note", c.note},
                      {"pass", c.pass}});
  return j;
}

void print_verification_table(const Verification& v) {
  std::printf("%-11s %-18s %-28s %5s %5s %11s %11s %7s %5s %s\n", "test", "metric", "integrator", "eps", "phase",
              "err N=80", "err N=5120", "order", "exp", "result");
  for (const auto& l : v.ladders)
    std::printf("%-11s %-18s %-28s %5.2f %5s %11.3e %11.3e %7s %5.1f %s\n", l.problem.c_str(), l.metric.c_str(),
                l.scheme.c_str(), l.restitution, phase_text(l.onset_phase).c_str(), error_near(l, 80), l.error.back(),
                l.fit.valid() ? fmt(l.fit.order, "%.2f").c_str() : "r-off", l.expected_order, l.pass ? "pass" : "FAIL");
  std::printf("\n%-10s %-28s %-90s %12s %12s %s\n", "group", "integrator", "check", "measured", "bound", "result");
  for (const auto& c : v.checks)
    std::printf("%-10s %-28s %-90s %12.6g %12.6g %s\n", c.group.c_str(), c.scheme.c_str(), c.name.c_str(), c.measured,
                c.reference, c.pass ? "pass" : "FAIL");
}

void write_verification_report(const Verification& v, const std::filesystem::path& dir, bool quick, double seconds) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "verify.json", verification_json(v, quick).dump(1) + "\n");
  convergence_figure(v, dir, "convergence_restitution", "collision", "restitution", 1.0 / 3.0,
                     "Two-grain collision: restitution error (contact onset 1/3 into a step)");
  convergence_figure(v, dir, "convergence_in_contact", "in-contact", "velocity at t_c/2", -1,
                     "In-contact problem (contact active from t = 0): velocity error at t_c/2");
  convergence_figure(v, dir, "convergence_peak_overlap", "collision", "peak overlap", 1.0 / 3.0,
                     "Two-grain collision: peak overlap error (onset 1/3 into a step)");
  overlay_figure(v, dir);
  std::vector<std::string> reference_problems;
  for (const auto& l : v.ladders)
    if (l.problem.find("CVODE") != std::string::npos &&
        std::find(reference_problems.begin(), reference_problems.end(), l.problem) == reference_problems.end())
      reference_problems.push_back(l.problem);
  for (std::size_t k = 0; k < reference_problems.size(); ++k) {
    const Ladder* any = nullptr;
    for (const auto& l : v.ladders)
      if (l.problem == reference_problems[k]) any = &l;
    convergence_figure(v, dir, "convergence_reference_" + std::to_string(k), reference_problems[k], any->metric, -1,
                       reference_problems[k] + ": " + any->metric + " error");
  }

  int ladder_pass = 0, check_pass = 0;
  for (const auto& l : v.ladders) ladder_pass += l.pass;
  for (const auto& c : v.checks) check_pass += c.pass;
  std::ostringstream r;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  r << "# drumdem verification report\n\n"
    << "`drumdem verify" << (quick ? " --quick" : "") << "`, drumdem " << version << ", " << date << ", " << machine()
    << ", " << fmt(seconds, "%.1f") << " s. Every number below was measured in this run, through the production force "
    << "kernel and integrators (two equal grains of 4e-6 kg and radius 5e-4 m, k_n = 200 N/m, unless stated).\n\n"
    << "**Result: " << (v.passed() ? "PASS" : "FAIL") << "**: " << ladder_pass << " of " << v.ladders.size()
    << " convergence ladders and " << check_pass << " of " << v.checks.size() << " checks passed.\n\n";

  // Recommendation, from the numbers of this run.
  r << "## Which integrator\n\n"
    << "Restitution error of the two-grain collision (onset 1/3 into a step) at N = 80 steps per collision (the "
       "thesis's "
    << "dt = 5e-6 s is N = 63), its fitted order, and the in-contact velocity error at N = 80; all schemes make one "
       "force "
    << "evaluation per step, so this is accuracy at equal cost:\n\n"
    << "| integrator | eps 0.9: error | order | eps 0.5: error | order | in-contact eps 0.5: error | order "
       "|\n|---|---|---|---|---|---|---|\n";
  std::string best;
  double best_error = 1e300;
  for (const auto& scheme : integrator_names()) {
    const Ladder* a = find(v, "collision", "restitution", scheme, 0.9, 1.0 / 3.0);
    const Ladder* b = find(v, "collision", "restitution", scheme, 0.5, 1.0 / 3.0);
    const Ladder* c = find(v, "in-contact", "velocity at t_c/2", scheme, 0.5, -1);
    if (!a || !b || !c) continue;
    r << "| " << scheme << " | " << fmt(error_near(*a, 80)) << " | " << fmt(a->fit.order, "%.2f") << " | "
      << fmt(error_near(*b, 80)) << " | " << fmt(b->fit.order, "%.2f") << " | " << fmt(error_near(*c, 80)) << " | "
      << fmt(c->fit.order, "%.2f") << " |\n";
    const double score = error_near(*a, 80) + error_near(*b, 80) + error_near(*c, 80);
    if (score < best_error) {
      best_error = score;
      best = scheme;
    }
  }
  r << "\nLowest summed error at N = 80 in this run: **" << best << "**. ";
  if (const Ladder* pl = find(v, "collision", "restitution", "position-leapfrog", 0.9, 1.0 / 3.0)) {
    if (const Ladder* plp = find(v, "collision", "restitution", "position-leapfrog-predicted", 0.9, 1.0 / 3.0))
      r << "At the thesis's eps = 0.9 the thesis's position leapfrog misses the restitution by "
        << fmt(error_near(*pl, 80)) << " at N = 80 and converges at order " << fmt(pl->fit.order, "%.2f")
        << "; feeding the dashpot the predicted midpoint "
        << "velocity (position-leapfrog-predicted, same single force evaluation) gives " << fmt(error_near(*plp, 80))
        << " and order " << fmt(plp->fit.order, "%.2f") << ". ";
  }
  r << "The price is a lower stability limit with strong damping (table below), which matters only far beyond the "
    << "10-steps-per-collision floor that `drumdem run` enforces.\n\n";

  r << "## Expected orders, and why\n\n| integrator | problem | eps | expected | why |\n|---|---|---|---|---|\n";
  std::set<std::string> seen;
  for (const auto& l : v.ladders) {
    const std::string key = l.scheme + l.problem + (l.restitution < 1 ? "d" : "e") + l.why;
    if (!seen.insert(key).second) continue;
    r << "| " << l.scheme << " | " << l.problem << " | " << (l.restitution < 1 ? "< 1" : "1") << " | "
      << l.expected_order << " | " << l.why << " |\n";
  }
  r << "\nA ladder passes when its least-squares order over the fit window (the finest five levels, N = 320 to 5120) "
       "is at "
    << "least the expected order minus " << order_margin
    << "; a NaN or missing error fails, and errors at round-off with no order to fit pass only where the ladder "
       "states why the scheme is exact there (none does today). The expected orders are stated in "
       "`verification/catalogue.cpp`, not read from the integrator headers (a test holds the two to agree). "
    << "Orders well above the expectation are real (see the table): for the "
       "elastic "
    << "collision the leapfrogs' restitution converges at order 3 to 4 (their energy error is bounded and returns to "
    << "near zero after a symmetric contact), and the predicted variants reach order 2 in restitution although their "
    << "trajectory (peak overlap, gap L-inf) is first order: the O(dt) errors made at the dashpot jumps at onset and "
       "end "
    << "cancel in the outgoing velocity.\n\n";

  r << "## Orders that differ from the expectation by more than 0.5\n\n| problem | metric | integrator | eps | phase | "
       "order | expected | why |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : v.ladders)
    if (l.fit.valid() && std::abs(l.fit.order - l.expected_order) > 0.5)
      r << "| " << l.problem << " | " << l.metric << " | " << l.scheme << " | " << l.restitution << " | "
        << phase_text(l.onset_phase) << " | " << fmt(l.fit.order, "%.2f") << " | " << l.expected_order << " | "
        << explain_difference(l) << " |\n";

  r << "\n## "
       "Convergence\n\n![restitution](convergence_restitution.png)\n\n![in-contact](convergence_in_contact.png)\n\n"
    << "![peak overlap](convergence_peak_overlap.png)\n\n";
  int figure = 0;
  for (const auto& problem : reference_problems) {
    const std::string stem = "convergence_reference_" + std::to_string(figure++);
    r << "![" << problem << "](" << stem << ".png)\n\n";
  }
  r << "## delta(t) against the analytic curve\n\n![overlay](overlay_gap.png)\n\n"
    << "ARKODE's Heun table is not compared bit for bit: no drumdem scheme is Heun's method (the thesis's trapezoid "
       "evaluates the force once, at x_n).\n\n";

  r << "## Every ladder\n\nErrors: restitution absolute; duration, peak overlap relative; gap L-inf and gap at t_c/2 "
       "relative "
       "to the analytic peak overlap; velocity relative to the approach speed. Onset phase: where contact begins "
       "within a "
       "step.\n\n| problem | metric | integrator | eps | phase | error N=80 | error N=5120 | order (window) | last "
       "pairwise orders | expected | result |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : v.ladders) {
    std::string pairwise;
    for (std::size_t k = l.fit.pairwise.size() >= 3 ? l.fit.pairwise.size() - 3 : 0; k < l.fit.pairwise.size(); ++k)
      pairwise += fmt(l.fit.pairwise[k], "%.2f") + " ";
    r << "| " << l.problem << " | " << l.metric << " | " << l.scheme << " | " << l.restitution << " | "
      << phase_text(l.onset_phase) << " | " << fmt(error_near(l, 80)) << " | " << fmt(l.error.back()) << " | "
      << (l.fit.valid() ? fmt(l.fit.order, "%.2f") + " ± " + fmt(l.fit.order_stderr, "%.2f") + " (N " +
                              fmt(l.steps_per_collision[l.fit.first], "%.0f") + "–" +
                              fmt(l.steps_per_collision[l.fit.last], "%.0f") + ")"
                        : std::string("at round-off") + (l.exact.empty() ? "" : " (exact: " + l.exact + ")"))
      << " | " << pairwise << " | " << l.expected_order << " | "
      << (l.pass ? std::string("pass") : "**FAIL**: " + l.verdict) << " |\n";
  }

  const std::vector<std::pair<std::string, std::string>> titles{{"reference", "SUNDIALS references"},
                                                                {"stability", "Stability limits and growth"},
                                                                {"hard cases", "Hard cases stay stable"},
                                                                {"energy", "Energy"},
                                                                {"friction", "Friction closed forms"},
                                                                {"clipping", "Clipped dashpot"},
                                                                {"cohesion", "Cohesion"}};
  for (const auto& [group, title] : titles) {
    r << "\n## " << title
      << "\n\n| integrator | check | measured | bound applied | criterion | note | result "
         "|\n|---|---|---|---|---|---|---|\n";
    for (const auto& c : v.checks)
      if (c.group == group)
        r << "| " << c.scheme << " | " << c.name << " | " << fmt(c.measured, "%.6g") << " | "
          << fmt(c.reference, "%.6g") << " | " << c.criterion << " | " << c.note << " | "
          << (c.pass ? "pass" : "**FAIL**") << " |\n";
  }
  r << "\nStability: the bound is the linear stability limit derived on paper from each scheme's update formulas "
       "(Euler 2 zeta; the thesis's trapezoid min(4 zeta, 1/zeta); the leapfrogs the central-difference bound "
       "2(sqrt(1+zeta^2) - zeta); the predicted variants the smallest Jury bound of their cubic, "
       "2(sqrt(1+4 zeta^2) - 2 zeta) in the catalogue's range; derivation in verification/stability_checks.cpp); "
       "the note gives the spectral radius of the scheme's own `step()` on the damped oscillator as the explanation. "
       "The measurement bisects on w0*dt with a grain pressed on the drum wall by gravity, through the force "
       "kernel.\n";
  write_file_atomically(dir / "report.md", r.str());
}

}  // namespace drumdem
