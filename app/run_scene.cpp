#include "app/run_scene.hpp"
#include "core/grain_order.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "app/resume.hpp"
#include "app/run_manifest.hpp"
#include "app/run_output.hpp"
#include "app/scene_input.hpp"
#include "integrators/integrators.hpp"
#include "integrators/settling.hpp"
#include "integrators/stability.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "physics/parallel.hpp"
#include "scene/derived.hpp"
#include "scene/initial_state.hpp"
#include "studies/gnuplot.hpp"

namespace drumdem {

namespace {

void refuse_coarse_dt(const Scene& scene, const DerivedValues& derived) {
  std::ostringstream s;
  s.precision(4);
  s << "integrator.dt = " << scene.integrator.dt
    << " s resolves the shortest collision (t_c = " << derived.grain_grain.collision_time() << " s) in only "
    << derived.steps_per_collision << " steps; allowed: at least " << min_steps_per_collision
    << " (integrator.dt <= " << derived.grain_grain.collision_time() / min_steps_per_collision
    << " s), or pass --allow-coarse-dt to run anyway";
  throw SceneError(s.str());
}

void draw_snapshot(const Scene& scene, const RunOutput& output, const RunResult& result) {
  std::ostringstream title;
  title << scene.name << ", t = " << result.simulated_time() << " s, " << result.grains << " grains, "
        << scene.drum->rpm << " rpm";
  try {
    const double mean_radius = scene.fill ? scene.fill->radius : scene.max_radius();
    snapshot_figure(output.writer().last_frame(), result.directory / "snapshot.png", scene.drum->radius, mean_radius,
                    title.str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drumdem run: warning: no snapshot: %s\n", e.what());
  }
}

}  // namespace

RunResult run_scene(const RunOptions& options) {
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
    ResumePoint from = resume_point(out, options.scene, options.overrides);
    scene_text = std::move(from.scene_text);
    scene_origin = std::move(from.scene_origin);
    scene_overrides = std::move(from.overrides);
    scene = std::move(from.scene);
    checkpoint = std::move(from.checkpoint);
    grains = checkpoint->grains;
  } else {
    scene_text = read_scene_text(options.scene);
    scene_origin = options.scene.string();
    scene_overrides = options.overrides;
    scene = load_scene_from_string(scene_text, parse_overrides(scene_overrides), scene_origin);
    try {
      make_integrator(scene.integrator.scheme);
    } catch (const SceneError& e) {
      throw SceneError(scene_origin + ": " + e.what());
    }
    grains = initial_grains(scene);
  }
  // A run stopped while its fill was settling settles again from the start: settling is
  // deterministic, so the resumed run is the straight run, and is never shortened.
  const bool settle_first = !resuming || checkpoint->settling_pending;
  const bool continuing = resuming && !checkpoint->settling_pending;
  // Masses only: the same before and after settling; in id order, as a fresh run has them (a
  // checkpoint holds the grains in the order the run kept them).
  Grains copy;
  const Grains& id_ordered = in_id_order(grains, copy);
  const DerivedValues derived = derive(scene, id_ordered);
  if (derived.steps_per_collision < min_steps_per_collision && !options.allow_coarse_dt)
    refuse_coarse_dt(scene, derived);
  if (!options.allow_coarse_dt) refuse_unstable_contact_springs(scene, id_ordered);
  if (!resuming && (std::filesystem::exists(out / "run.json") || std::filesystem::exists(out / "frames"))) {
    if (!options.force)
      throw SceneError("output directory " + out.string() +
                       " already holds a run; choose another --out, pass --force to replace it, or --resume " +
                       out.string() + " to continue it");
    std::filesystem::remove_all(out / "frames");
    for (const char* f : {"frames.pvd", "run.json", "snapshot.png", "checkpoint.bin"}) std::filesystem::remove(out / f);
  }
  nlohmann::ordered_json resumes = resuming ? previous_resumes(out / "run.json") : nlohmann::ordered_json::array();
  if (resuming && checkpoint->settling_pending)
    resumes.push_back({{"from_step", 0}, {"from_time", 0.0}, {"from_stage", "settling, redone from its start"}});
  else if (resuming)
    resumes.push_back({{"from_step", checkpoint->step}, {"from_time", checkpoint->time}});

  RunResult result;
  // Threads change the wall time only: every sum has one order whatever their number.
  result.threads = options.threads.value_or(scene.run.threads.value_or(available_cores()));
  use_threads(result.threads);
  result.directory = out;
  result.grains = grains.size();
  result.dt = scene.integrator.dt;
  result.scheme = scene.integrator.scheme;
  result.resume_command = "drumdem run --resume " + out.string();
  if (settle_first) {
    try {
      grains = settled(scene, grains);
    } catch (const SettlingInterrupted& e) {
      // Keep what a resume needs: the scene and the unsettled fill (grains still holds it).
      std::filesystem::create_directories(out);
      Checkpoint pending;
      pending.scene_toml = scene_text;
      pending.scene_origin = scene_origin;
      pending.overrides = scene_overrides;
      pending.scheme = scene.integrator.scheme;
      pending.grains = grains;
      pending.settling_pending = true;
      write_checkpoint(checkpoint_path(out), pending);
      nlohmann::ordered_json manifest = base_manifest(scene, grains, derived, scene_origin, scene_overrides);
      if (!resumes.empty()) manifest["resumes"] = resumes;
      result.report.interrupted = true;
      record_outcome(manifest, scene, result.report, 0, result.resume_command);
      manifest["interrupted_during"] = std::string("settling (fill.settle): ") + e.what();
      write_file_atomically(out / "run.json", manifest.dump(2) + "\n");
      result.status = RunStatus::interrupted;
      result.interrupted_while_settling = true;
      return result;
    }
  }
  std::filesystem::create_directories(out);

