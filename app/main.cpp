// drumdem: 2D DEM of granular flow in a rotating drum, with measured accuracy.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>

#include "app/analyse_command.hpp"
#include "app/point_process.hpp"
#include "app/run_command.hpp"
#include "app/study_command.hpp"
#include "app/verify_command.hpp"
#include "drumdem/version.hpp"
#include "physics/parallel.hpp"
#include "scene/scene.hpp"
#include "studies/study_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{"drumdem: 2D discrete-element simulation of a rotating drum, with measured accuracy"};
  app.set_version_flag("--version", drumdem::version);
  app.require_subcommand(1);

  drumdem::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Simulate a scene; writes frames, ParaView files, run.json, snapshot.png");
  run_cmd->add_option("scene", run.scene, "Scene file (TOML); with --resume, checked against the checkpoint's")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run.out, "Output directory (required unless --resume)");
  run_cmd->add_option("--resume", run.resume, "Continue the run in DIR from its last checkpoint, bit for bit")
      ->check(CLI::ExistingDirectory);
  run_cmd->add_option("--set", run.overrides, "Override a scene key: section.key=value (repeatable)");
  run_cmd->add_flag("--force", run.force, "Replace a run already in the output directory");
  run_cmd->add_flag("--allow-coarse-dt", run.allow_coarse_dt, "Run even if dt resolves a collision in < 10 steps");
  run_cmd->add_flag(
      "--no-snapshot", [&](std::int64_t) { run.snapshot = false; }, "Do not draw snapshot.png");
  run_cmd->add_flag("--quiet", run.quiet, "No progress on stderr");
  run_cmd->add_flag(
      "--no-paraview", [&](std::int64_t) { run.paraview = false; }, "CSV frames only (no .vtp, no frames.pvd)");
  std::string frame_format;
  run_cmd
      ->add_option("--frame-format", frame_format,
                   "Frames as csv (the default) or vtk (binary .vtp, for large runs): --set run.frame_format=...")
      ->check(CLI::IsMember({"csv", "vtk"}));
  run_cmd->add_option("--threads", run.threads, "Threads of the kernel (default: run.threads, else every core)")
      ->check(CLI::Range(1, 1024));
  bool as_study_point = false;  // set by `drumdem study` for the runs it starts (app/point_process.hpp)
  run_cmd->add_flag("--as-study-point", as_study_point)->group("");

  drumdem::VerifyOptions verify;
  auto* verify_cmd = app.add_subcommand(
      "verify",
      "Run the verification catalogue; writes verify.json and report.md with figures; exits 1 on any failure");
  verify_cmd->add_option("--out", verify.out, "Report directory (default: runs/verify)");
  verify_cmd->add_flag("--quick", verify.quick, "Fewer restitutions, phases and collisions (a few seconds)");
  verify_cmd->add_option("--write-golden", verify.write_golden,
                         "Also write the accuracy regression golden file (tests/golden/verification.json)");

  drumdem::AnalyseOptions analyse;
  auto* analyse_cmd = app.add_subcommand(
      "analyse",
      "Measure a run (angles, velocity profile, flowing layer, plug flow, isoperimetric ratio, fluctuations) "
      "into measurements.json and figures; with --series, gather analysed runs and fit the Dury model");
  analyse_cmd->add_option("run", analyse.runs, "Run directory (several with --series)")
      ->required()
      ->check(CLI::ExistingDirectory);
  analyse_cmd->add_flag("--series", analyse.series,
                        "Gather already analysed runs into series.csv, series.json and figures");
  analyse_cmd->add_option("--skip", analyse.skip, "Seconds skipped at the start (default: the scene's run.transient)");
  analyse_cmd->add_option("--out", analyse.out, "Output directory (default: RUN/analysis)");

  drumdem::StudyOptions study;
  auto* study_cmd = app.add_subcommand(
      "study",
      "Run a study (a sweep of scene keys, with seeds, observables and tolerances): study.json, points.csv, "
      "report.md with work-precision and sensitivity figures, the recommended dt; resumable; spreads over mpirun "
      "ranks");
  study_cmd->add_option("study", study.study, "Study file (TOML), see studies/*.toml")
      ->required()
      ->check(CLI::ExistingFile);
  study_cmd
      ->add_option("--out", study.out, "Output directory (rerun the same command to continue an interrupted study)")
      ->required();
  study_cmd->add_option("--jobs", study.jobs, "Points run at once in each process (default 1)");
  study_cmd
      ->add_option("--threads", study.threads,
                   "Threads of each point's kernel (default: the cores shared between the --jobs points)")
      ->check(CLI::Range(1, 1024));
  study_cmd->add_flag("--select-dt", study.select_dt, "Print the largest dt within tolerance per scheme, and its cost");
  study_cmd->add_flag("--quiet", study.quiet, "No progress on stderr");
  study_cmd->add_flag("--plan", study.plan,
                      "Validate the study, list its points and their estimated cost; run nothing");
  study_cmd
      ->add_flag("--report-only", study.report_only,
                 "Write the report again from DIR/study.json (a finished study), or from the points finished so far "
                 "(an unfinished one: a partial report, the rest listed as pending); run no point")
      ->excludes("--plan");
  study_cmd
      ->add_flag("--remeasure", study.remeasure,
                 "Measure every finished run in DIR/points again with this build, then write the report; run no "
                 "point")
      ->excludes("--plan")
      ->excludes("--report-only");

  CLI11_PARSE(app, argc, argv);
  try {
    // A testing hook: the grain count from which loops run on threads (physics/parallel.hpp).
    if (const char* from = std::getenv("DRUMDEM_PARALLEL_GRAINS")) drumdem::parallel_grains = std::stoul(from);
    if (*run_cmd) {
      drumdem::install_stop_handlers();
      if (as_study_point) drumdem::become_study_point();
      if (!frame_format.empty()) run.overrides.push_back("run.frame_format=" + frame_format);
      return drumdem::run_command(run);
    }
    if (*verify_cmd) return drumdem::verify_command(verify);
    if (*analyse_cmd) return drumdem::analyse_command(analyse);
    if (*study_cmd) return drumdem::study_command(study);
  } catch (const drumdem::StudyError& e) {
    std::fprintf(stderr, "drumdem: error: %s\n", e.what());
    return 2;
  } catch (const drumdem::SceneError& e) {
    std::fprintf(stderr, "drumdem: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drumdem: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
