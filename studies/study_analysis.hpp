#pragma once
// What a study's runs say, as values: its configurations over seeds, their errors against the
// reference, the dt selection per family and the data behind the sensitivity and work-precision
// sections. studies/study_report.hpp writes them out.
//
// Definitions:
//  - A configuration is a point without its seed; its value is the mean over seeds, its
//    uncertainty sqrt(sum u_i^2 / n^2 + s^2 / n) (block-averaging error of each run, and the
//    scatter between seeds when there are several).
//  - The reference is the configuration named in [reference] (the finest integrator.dt among
//    those matching, when dt is swept). Error = value - reference value, with uncertainty
//    sqrt(u^2 + u_ref^2). "within" means not shown to exceed the tolerance, |error| <= tolerance
//    + 2 u; "conclusive" means 2 u <= tolerance (otherwise the comparison is noise-limited and
//    the report says so); "resolved" means |error| > 2 u: the observable is still changing.
//  - velocity_profile: the RMS over depth bins of the difference of the rotating-frame profile
//    from the reference's; its uncertainty is the RMS of the bins' combined uncertainties.
//  - dt selection, per family (the configurations that differ only by integrator.dt) with two
//    dts or more: the largest dt such that it and every finer dt completed and stayed within
//    every tolerance.
//    Its cost for a thesis-length run (50 s simulated) is the measured wall time per simulated
//    second times 50, against the same at the thesis's dt of 5e-6 s (measured when that dt is
//    in the family, otherwise scaled from the family's finest dt by the number of steps).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/point_status.hpp"
#include "studies/study_file.hpp"

namespace drumdem {

inline constexpr double thesis_dt = 5e-6;        // s, the thesis's timestep
inline constexpr double thesis_duration = 50.0;  // s simulated, the thesis's run length

// A number as a reader writes it: %g with the exponent's leading zeros dropped (5e-6, 50).
std::string short_number(double v);

struct Measured {
  std::optional<double> value, uncertainty;
};

struct Configuration {
  int index = 0;
  std::vector<std::pair<std::string, std::string>> settings;  // swept key -> label
  std::vector<const nlohmann::json*> runs;                    // into the points given to analyse_study
  PointStatus status = PointStatus::completed;                // the first seed's that did not complete, if any
  std::string diagnostic;
  bool completed() const { return status == PointStatus::completed; }
  std::map<std::string, Measured> observables;
  double dt = 0, wall_seconds = 0, simulated_time = 0, force_evaluations = 0, grain_steps_per_second = 0, steps = 0;
  std::vector<double> profile_depth, profile_velocity, profile_uncertainty;
  std::string family;  // the settings other than integrator.dt
  // Against the reference:
  std::map<std::string, Measured> error;
  std::map<std::string, bool> within, resolved, conclusive;
  bool all_within = false;
};

struct StudyAnalysis {
  std::vector<Configuration> configurations;  // in configuration index order
  // None when no configuration matching [reference] completed: then nothing has an error.
  std::optional<std::size_t> reference_index;
  // Per dt family; empty unless integrator.dt is swept and there is a reference. JSON because
  // study.json and the terminal summary take it as it is.
  nlohmann::ordered_json selection = nlohmann::ordered_json::array();
  // Per family along the refined key (refinement_key: dt, or delta_max) and per observable
  // (velocity_profile aside: it is a difference, not a value), the Richardson estimate of the
  // limit as the key -> 0 (studies/richardson.hpp): verdict, observed order, limit, GCI of the
  // finest level, the level the fit predicts for the tolerance, and each level's error against
  // the limit. Empty when nothing refining is swept.
  nlohmann::ordered_json convergence = nlohmann::ordered_json::array();

  const Configuration* reference() const { return reference_index ? &configurations[*reference_index] : nullptr; }
};

// points: one result per study point, in index order (as run_point writes them); the analysis
// points into them, so they must outlive it.
StudyAnalysis analyse_study(const Study& study, const std::vector<nlohmann::json>& points);

// Where an observable stops changing in a dt family: the coarsest dt up to which (from the
// finest) its error against the reference is not resolved.
struct StopsChanging {
  enum class Kind {
    no_uncertainty,  // unresolved only because no error up to there has an uncertainty
    still_changing,  // resolved (or not completed) already at the finest dt (dt is that one)
    up_to_dt,        // unresolved up to dt
  };
  Kind kind = Kind::up_to_dt;
  double dt = 0;
};

// Per dt family, one entry per [tolerance] observable in its order. Needs a reference.
std::map<std::string, std::vector<StopsChanging>> where_observables_stop_changing(const Study& study,
                                                                                  const StudyAnalysis& analysis);

// The completed configuration of least wall time whose `observable` is within its tolerance
// (null when none), and the same per family (families with none are absent).
const Configuration* cheapest_within_tolerance(const std::vector<Configuration>& configs,
                                               const std::string& observable);
std::map<std::string, const Configuration*> cheapest_within_tolerance_per_family(
    const std::vector<Configuration>& configs, const std::string& observable);

// The swept key a study refines towards 0, whose limit Richardson extrapolation estimates:
// integrator.dt, else contact.delta_max (the rigid limit, at fixed steps per collision), else ""
// (restitution, friction, rpm... are parameters, not refinements).
std::string refinement_key(const Study& study);
// The x axis of the sensitivity figures: integrator.dt when swept, otherwise the first numeric
// swept key ("" when there is none).
std::string axis_key(const Study& study);
// The configuration's value of a swept key, as a number (NaN when it has none).
double axis_value(const Configuration& c, const std::string& key);
// Curves for figures: configurations that differ only in the axis key, sorted along it.
std::map<std::string, std::vector<const Configuration*>> curves(const std::vector<Configuration>& configs,
                                                                const std::string& axis);

// Numbers as the selection's reasons and the report print them: `digits` significant digits,
// "n/a" when not finite or absent.
std::string format_significant(double v, int digits = 4);
std::string format_significant(const std::optional<double>& v, int digits = 4);

// A number field of a run's JSON: NaN (or nothing) when absent or not a number.
double json_number(const nlohmann::json& j, const char* key);
std::optional<double> json_optional_number(const nlohmann::json& j, const std::string& key);

}  // namespace drumdem
