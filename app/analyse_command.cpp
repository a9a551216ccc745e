#include "app/analyse_command.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/exact_text.hpp"
#include "drumdem/version.hpp"
#include "io/atomic_file.hpp"
#include "io/run_status.hpp"
#include "measure/profile.hpp"
#include "measure/run_frames.hpp"
#include "measure/statistics.hpp"
#include "measure/surface.hpp"
#include "studies/analysis_figures.hpp"
#include "studies/series.hpp"

namespace drumdem {

namespace {
double scene_number(const std::filesystem::path& run, const char* table, const char* key) {
  std::ifstream in(run / "run.json");
  if (!in) return 0;
  try {
    return nlohmann::json::parse(in)["scene"][table].value(key, 0.0);
  } catch (const std::exception&) {
    return 0;
  }
}

nlohmann::ordered_json or_null(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}
}  // namespace

RunMeasurements measure_run(const std::filesystem::path& run_dir, double skip_seconds,
                            const std::filesystem::path& out_dir, bool quiet) {
  const double skip = skip_seconds >= 0 ? skip_seconds : scene_number(run_dir, "run", "transient");
  // The drum-frame velocities subtract the full-speed omega r: frames of the spin-up would be wrong.
  if (const double spin_up = scene_number(run_dir, "drum", "spin_up"); skip < spin_up)
    throw std::runtime_error("--skip " + exact_text(skip) + " s is out of range for " + run_dir.string() +
                             ": its drum spins up for " + exact_text(spin_up) +
                             " s (drum.spin_up); allowed: --skip >= " + exact_text(spin_up));
  const RunFrames run = read_run(run_dir, skip);
  const SurfaceAnalysis surface = analyse_surface(run);
  if (run.status != to_string(RunStatus::completed) && !quiet)
    std::fprintf(stderr,
                 "drumdem analyse: warning: the run's status is '%s': analysing the %zu frames written so far\n",
                 run.status.c_str(), run.frames.size());

  nlohmann::ordered_json m;
  m["drumdem_version"] = version;
  m["run"] = run_dir.string();
  m["run_status"] = run.status;
  m["skip_seconds"] = skip;
  m["frames_used"] = run.frames.size();
  m["froude"] = run.froude;
  m["bond"] = run.bond;
  m["mean_grain_diameter"] = surface.column_width;
  m["angle_global_deg"] = surface.global.angle_degrees();
  m["angle_global_deg_uncertainty"] = or_null(block_standard_error(surface.global_angle_per_frame));
  m["angle_bottom_deg"] = surface.bottom.angle_degrees();
  m["angle_bottom_deg_uncertainty"] = or_null(block_standard_error(surface.bottom_angle_per_frame));
  m["angle_mid_deg"] = surface.mid.angle_degrees();
  m["angle_mid_deg_uncertainty"] = or_null(block_standard_error(surface.mid_angle_per_frame));
  m["angle_top_deg"] = surface.top.angle_degrees();
  m["angle_top_deg_uncertainty"] = or_null(block_standard_error(surface.top_angle_per_frame));
  m["fluct_spatiotemporal_over_d"] = surface.fluctuation_over_d;
  m["fluct_theta_mid_deg"] = surface.mid_angle_per_frame.size() >= 2
                                 ? nlohmann::ordered_json(standard_deviation(surface.mid_angle_per_frame))
                                 : nlohmann::ordered_json(nullptr);
  const VelocityProfile profile = velocity_profile(run, surface);
  const double R = *run.drum_radius;
  auto over_R = [&](const std::optional<double>& v) {
    return v ? nlohmann::ordered_json(*v / R) : nlohmann::ordered_json(nullptr);
  };
  m["surface_velocity"] = profile.surface_velocity;
  m["surface_velocity_uncertainty"] = or_null(profile.surface_velocity_uncertainty);
  m["flowing_layer_depth_over_R"] = over_R(profile.flowing_layer_depth);
  m["plug_flow_depth_over_R"] = over_R(profile.plug_flow_depth);
  m["isoperimetric_ratio"] = isoperimetric_ratio(surface, R);
  m["surface_points"] = surface.points.size();
  m["surface_columns"] = {surface.first_column, surface.last_column};

  const auto out = out_dir.empty() ? run_dir / "analysis" : out_dir;
  std::filesystem::create_directories(out);
  write_analysis_figures(run, surface, profile, out);
  write_file_atomically(out / "measurements.json", m.dump(2) + "\n");
  if (!quiet)
    std::printf(
        "drumdem analyse: %zu frames from t = %g s: dynamic angle %.2f deg (bottom %.2f, mid %.2f, top %.2f); %s\n",
        run.frames.size(), skip, surface.global.angle_degrees(), surface.bottom.angle_degrees(),
        surface.mid.angle_degrees(), surface.top.angle_degrees(), (out / "measurements.json").c_str());
  return {m, profile, R};
}

int analyse_command(const AnalyseOptions& options) {
  if (options.series) {
    if (options.out.empty()) throw std::runtime_error("--series needs --out DIR");
    write_series(options.runs, options.out);
    return 0;
  }
  if (options.runs.size() != 1)
    throw std::runtime_error("analyse takes one run directory (several only with --series)");
  measure_run(options.runs.front(), options.skip, options.out, false);
  return 0;
}

}  // namespace drumdem
