#include "app/run_command.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "drumdem/version.hpp"
#include "integrators/integrators.hpp"
#include "integrators/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/frame_writer.hpp"
#include "physics/kernel_factory.hpp"
#include "scene/derived.hpp"
#include "scene/initial_state.hpp"
#include "scene/scene_json.hpp"
#include "studies/gnuplot.hpp"
#include "verification/two_grain_collision.hpp"

namespace drumdem {

namespace {

constexpr double min_steps_per_collision = 10.0;

class RunOutput : public SimulationObserver {
 public:
  RunOutput(const std::filesystem::path& dir, std::size_t grains, bool quiet)
      : writer_(dir), grains_(grains), quiet_(quiet), started_(clock::now()), last_index_(started_),
        last_report_(started_) {}

  void frame(const Grains& g, int frame, double time) override {
    writer_.write(g, frame, time);
    // index.csv and frames.pvd are rewritten at most once a second, and always at the end.
    if (clock::now() - last_index_ > std::chrono::seconds(1)) {
      writer_.write_indexes();
      last_index_ = clock::now();
    }
  }

  void progress(double time, std::uint64_t step, std::uint64_t total) override {
    const auto now = clock::now();
    if (quiet_ || now - last_report_ < std::chrono::seconds(2)) return;
    last_report_ = now;
    const double elapsed = std::chrono::duration<double>(now - started_).count();
    const double rate = static_cast<double>(step) / elapsed;
    const double eta = static_cast<double>(total - step) / rate;
    std::fprintf(stderr, "\r  t = %.4g s  step %llu/%llu (%.1f%%)  %.3g grain-steps/s  ETA %.0f s   ", time,
                 static_cast<unsigned long long>(step), static_cast<unsigned long long>(total),
                 100.0 * static_cast<double>(step) / static_cast<double>(total),
                 rate * static_cast<double>(grains_), eta);
    reported_ = true;
  }

  void finish() {
    writer_.write_indexes();
    if (reported_) std::fprintf(stderr, "\n");
  }
  const FrameWriter& writer() const { return writer_; }

 private:
  using clock = std::chrono::steady_clock;
  FrameWriter writer_;
  std::size_t grains_;
  bool quiet_;
  bool reported_ = false;
  clock::time_point started_, last_index_, last_report_;
};

nlohmann::ordered_json contact_json(const LinearContact& c) {
  return {{"effective_mass", c.effective_mass},
          {"eta", c.eta},
          {"collision_time", c.collision_time()},
          {"restitution_closed_form", c.restitution()}};
}

// The restitution the scene's integrator and dt actually give on an isolated head-on
// collision of two grains of the scene's reference mass and radius with the scene's contact
// parameters (no friction, no cohesion), over four contact-onset phases within a step.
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

}  // namespace

int run_command(const RunOptions& options) {
  // Everything that can be refused is checked before the first file is written.
  std::vector<Override> overrides;
  for (const auto& o : options.overrides) overrides.push_back(parse_override(o));
  const Scene scene = load_scene(options.scene, overrides);
  const AnyIntegrator integrator = make_integrator(scene.integrator.scheme);
  Grains grains = starting_grains(scene);
  const DerivedValues derived = derive(scene, grains);
  if (derived.steps_per_collision < min_steps_per_collision && !options.allow_coarse_dt) {
    std::ostringstream s;
    s.precision(4);
    s << "integrator.dt = " << scene.integrator.dt << " s resolves the shortest collision (t_c = "
      << derived.grain_grain.collision_time() << " s) in only " << derived.steps_per_collision
      << " steps; allowed: at least " << min_steps_per_collision << " (integrator.dt <= "
      << derived.grain_grain.collision_time() / min_steps_per_collision
      << " s), or pass --allow-coarse-dt to run anyway";
    throw SceneError(s.str());
  }
  if (std::filesystem::exists(options.out / "run.json") || std::filesystem::exists(options.out / "frames")) {
    if (!options.force)
      throw SceneError("output directory " + options.out.string() +
                       " already holds a run; choose another --out or pass --force to replace it");
    std::filesystem::remove_all(options.out / "frames");
    std::filesystem::remove(options.out / "frames.pvd");
    std::filesystem::remove(options.out / "run.json");
    std::filesystem::remove(options.out / "snapshot.png");
  }
  std::filesystem::create_directories(options.out);

  nlohmann::ordered_json manifest;
  manifest["drumdem_version"] = version;
  manifest["status"] = "running";
  manifest["scene_file"] = options.scene.string();
  manifest["overrides"] = options.overrides;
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
  manifest["active_effects"] = active_effects(scene);
  manifest["achieved_restitution"] = achieved_restitution(scene);
  std::visit(
      [&](const auto& scheme) {
        using S = std::decay_t<decltype(scheme)>;
        manifest["integrator"] = {{"scheme", S::name},
                                  {"velocity_feeding", S::velocity_feeding},
                                  {"force_evaluations_per_step", S::force_evaluations_per_step}};
      },
      integrator);
  write_file_atomically(options.out / "run.json", manifest.dump(2) + "\n");

  if (!options.quiet)
    std::fprintf(stderr, "drumdem run: %s, %zu grains, %s, dt = %g s (%.1f steps per collision), %g s simulated\n",
                 scene.name.c_str(), grains.size(), scene.integrator.scheme.c_str(), scene.integrator.dt,
                 derived.steps_per_collision, scene.run.duration);
  RunOutput output(options.out, grains.size(), options.quiet);
  const SimulationReport report = simulate(scene, grains, output);
  output.finish();

  manifest["status"] = report.fault ? "failed" : "completed";
  manifest["steps"] = report.steps;
  manifest["simulated_time"] = static_cast<double>(report.steps) * scene.integrator.dt;
  manifest["frames"] = report.frames;
  manifest["force_evaluations"] = report.force_evaluations;
  manifest["wall_seconds"] = report.wall_seconds;
  manifest["grain_steps_per_second"] = report.grain_steps_per_second;
  if (report.fault)
    manifest["fault"] = {{"step", report.fault->step},
                         {"time", report.fault->time},
                         {"grain", report.fault->grain},
                         {"partner", report.fault->partner},
                         {"diagnostic", report.fault->what}};
  write_file_atomically(options.out / "run.json", manifest.dump(2) + "\n");

  if (report.fault) {
    std::fprintf(stderr, "drumdem run: numerical fault at %s\n  frames written before it (%d) are intact in %s\n",
                 report.fault->what.c_str(), report.frames, (options.out / "frames").c_str());
    return 3;
  }
  if (options.snapshot && scene.drum) {
    std::ostringstream title;
    title << scene.name << ", t = " << manifest["simulated_time"].get<double>() << " s, "
          << grains.size() << " grains, " << scene.drum->rpm << " rpm";
    try {
      snapshot_figure(output.writer().last_frame_csv(), options.out / "snapshot.png", scene.drum->radius, title.str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drumdem run: warning: no snapshot: %s\n", e.what());
    }
  }
  if (!options.quiet)
    std::fprintf(stderr, "drumdem run: %llu steps in %.2f s wall (%.3g grain-steps/s); %d frames in %s\n",
                 static_cast<unsigned long long>(report.steps), report.wall_seconds, report.grain_steps_per_second,
                 report.frames, options.out.c_str());
  return 0;
}

}  // namespace drumdem