  nlohmann::ordered_json manifest = base_manifest(scene, grains, derived, scene_origin, scene_overrides);
  if (!resumes.empty()) manifest["resumes"] = resumes;
  manifest["threads"] = result.threads;
  write_file_atomically(out / "run.json", manifest.dump(2) + "\n");

  if (!options.quiet)
    std::fprintf(stderr, "drumdem run: %s%s, %zu grains, %s, dt = %g s (%.1f steps per collision), %g s simulated\n",
                 continuing ? "resuming " : "", scene.name.c_str(), grains.size(), scene.integrator.scheme.c_str(),
                 scene.integrator.dt, derived.steps_per_collision, scene.run.duration);
  RunOutput output(out, grains.size(), options.quiet, scene.run.frame_format, options.paraview);
  output.keep_scene(scene_text, scene_origin, scene_overrides, scene.integrator.scheme);
  std::optional<ResumeState> resume_state;
  if (continuing) {
    std::vector<double> times;
    for (int k = 0; k < checkpoint->frames_written; ++k)
      times.push_back(k == 0 ? 0.0 : static_cast<double>(step_of_frame(scene, k)) * scene.integrator.dt);
    output.adopt_frames(times);
    resume_state = ResumeState{checkpoint->step,         checkpoint->frames_written, checkpoint->force_evaluations,
                               checkpoint->wall_seconds, checkpoint->energy_bound,   checkpoint->carried,
                               checkpoint->history,      checkpoint->largest_overlap};
  }

  try {
    result.report = simulate(scene, grains, output, resume_state ? &*resume_state : nullptr);
    output.finish();
  } catch (const WriteError& e) {
    // The disk filled up, or the directory stopped taking files: the last checkpoint that was
    // written is complete (written atomically), and a resume continues from it once it can write.
    result.last_checkpoint_step = output.last_checkpoint_step();
    result.write_error = e.what();
    result.status = RunStatus::failed;
    result.report.steps = result.last_checkpoint_step;
    result.report.frames = output.writer().frames_written();
    record_outcome(manifest, scene, result.report, result.last_checkpoint_step, result.resume_command);
    manifest["status"] = to_string(RunStatus::failed);
    manifest["write_failure"] = {{"error", e.what()}, {"last_checkpoint_step", result.last_checkpoint_step}};
    manifest["resume_command"] = result.resume_command;
    const std::string text = manifest.dump(2) + "\n";
    try {
      write_file_atomically(out / "run.json", text);
    } catch (const WriteError&) {
      result.write_error_unrecorded = !overwrite_in_place(out / "run.json", text);
    }
    return result;
  }
  result.last_checkpoint_step = output.last_checkpoint_step();
  result.status = run_status_of(result.report);
  if (continuing) manifest["resumes"].back()["time_loop_from_step"] = result.report.started_at_step;

  record_outcome(manifest, scene, result.report, result.last_checkpoint_step, result.resume_command);
  write_file_atomically(out / "run.json", manifest.dump(2) + "\n");
  if (result.status == RunStatus::completed && options.snapshot && scene.drum) draw_snapshot(scene, output, result);
  return result;
}

std::optional<RunResult> recorded_run(const std::filesystem::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    const auto status = parse_run_status(j.at("status").get<std::string>());
    if (!status) return std::nullopt;
    RunResult r;
    r.status = *status;
    r.directory = dir;
    // Only the status decides what a study does with the run; the figures are best effort.
    r.grains = j.value("grains", std::size_t{0});
    if (j.contains("scene") && j["scene"].contains("integrator")) {
      r.dt = j["scene"]["integrator"].value("dt", 0.0);
      r.scheme = j["scene"]["integrator"].value("scheme", std::string());
    }
    r.report.steps = j.value("steps", std::uint64_t{0});
    r.report.frames = j.value("frames", 0);
    r.report.force_evaluations = j.value("force_evaluations", std::uint64_t{0});
    r.report.wall_seconds = j.value("wall_seconds", 0.0);
    r.report.grain_steps_per_second = j.value("grain_steps_per_second", 0.0);
    r.report.interrupted = *status == RunStatus::interrupted;
    if (j.contains("fault")) {
      StepFault f;
      f.step = j["fault"].value("step", std::uint64_t{0});
      f.time = j["fault"].value("time", 0.0);
      f.grain = j["fault"].value("grain", -1);
      f.partner = j["fault"].value("partner", -1);
      f.what = j["fault"].value("diagnostic", std::string("numerical fault"));
      r.report.fault = f;
      r.last_checkpoint_step = j["fault"].value("last_checkpoint_step", std::uint64_t{0});
    }
    if (j.contains("write_failure")) {
      r.write_error = j["write_failure"].value("error", std::string("a write failed"));
      r.last_checkpoint_step = j["write_failure"].value("last_checkpoint_step", std::uint64_t{0});
    }
    if (j.contains("resume_command")) r.resume_command = j["resume_command"].get<std::string>();
    r.interrupted_while_settling = j.contains("interrupted_during");
    return r;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace drumdem
