#include "studies/study_analysis.hpp"

#include "studies/richardson.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

namespace drumdem {

namespace {

using json = nlohmann::ordered_json;

// A configuration's name among the others of its curve or family: its settings but `left_out`
// ("all" when that leaves none). The families of the dt selection and the curves of the
// convergence analysis along dt are named by this one function, so the report can match them.
std::string name_without(const std::vector<std::pair<std::string, std::string>>& settings,
                         const std::string& left_out) {
  std::string name;
  for (const auto& [key, label] : settings)
    if (key != left_out) name += (name.empty() ? "" : ", ") + setting_name(key, settings) + " " + label;
  return name.empty() ? "all" : name;
}

std::vector<Configuration> configurations(const Study& study, const std::vector<nlohmann::json>& points) {
  std::vector<Configuration> out(static_cast<std::size_t>(study.configurations));
  for (const auto& p : study.points) {
    Configuration& c = out[static_cast<std::size_t>(p.configuration)];
    c.index = p.configuration;
    if (c.settings.empty()) {
      for (const auto& [key, value] : p.settings) {
        c.settings.emplace_back(key, value.label);
        if (key == "integrator.dt") c.dt = value.number;
      }
      c.family = name_without(c.settings, "integrator.dt");
    }
    c.runs.push_back(&points[static_cast<std::size_t>(p.index)]);
  }
  for (auto& c : out) {
    const double n = static_cast<double>(c.runs.size());
    for (const auto* r : c.runs) {
      const auto status = parse_point_status(r->value("status", ""));
      // A seed that failed says more than one not run yet: it is the configuration's status.
      const bool failed_over_pending =
          c.status == PointStatus::pending && status != PointStatus::completed && status != PointStatus::pending;
      if ((status != PointStatus::completed && c.completed()) || failed_over_pending) {
        c.status = status.value_or(PointStatus::failed);
        c.diagnostic = status ? r->value("diagnostic", "") : "its point.json names no known status";
      }
      c.wall_seconds += json_number(*r, "wall_seconds") / n;
      c.simulated_time += json_number(*r, "simulated_time") / n;
      c.force_evaluations += json_number(*r, "force_evaluations") / n;
      c.grain_steps_per_second += json_number(*r, "grain_steps_per_second") / n;
      c.steps += json_number(*r, "steps") / n;
      if (c.dt == 0) c.dt = json_number(*r, "dt");
    }
    if (!c.completed()) continue;
    for (const auto& name : study_observables()) {
      if (name == "velocity_profile") continue;
      std::vector<double> values, uncertainties;
      bool every_run_has_one = true;  // flowing-layer and plug depths, the isoperimetric ratio: none
      for (const auto* r : c.runs) {
        const auto v = json_optional_number((*r)["observables"], name);
        if (!v) break;
        values.push_back(*v);
        const auto u = json_optional_number((*r)["uncertainties"], name);
        every_run_has_one = every_run_has_one && u.has_value();
        uncertainties.push_back(u.value_or(0.0));
      }
      if (values.size() != c.runs.size()) continue;
      double mean = 0, u2 = 0, s2 = 0;
      for (double v : values) mean += v / n;
      for (double u : uncertainties) u2 += u * u / (n * n);
      for (double v : values) s2 += (v - mean) * (v - mean) / std::max(1.0, n - 1.0);
      // Without a per-run uncertainty, the scatter between seeds is all there is (none for one seed).
      std::optional<double> u;
      if (every_run_has_one)
        u = std::sqrt(u2 + (n > 1 ? s2 / n : 0.0));
      else if (n > 1)
        u = std::sqrt(s2 / n);
      c.observables[name] = {mean, u};
    }
    // The profile: bins share one grid (one grain diameter wide from the surface), so seeds
    // are averaged bin by bin over the bins they all have.
    std::size_t bins = SIZE_MAX;
    for (const auto* r : c.runs) bins = std::min(bins, (*r)["profile"]["velocity"].size());
    c.profile_depth.assign(bins, 0.0);
    c.profile_velocity.assign(bins, 0.0);
    c.profile_uncertainty.assign(bins, 0.0);
    for (const auto* r : c.runs)
      for (std::size_t k = 0; k < bins; ++k) {
        const auto& p = (*r)["profile"];
        // NaN is written as null in JSON: an empty bin.
        auto at = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
        c.profile_depth[k] += at(p["depth_over_R"][k]) / n;
        c.profile_velocity[k] += at(p["velocity"][k]) / n;
        const double u = p["velocity_uncertainty"][k].is_number() ? p["velocity_uncertainty"][k].get<double>() : 0.0;
        c.profile_uncertainty[k] += u * u / (n * n);
      }
    for (double& u : c.profile_uncertainty) u = std::sqrt(u);
  }
  return out;
}

const Configuration* find_reference(const Study& study, const std::vector<Configuration>& configs) {
  const Configuration* best = nullptr;
  for (const auto& c : configs) {
    bool matches = true;
    for (const auto& [key, label] : c.settings)
      if (study.reference.count(key) && study.reference.at(key) != label) matches = false;
    if (!matches || !c.completed()) continue;
    if (!best || (study.sweeps("integrator.dt") && c.dt < best->dt)) best = &c;
  }
  return best;
}

void compare(const Study& study, std::vector<Configuration>& configs, const Configuration& ref) {
  for (auto& c : configs) {
    if (!c.completed()) continue;
    c.all_within = true;
    for (const auto& [name, tolerance] : study.tolerances) {
      Measured e;
      if (name == "velocity_profile") {
        const std::size_t bins = std::min(c.profile_velocity.size(), ref.profile_velocity.size());
        if (bins > 0) {
          double d2 = 0, u2 = 0;
          std::size_t used = 0;
          for (std::size_t k = 0; k < bins; ++k)
            used += std::isfinite(c.profile_velocity[k]) && std::isfinite(ref.profile_velocity[k]);
          for (std::size_t k = 0; k < bins; ++k) {
            if (!std::isfinite(c.profile_velocity[k]) || !std::isfinite(ref.profile_velocity[k])) continue;
            d2 += std::pow(c.profile_velocity[k] - ref.profile_velocity[k], 2) / static_cast<double>(used);
            u2 +=
                (std::pow(c.profile_uncertainty[k], 2) + (&c == &ref ? 0.0 : std::pow(ref.profile_uncertainty[k], 2))) /
                static_cast<double>(used);
          }
          if (used) e = {std::sqrt(d2), std::sqrt(u2)};
        }
      } else if (c.observables.count(name) && ref.observables.count(name)) {
        const Measured& a = c.observables.at(name);
        const Measured& b = ref.observables.at(name);
        e.value = *a.value - *b.value;
        if (&c == &ref)
          e.uncertainty = 0.0;
        else if (a.uncertainty && b.uncertainty)
          e.uncertainty = std::hypot(*a.uncertainty, *b.uncertainty);
      }
      c.error[name] = e;
      // Not shown to exceed the tolerance: |error| <= tolerance + 2 u. Where 2 u > tolerance the
      // comparison cannot tell, and says so (conclusive = false). An observable without an
      // uncertainty is compared with the tolerance alone and never counts as resolved.
      const double slack = 2.0 * e.uncertainty.value_or(0);
      c.within[name] = e.value && std::abs(*e.value) <= tolerance + slack;
      c.conclusive[name] = e.value && slack <= tolerance;
      c.resolved[name] = e.value && e.uncertainty && std::abs(*e.value) > slack;
      c.all_within = c.all_within && c.within[name];
    }
  }
}

std::map<std::string, std::vector<const Configuration*>> dt_families(const std::vector<Configuration>& configs) {
  std::map<std::string, std::vector<const Configuration*>> families;
  for (const auto& c : configs) families[c.family].push_back(&c);
  for (auto& [family, members] : families)
    std::sort(members.begin(), members.end(), [](auto* a, auto* b) { return a->dt < b->dt; });
  return families;
}

double tolerance_of(const Study& study, const std::string& observable) {
  for (const auto& [name, tolerance] : study.tolerances)
    if (name == observable) return tolerance;
  return NAN;
}

// An uncertainty as JSON: null where none is known (NaN), so that the report written from the
// analysis in memory and study.json say the same.
json number_or_null(double value) { return std::isnan(value) ? json(nullptr) : json(value); }

// One observable along a dt family (finest first): the levels that completed with a value, the
// configurations they come from, and what Richardson extrapolation makes of them.
struct ObservableLadder {
  std::vector<LadderLevel> levels;
  std::vector<const Configuration*> configs;
  ConvergenceEstimate estimate;
  // The GCI of level k taken as the fine level of the ladder above it: Fs |f(k+1) - f(k)| /
  // (r^p - 1); none for the coarsest level.
  std::optional<double> gci_at(std::size_t k) const {
    if (!estimate.fitted() || k + 1 >= levels.size()) return std::nullopt;
    return estimate.gci_between(levels[k], levels[k + 1]);
  }
};

std::map<std::string, ObservableLadder> ladders_of(const Study& study, const std::vector<const Configuration*>& members,
                                                   const std::string& key = "integrator.dt") {
  std::map<std::string, ObservableLadder> out;
  for (const auto& [observable, tolerance] : study.tolerances) {
    if (observable == "velocity_profile") continue;  // a difference from the reference, not a value
    ObservableLadder& ladder = out[observable];
    for (const auto* c : members) {
      if (!c->completed() || !c->observables.count(observable)) continue;
      const Measured& m = c->observables.at(observable);
      if (!m.value || !std::isfinite(*m.value)) continue;
      // A measure with no within-run uncertainty (plug depth, say) is noisy all the same: NaN, not 0.
      ladder.levels.push_back(
          {key == "integrator.dt" ? c->dt : axis_value(*c, key), *m.value, m.uncertainty.value_or(NAN)});
      ladder.configs.push_back(c);
    }
    ladder.estimate = estimate_convergence(ladder.levels);
  }
  return out;
}

// A thesis-length run's wall time at dt, scaled from a measured run by the number of steps.
double cost_for_thesis_run(const Configuration& measured, double dt) {
  return measured.wall_seconds / measured.steps * (thesis_duration / dt);
}

// The dt selection against the extrapolated limit (see StudyAnalysis::selection).
json selection_against_limit(const Study& study, const std::vector<const Configuration*>& members) {
  const auto ladders = ladders_of(study, members);
  json out;
  std::string fitted, unfitted;
  bool certified = true;
  std::string uncertified;
  double dt_to_certify = std::numeric_limits<double>::infinity();
  std::string unpredictable;  // uncertified observables whose order is too uncertain to extrapolate
  for (const auto& [name, ladder] : ladders) {
    if (!ladder.estimate.fitted()) {
      unfitted += (unfitted.empty() ? "" : ", ") + name + " (" + std::string(to_string(ladder.estimate.verdict)) + ")";
      continue;
    }
    fitted += (fitted.empty() ? "" : ", ") + name;
    const double tol = tolerance_of(study, name);
    if (ladder.estimate.gci_fine > tol) {
      certified = false;
      uncertified += (uncertified.empty() ? "" : "; ") + name + ": GCI " +
                     format_significant(ladder.estimate.gci_fine, 3) + " > tolerance " + format_significant(tol);
    } else if (std::isnan(ladder.estimate.order_uncertainty)) {
      // Three noisy levels without error bars: a small GCI may be the noise's coincidence.
      certified = false;
      uncertified += (uncertified.empty() ? "" : "; ") + name + ": GCI " +
                     format_significant(ladder.estimate.gci_fine, 3) +
                     " from a fit without an error bar (more seeds give the levels one)";
    }
    // The finest dt whose GCI, Fs |C| dt^p, would be within the tolerance; not predicted from an
    // unresolved order (it would be the noise's prediction).
    if (!ladder.estimate.order_resolved()) {
      if (ladder.estimate.gci_fine > tol || std::isnan(ladder.estimate.order_uncertainty))
        unpredictable += (unpredictable.empty() ? "" : ", ") + name;
      continue;
    }
    const double e = ladder.estimate.safety_factor * std::abs(ladder.estimate.coefficient);
    if (e > 0 && ladder.estimate.gci_fine > tol)
      dt_to_certify = std::min(dt_to_certify, std::pow(tol / e, 1.0 / ladder.estimate.order));
  }
  if (fitted.empty()) return json(nullptr);
  out["fitted"] = fitted;
  if (!unfitted.empty()) out["compared_with_the_finest_run_instead"] = unfitted;
  // Largest dt such that it and every finer one are within every tolerance of the limit (of
  // the finest run, for an observable whose ladder is not fitted).
  const Configuration* chosen = nullptr;
  std::string stopped_by;
  for (const auto* c : members) {
    if (!c->completed()) {
      stopped_by = "dt = " + format_significant(c->dt) + " s " + std::string(to_string(c->status));
      break;
    }
    for (const auto& [name, tol] : study.tolerances) {
      const auto it = ladders.find(name);
      if (it == ladders.end() || !it->second.estimate.fitted()) {
        if (!c->within.at(name))
          stopped_by = "dt = " + format_significant(c->dt) + " s: " + name + " (against the finest run)";
      } else {
        const ConvergenceEstimate& e = it->second.estimate;
        const Measured& m = c->observables.at(name);
        // A value or limit without an error bar is taken as it is: the GCI is what bounds it then.
        const double error = *m.value - e.limit,
                     u = combined_uncertainty(m.uncertainty.value_or(NAN), e.limit_uncertainty);
        if (std::abs(error) > tol + 2 * (std::isnan(u) ? 0.0 : u))
          stopped_by = "dt = " + format_significant(c->dt) + " s: " + name + " off its limit by " +
                       format_significant(error, 3) +
                       (std::isnan(u) ? std::string(" (no error bar)") : " +- " + format_significant(u, 2)) +
                       " (tolerance " + format_significant(tol) + ")";
      }
      if (!stopped_by.empty()) break;
    }
    if (!stopped_by.empty()) break;
    chosen = c;
  }
  out["recommended_dt"] = chosen ? json(chosen->dt) : json(nullptr);
  if (chosen) out["wall_seconds_for_50_s"] = chosen->wall_seconds / chosen->simulated_time * thesis_duration;
  if (!stopped_by.empty()) out["limited_by"] = stopped_by;
  out["certified"] = certified;
  if (!certified) {
    out["not_certified_by"] = uncertified;
    if (!unpredictable.empty() || !std::isfinite(dt_to_certify)) {
      out["dt_to_certify"] = nullptr;
      out["dt_to_certify_why"] =
          unpredictable.empty()
              ? std::string("no fitted coefficient to extrapolate from")
              : "the order of " + unpredictable +
                    " is known to no better than a quarter of itself, or has no error bar: more seeds or longer "
                    "runs first";
    } else {
      out["dt_to_certify"] = dt_to_certify;
      // Priced from the finest configuration that ran to the end (one not run yet has no steps).
      const auto ran =
          std::find_if(members.begin(), members.end(), [](const Configuration* c) { return c->completed(); });
      if (ran != members.end())
        out["wall_seconds_for_50_s_at_dt_to_certify"] = cost_for_thesis_run(**ran, dt_to_certify);
    }
  }
  return out;
}

json convergence_of(const Study& study, const std::vector<Configuration>& configs) {
  json out = json::array();
  const std::string key = refinement_key(study);
  if (key.empty()) return out;
  for (const auto& [family, members] : curves(configs, key)) {
    for (const auto& [observable, ladder] : ladders_of(study, members, key)) {
      const ConvergenceEstimate& e = ladder.estimate;
      json entry = {{"refined", key},
                    {"family", family},
                    {"observable", observable},
                    {"levels", e.levels},
                    {"verdict", std::string(to_string(e.verdict))},
                    {"explanation", e.explanation}};
      if (e.fitted()) {
        const double tolerance = tolerance_of(study, observable);
        entry["order"] = e.order;
        entry["order_uncertainty"] = number_or_null(e.order_uncertainty);
        entry["limit"] = e.limit;
        entry["limit_uncertainty"] = number_or_null(e.limit_uncertainty);
        entry["gci_finest"] = e.gci_fine;
        entry["safety_factor"] = e.safety_factor;
        entry["asymptotic"] = e.asymptotic;
        entry["chi2_per_dof"] = e.chi2_per_dof;
        entry["certified"] = e.gci_fine <= tolerance && !std::isnan(e.order_uncertainty);
        // Not from an unresolved order (as the dt to certify is not).
        const auto h = e.order_resolved() ? e.h_for_error(tolerance) : std::nullopt;
        entry["dt_for_tolerance"] = h ? json(*h) : json(nullptr);
        json errors = json::array();
        for (std::size_t k = 0; k < ladder.levels.size(); ++k) {
          const LadderLevel& level = ladder.levels[k];
          const auto gci = ladder.gci_at(k);
          errors.push_back(
              {{"dt", level.h},
               {"value", level.value},
               {"value_uncertainty", number_or_null(level.uncertainty)},
               {"error_against_limit", level.value - e.limit},
               {"uncertainty", number_or_null(combined_uncertainty(level.uncertainty, e.limit_uncertainty))},
               {"gci", gci ? json(*gci) : json(nullptr)},
               {"wall_seconds", ladder.configs[k]->wall_seconds},
               {"force_evaluations", ladder.configs[k]->force_evaluations}});
        }
        entry["levels_against_limit"] = errors;
      }
      out.push_back(entry);
    }
  }
  return out;
}

json selection_of(const Study& study, const std::vector<Configuration>& configs) {
  json selection = json::array();
  if (!study.sweeps("integrator.dt")) return selection;
  for (const auto& [family, members] : dt_families(configs)) {
    // One dt is no ladder: nothing to select (a [[sweep]] study may tie each law to its own dt).
    if (members.size() < 2) continue;
    const Configuration* chosen = nullptr;
    std::string stopped_by;
    std::set<std::string> noisy;
    for (const auto* c : members) {
      if (!c->completed()) {
        stopped_by = "dt = " + format_significant(c->dt) + " s " + std::string(to_string(c->status));
        break;
      }
      if (!c->all_within) {
        for (const auto& [name, tol] : study.tolerances)
          if (!c->within.at(name)) {
            stopped_by = "dt = " + format_significant(c->dt) + " s: " + name + " off by " +
                         format_significant(c->error.at(name).value) + " (tolerance " + format_significant(tol) + ")";
            break;
          }
        break;
      }
      chosen = c;
      for (const auto& [name, tol] : study.tolerances)
        if (!c->conclusive.at(name)) noisy.insert(name);
    }
    json f = {{"family", family}};
    if (!noisy.empty()) {
      std::string list;
      for (const auto& n : noisy) list += (list.empty() ? "" : ", ") + n;
      f["noise_limited"] = list;
    }
    if (!stopped_by.empty()) f["limited_by"] = stopped_by;
    const Configuration* finest = members.front();
    if (!chosen) {
      f["recommended_dt"] = nullptr;
      f["why"] = "no dt of this family stays within the tolerances (" + stopped_by + ")";
      f["against_limit"] = selection_against_limit(study, members);
      selection.push_back(f);
      continue;
    }
    const double cost = chosen->wall_seconds / chosen->simulated_time * thesis_duration;
    const Configuration* at_thesis = nullptr;
    for (const auto* c : members)
      if (std::abs(c->dt - thesis_dt) < 1e-12 && c->completed()) at_thesis = c;
    double thesis_cost;
    std::string how;
    if (at_thesis) {
      thesis_cost = at_thesis->wall_seconds / at_thesis->simulated_time * thesis_duration;
      how = "measured at dt = " + short_number(thesis_dt) + " s";
    } else {
      thesis_cost = finest->wall_seconds / finest->steps * (thesis_duration / thesis_dt);
      how = "scaled from dt = " + format_significant(finest->dt) + " s by the number of steps";
    }
    f["recommended_dt"] = chosen->dt;
    f["steps_per_second_simulated"] = 1.0 / chosen->dt;
    f["wall_seconds_for_50_s"] = cost;
    f["wall_seconds_for_50_s_at_thesis_dt"] = thesis_cost;
    f["thesis_cost_how"] = how;
    f["saving_factor"] = thesis_cost / cost;
    f["coarsest_tried"] = members.back()->dt;
    f["against_limit"] = selection_against_limit(study, members);
    selection.push_back(f);
  }
  return selection;
}

}  // namespace

std::string refinement_key(const Study& study) {
  for (const char* key : {"integrator.dt", "contact.delta_max"})
    if (study.sweeps(key)) return key;
  return "";
}

StudyAnalysis analyse_study(const Study& study, const std::vector<nlohmann::json>& points) {
  StudyAnalysis a;
  a.configurations = configurations(study, points);
  a.convergence = convergence_of(study, a.configurations);
  const Configuration* ref = find_reference(study, a.configurations);
  if (!ref) return a;
  a.reference_index = static_cast<std::size_t>(ref - a.configurations.data());
  compare(study, a.configurations, *ref);
  a.selection = selection_of(study, a.configurations);
  return a;
}

std::map<std::string, std::vector<StopsChanging>> where_observables_stop_changing(const Study& study,
                                                                                  const StudyAnalysis& analysis) {
  const Configuration* ref = analysis.reference();
  std::map<std::string, std::vector<StopsChanging>> out;
  for (const auto& [family, members] : dt_families(analysis.configurations)) {
    auto& row = out[family];
    for (const auto& [name, tol] : study.tolerances) {
      const Configuration* last = nullptr;
      bool any_uncertainty = false;
      for (const auto* c : members) {
        if (!c->completed() || c->resolved.at(name)) break;
        any_uncertainty = any_uncertainty || (c->error.at(name).uncertainty && c != ref);
        last = c;
      }
      if (!any_uncertainty && last && last != ref)
        row.push_back({StopsChanging::Kind::no_uncertainty, 0.0});
      else if (!last)
        row.push_back({StopsChanging::Kind::still_changing, members.front()->dt});
      else
        row.push_back({StopsChanging::Kind::up_to_dt, last->dt});
    }
  }
  return out;
}

const Configuration* cheapest_within_tolerance(const std::vector<Configuration>& configs,
                                               const std::string& observable) {
  const Configuration* cheapest = nullptr;
  for (const auto& c : configs)
    if (c.completed() && c.within.count(observable) && c.within.at(observable) &&
        (!cheapest || c.wall_seconds < cheapest->wall_seconds))
      cheapest = &c;
  return cheapest;
}

std::map<std::string, const Configuration*> cheapest_within_tolerance_per_family(
    const std::vector<Configuration>& configs, const std::string& observable) {
  std::map<std::string, const Configuration*> per_family;
  for (const auto& c : configs)
    if (c.completed() && c.within.count(observable) && c.within.at(observable) &&
        (!per_family[c.family] || c.wall_seconds < per_family[c.family]->wall_seconds))
      per_family[c.family] = &c;
  return per_family;
}

std::string axis_key(const Study& study) {
  if (study.sweeps("integrator.dt")) return "integrator.dt";
  for (const auto& [key, values] : study.sweep)
    if (std::isfinite(values.front().number)) return key;
  return "";
}

double axis_value(const Configuration& c, const std::string& key) {
  for (const auto& [k, label] : c.settings)
    if (k == key) return std::strtod(label.c_str(), nullptr);
  return NAN;
}

std::map<std::string, std::vector<const Configuration*>> curves(const std::vector<Configuration>& configs,
                                                                const std::string& axis) {
  std::map<std::string, std::vector<const Configuration*>> out;
  for (const auto& c : configs) out[name_without(c.settings, axis)].push_back(&c);
  for (auto& [name, members] : out)
    std::sort(members.begin(), members.end(),
              [&](auto* a, auto* b) { return axis_value(*a, axis) < axis_value(*b, axis); });
  return out;
}

std::string short_number(double v) {
  std::string s = format_significant(v, 6);
  const auto e = s.find('e');
  if (e != std::string::npos && e + 2 < s.size() && s[e + 2] == '0') s.erase(e + 2, 1);
  return s;
}

std::string format_significant(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

std::string format_significant(const std::optional<double>& v, int digits) {
  return v ? format_significant(*v, digits) : "n/a";
}

double json_number(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN;
}

std::optional<double> json_optional_number(const nlohmann::json& j, const std::string& key) {
  if (!j.contains(key) || !j[key].is_number()) return std::nullopt;
  return j[key].get<double>();
}

}  // namespace drumdem
