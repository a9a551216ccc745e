#include "app/run_command.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "drumdem/version.hpp"
#include "integrators/integrators.hpp"
#include "integrators/simulation.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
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
  RunOutput(const std::filesystem::path& dir, std::size_t grains, bool quiet, bool paraview)
      : writer_(dir, paraview),
        directory_(dir),
        grains_(grains),
        quiet_(quiet),
        started_(clock::now()),
        last_index_(started_),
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
                 100.0 * static_cast<double>(step) / static_cast<double>(total), rate * static_cast<double>(grains_),
                 eta);
    reported_ = true;
  }

  void finish() {
    writer_.write_indexes();
    if (reported_) std::fprintf(stderr, "\n");
  }

  void keep_scene(std::string toml, std::string origin, std::vector<std::string> overrides, std::string scheme) {
    pending_.scene_toml = std::move(toml);
    pending_.scene_origin = std::move(origin);
    pending_.overrides = std::move(overrides);
    pending_.scheme = std::move(scheme);
  }
  void adopt_frames(const std::vector<double>& times) { writer_.adopt(times); }

  // The frame index is rewritten with each checkpoint, so a crash leaves both consistent.
  void checkpoint(const LoopState& state) override {
    writer_.write_indexes();
    last_index_ = clock::now();
    pending_.step = state.step;
    pending_.time = state.time;
    pending_.frames_written = state.frames_written;
    pending_.force_evaluations = state.force_evaluations;
    pending_.wall_seconds = state.wall_seconds;
    pending_.energy_bound = state.energy_bound;
    pending_.grains = state.grains;
    pending_.carried = state.carried;
    write_checkpoint(checkpoint_path(directory_), pending_);
    last_checkpoint_step_ = state.step;
  }
  std::uint64_t last_checkpoint_step() const { return last_checkpoint_step_; }
  const FrameWriter& writer() const { return writer_; }

 private:
  using clock = std::chrono::steady_clock;
  FrameWriter writer_;
  std::filesystem::path directory_;
  Checkpoint pending_;
  std::uint64_t last_checkpoint_step_ = 0;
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

namespace {

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError("cannot open scene file '" + file.string() + "'");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (const auto& o : texts) out.push_back(parse_override(o));
  return out;
}

// Every scene value as "key" -> text, explicit grains included, for naming what changed.
void flatten(const nlohmann::ordered_json& j, const std::string& prefix, std::map<std::string, std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      flatten(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
  } else {
    out[prefix] = j.dump();
  }
}

std::map<std::string, std::string> scene_values(const Scene& scene) {
  std::map<std::string, std::string> values;
  flatten(scene_to_json(scene), "", values);
  for (std::size_t i = 0; i < scene.grains.size(); ++i) {
    const ExplicitGrain& g = scene.grains[i];
    const std::string key = "grains[" + std::to_string(i) + "].";
    const std::pair<const char*, double> fields[] = {
        {"x", g.x},         {"y", g.y},           {"vx", g.vx},     {"vy", g.vy},
        {"omega", g.omega}, {"radius", g.radius}, {"mass", g.mass}, {"inertia_factor", g.inertia_factor}};
    for (const auto& [name, value] : fields) values[key + name] = exact_text(value);
  }
  return values;
}

// Keys a resume may change: they do not alter the trajectory up to the checkpoint.
bool may_change_on_resume(const std::string& key) {
  return key == "run.duration" || key == "run.checkpoint_every" || key == "run.transient";
}

std::string scene_changes(const Scene& before, const Scene& now) {
  const auto a = scene_values(before), b = scene_values(now);
  std::string changes;
  auto add = [&](const std::string& key, const std::string& was, const std::string& is) {
    if (may_change_on_resume(key)) return;
    if (!changes.empty()) changes += "; ";
    changes += key + " is " + is + " now, " + was + " in the checkpoint";
  };
  for (const auto& [key, value] : a) {
    const auto it = b.find(key);
    if (it == b.end())
      add(key, value, "absent");
    else if (it->second != value)
      add(key, value, it->second);
  }
  for (const auto& [key, value] : b)
    if (!a.count(key)) add(key, "absent", value);
  return changes;
}

