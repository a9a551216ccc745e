#include "app/run_manifest.hpp"

#include <algorithm>
#include <fstream>

#include "drumdem/engine_fingerprint.hpp"
#include "drumdem/version.hpp"
#include "integrators/integrators.hpp"
#include "integrators/stability.hpp"
#include "io/run_status.hpp"
#include "physics/kernel_factory.hpp"
#include "scene/scene_json.hpp"
#include "verification/two_grain_collision.hpp"

namespace drumdem {

namespace {

nlohmann::ordered_json contact_json(const LinearContact& c) {
  return {{"effective_mass", c.effective_mass},
          {"eta", c.eta},
          {"collision_time", c.collision_time()},
          {"restitution_closed_form", c.restitution()}};
}

}  // namespace

nlohmann::ordered_json achieved_restitution(const Scene& scene) {
  CollisionSetup setup;
  setup.scheme = scene.integrator.scheme;
  setup.restitution = scene.contact.restitution;
  setup.stiffness = scene.contact.stiffness;
  setup.mass = scene.reference_mass();
  setup.radius = scene.fill ? scene.fill->radius : scene.max_radius();
  setup.dt = scene.integrator.dt;
  setup.clip_attractive = scene.contact.clip_attractive;
  double low = 1e300, high = -1e300, sum = 0, expected = 0;
  try {
    for (double phase : {0.0, 0.25, 0.5, 0.75}) {
      setup.onset_phase = phase;
      const CollisionOutcome out = collide(setup);
      low = std::min(low, out.restitution);
      high = std::max(high, out.restitution);
      sum += out.restitution;
      expected = out.expected_restitution;
    }
  } catch (const std::exception& e) {
    return {{"requested", scene.contact.restitution}, {"error", e.what()}};
  }
  return {{"requested", scene.contact.restitution},
          {"closed_form", expected},
          {"achieved_mean", sum / 4.0},
          {"achieved_min", low},
          {"achieved_max", high},
          {"relative_error_of_mean", (sum / 4.0 - expected) / expected},
          {"how", "isolated head-on pair of reference-mass grains, this scheme and dt, onset phases 0, 1/4, 1/2, 3/4"}};
}

nlohmann::ordered_json base_manifest(const Scene& scene, const Grains& grains, const DerivedValues& derived,
                                     const std::string& scene_file, const std::vector<std::string>& overrides) {
  nlohmann::ordered_json manifest;
  manifest["drumdem_version"] = version;
  manifest["engine"] = engine_fingerprint;  // what a study compares to reuse the run
  manifest["status"] = to_string(RunStatus::running);
  manifest["scene_file"] = scene_file;
  manifest["overrides"] = overrides;
  manifest["scene"] = scene_to_json(scene);
  manifest["grains"] = grains.size();
  manifest["derived"] = {{"grain_grain", contact_json(derived.grain_grain)},
                         {"grain_wall", contact_json(derived.grain_wall)},
                         {"dt", derived.dt},
                         {"dt_over_collision_time", derived.dt / derived.grain_grain.collision_time()},
                         {"steps_per_collision", derived.steps_per_collision},
                         {"froude", derived.froude},
                         {"bond", derived.bond},
                         {"cohesion_force", derived.cohesion_force}};
  auto& modes = manifest["derived"]["contact_modes"] = nlohmann::ordered_json::array();
  for (const ModeLimit& l : mode_limits(scene.integrator.scheme, contact_modes(scene, grains)))
    modes.push_back({{"mode", l.mode.name},
                     {"angular_frequency", l.mode.contact.natural_frequency()},
                     {"damping_ratio", l.zeta},
                     {"w_dt", l.mode.contact.natural_frequency() * scene.integrator.dt},
                     {"w_dt_stability_limit", l.w_dt_limit},
                     {"stable_dt", l.stable_dt}});
  manifest["active_effects"] = active_effects(scene);
  manifest["achieved_restitution"] = achieved_restitution(scene);
  std::visit(
      [&](const auto& scheme) {
        using S = std::decay_t<decltype(scheme)>;
        manifest["integrator"] = {{"scheme", S::name},
                                  {"velocity_feeding", S::velocity_feeding},
                                  {"contact_history", S::history_feeding},
                                  {"force_evaluations_per_step", S::force_evaluations_per_step}};
      },
      make_integrator(scene.integrator.scheme));
  return manifest;
}

nlohmann::ordered_json previous_resumes(const std::filesystem::path& run_json) {
  std::ifstream in(run_json);
  if (!in) return nlohmann::ordered_json::array();
  try {
    const auto j = nlohmann::ordered_json::parse(in);
    if (j.contains("resumes")) return j["resumes"];
  } catch (const std::exception&) {
  }
  return nlohmann::ordered_json::array();
}

RunStatus run_status_of(const SimulationReport& report) {
  if (report.fault) return RunStatus::failed;
  return report.interrupted ? RunStatus::interrupted : RunStatus::completed;
}

void record_outcome(nlohmann::ordered_json& manifest, const Scene& scene, const SimulationReport& report,
                    std::uint64_t last_checkpoint_step, const std::string& resume_command) {
  manifest["status"] = to_string(run_status_of(report));
  manifest["steps"] = report.steps;
  manifest["simulated_time"] = static_cast<double>(report.steps) * scene.integrator.dt;
  manifest["frames"] = report.frames;
  manifest["force_evaluations"] = report.force_evaluations;
  manifest["grain_sorts_this_session"] = report.grain_sorts;  // run.sort_every
  manifest["wall_seconds"] = report.wall_seconds;
  manifest["grain_steps_per_second"] = report.grain_steps_per_second;
  const OverlapRecord& o = report.largest_overlap;
  if (o.fraction > 0)
    manifest["largest_overlap"] = {{"fraction_of_radius", o.fraction},
                                   {"grain", o.grain},
                                   {"partner", o.partner},
                                   {"time", o.time},
                                   {"fault_fraction", scene.contact.overlap_fault_fraction}};
  else
    manifest["largest_overlap"] = {{"fraction_of_radius", nullptr},
                                   {"below", 0.5 * scene.contact.overlap_fault_fraction},
                                   {"fault_fraction", scene.contact.overlap_fault_fraction}};
  if (report.fault)
    manifest["fault"] = {{"step", report.fault->step},       {"time", report.fault->time},
                         {"grain", report.fault->grain},     {"partner", report.fault->partner},
                         {"diagnostic", report.fault->what}, {"last_checkpoint_step", last_checkpoint_step}};
  if (report.interrupted) manifest["resume_command"] = resume_command;
}

}  // namespace drumdem