nlohmann::ordered_json base_manifest(const Scene& scene, const Grains& grains, const DerivedValues& derived,
                                     const std::string& scene_file, const std::vector<std::string>& overrides) {
  nlohmann::ordered_json manifest;
  manifest["drumdem_version"] = version;
  manifest["status"] = "running";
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
  manifest["active_effects"] = active_effects(scene);
  manifest["achieved_restitution"] = achieved_restitution(scene);
  std::visit(
      [&](const auto& scheme) {
        using S = std::decay_t<decltype(scheme)>;
        manifest["integrator"] = {{"scheme", S::name},
                                  {"velocity_feeding", S::velocity_feeding},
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

void on_stop_signal(int signal) {
  request_stop();
  std::signal(signal, SIG_DFL);  // a second Ctrl-C stops at once
}

}  // namespace

void install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int run_command(const RunOptions& options) {
  // Everything that can be refused is checked before the first file is written.
  const bool resuming = !options.resume.empty();
  if (resuming && !options.out.empty() && options.out != options.resume)
    throw SceneError("--resume " + options.resume.string() + " continues the run in place; drop --out " +
                     options.out.string());
  if (!resuming && options.scene.empty()) throw SceneError("run: give a scene file, or --resume DIR");
  if (!resuming && options.out.empty()) throw SceneError("run: --out DIR is required (or --resume DIR)");
  const std::filesystem::path out = resuming ? options.resume : options.out;

  std::string scene_text, scene_origin;
  std::vector<std::string> scene_overrides;
  Scene scene;
  Grains grains;
  std::optional<Checkpoint> checkpoint;
  if (resuming) {
    try {
      checkpoint = read_checkpoint(checkpoint_path(out));
    } catch (const CheckpointError& e) {
      throw SceneError(std::string("--resume: ") + e.what());
    }
    const Scene stored = load_scene_from_string(checkpoint->scene_toml, parse_overrides(checkpoint->overrides),
                                                checkpoint->scene_origin);
    if (options.scene.empty()) {
      scene_text = checkpoint->scene_toml;
      scene_origin = checkpoint->scene_origin;
      scene_overrides = checkpoint->overrides;
      scene_overrides.insert(scene_overrides.end(), options.overrides.begin(), options.overrides.end());
    } else {
      scene_text = read_text(options.scene);
      scene_origin = options.scene.string();
      scene_overrides = options.overrides;
    }
    scene = load_scene_from_string(scene_text, parse_overrides(scene_overrides), scene_origin);
    const std::string changes = scene_changes(stored, scene);
    if (!changes.empty())
      throw SceneError("--resume " + out.string() + ": the scene differs from the checkpoint's: " + changes +
                       "; resume with the scene the run started with (only run.duration, run.transient and "
                       "run.checkpoint_every may change), or start a new run elsewhere");
    if (checkpoint->step > total_steps(scene))
      throw SceneError("--resume: run.duration = " + exact_text(scene.run.duration) +
                       " s ends before the checkpoint (t = " + exact_text(checkpoint->time) +
                       " s); allowed: >= " + exact_text(checkpoint->time));
    grains = checkpoint->grains;
  } else {
    scene_text = read_text(options.scene);
    scene_origin = options.scene.string();
    scene_overrides = options.overrides;
    scene = load_scene_from_string(scene_text, parse_overrides(scene_overrides), scene_origin);
    try {
      make_integrator(scene.integrator.scheme);
    } catch (const SceneError& e) {
      throw SceneError(scene_origin + ": " + e.what());
    }
    grains = starting_grains(scene);
  }
  const DerivedValues derived = derive(scene, grains);
  if (derived.steps_per_collision < min_steps_per_collision && !options.allow_coarse_dt) {
    std::ostringstream s;
    s.precision(4);
    s << "integrator.dt = " << scene.integrator.dt
      << " s resolves the shortest collision (t_c = " << derived.grain_grain.collision_time() << " s) in only "
      << derived.steps_per_collision << " steps; allowed: at least " << min_steps_per_collision
      << " (integrator.dt <= " << derived.grain_grain.collision_time() / min_steps_per_collision
      << " s), or pass --allow-coarse-dt to run anyway";
    throw SceneError(s.str());
  }
  if (!resuming && (std::filesystem::exists(out / "run.json") || std::filesystem::exists(out / "frames"))) {
    if (!options.force)
      throw SceneError("output directory " + out.string() +
                       " already holds a run; choose another --out, pass --force to replace it, or --resume " +
                       out.string() + " to continue it");
    std::filesystem::remove_all(out / "frames");
    for (const char* f : {"frames.pvd", "run.json", "snapshot.png", "checkpoint.bin"}) std::filesystem::remove(out / f);
  }
  std::filesystem::create_directories(out);

  nlohmann::ordered_json manifest = base_manifest(scene, grains, derived, scene_origin, scene_overrides);
  nlohmann::ordered_json resumes = resuming ? previous_resumes(out / "run.json") : nlohmann::ordered_json::array();
  if (resuming) resumes.push_back({{"from_step", checkpoint->step}, {"from_time", checkpoint->time}});
  if (!resumes.empty()) manifest["resumes"] = resumes;
  write_file_atomically(out / "run.json", manifest.dump(2) + "\n");

  if (!options.quiet)
    std::fprintf(stderr, "drumdem run: %s%s, %zu grains, %s, dt = %g s (%.1f steps per collision), %g s simulated\n",
                 resuming ? "resuming " : "", scene.name.c_str(), grains.size(), scene.integrator.scheme.c_str(),
                 scene.integrator.dt, derived.steps_per_collision, scene.run.duration);
  RunOutput output(out, grains.size(), options.quiet, options.paraview);
  output.keep_scene(scene_text, scene_origin, scene_overrides, scene.integrator.scheme);
  std::optional<ResumeState> resume_state;
  if (resuming) {
    std::vector<double> times;
    for (int k = 0; k < checkpoint->frames_written; ++k)
      times.push_back(k == 0 ? 0.0 : static_cast<double>(step_of_frame(scene, k)) * scene.integrator.dt);
    output.adopt_frames(times);
    resume_state = ResumeState{checkpoint->step,         checkpoint->frames_written, checkpoint->force_evaluations,
                               checkpoint->wall_seconds, checkpoint->energy_bound,   checkpoint->carried};
  }
  const SimulationReport report = simulate(scene, grains, output, resume_state ? &*resume_state : nullptr);
  output.finish();

  manifest["status"] = report.fault ? "failed" : report.interrupted ? "interrupted" : "completed";
  manifest["steps"] = report.steps;
  manifest["simulated_time"] = static_cast<double>(report.steps) * scene.integrator.dt;
  manifest["frames"] = report.frames;
  manifest["force_evaluations"] = report.force_evaluations;
  manifest["wall_seconds"] = report.wall_seconds;
  manifest["grain_steps_per_second"] = report.grain_steps_per_second;
  if (report.fault)
    manifest["fault"] = {{"step", report.fault->step},       {"time", report.fault->time},
                         {"grain", report.fault->grain},     {"partner", report.fault->partner},
                         {"diagnostic", report.fault->what}, {"last_checkpoint_step", output.last_checkpoint_step()}};
  const std::string resume_command = "drumdem run --resume " + out.string();
  if (report.interrupted) manifest["resume_command"] = resume_command;
  write_file_atomically(out / "run.json", manifest.dump(2) + "\n");

  if (report.fault) {
    std::fprintf(stderr,
                 "drumdem run: numerical fault at %s\n  frames written before it (%d) are intact in %s; the last good "
                 "checkpoint (step %llu) is %s\n",
                 report.fault->what.c_str(), report.frames, (out / "frames").c_str(),
                 static_cast<unsigned long long>(output.last_checkpoint_step()), checkpoint_path(out).c_str());
    return exit_fault;
  }
  if (report.interrupted) {
    std::fprintf(stderr, "drumdem run: interrupted at step %llu (t = %g s); checkpoint written; continue with: %s\n",
                 static_cast<unsigned long long>(report.steps), static_cast<double>(report.steps) * scene.integrator.dt,
                 resume_command.c_str());
    return exit_interrupted;
  }
  if (options.snapshot && scene.drum) {
    std::ostringstream title;
    title << scene.name << ", t = " << manifest["simulated_time"].get<double>() << " s, " << grains.size()
          << " grains, " << scene.drum->rpm << " rpm";
    try {
      snapshot_figure(output.writer().last_frame_csv(), out / "snapshot.png", scene.drum->radius, title.str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "drumdem run: warning: no snapshot: %s\n", e.what());
    }
  }
  if (!options.quiet)
    std::fprintf(stderr, "drumdem run: %llu steps in %.2f s wall (%.3g grain-steps/s); %d frames in %s\n",
                 static_cast<unsigned long long>(report.steps), report.wall_seconds, report.grain_steps_per_second,
                 report.frames, out.c_str());
  return exit_ok;
}

}  // namespace drumdem
