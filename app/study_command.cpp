#include "app/study_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/analyse_command.hpp"
#include "app/build_fingerprint.hpp"
#include "app/point_process.hpp"
#include "app/run_command.hpp"
#include "app/run_scene.hpp"
#include "drumdem/engine_fingerprint.hpp"
#include "drumdem/version.hpp"
#include "integrators/integrators.hpp"
#include "integrators/settling.hpp"
#include "integrators/simulation.hpp"
#include "io/atomic_file.hpp"
#include "physics/parallel.hpp"
#include "scene/scene.hpp"
#include "studies/point_status.hpp"
#include "studies/study_file.hpp"
#include "studies/study_report.hpp"
#include "verification/catalogue.hpp"

#ifdef DRUMDEM_WITH_MPI
#include <mpi.h>
#endif

namespace drumdem {

namespace {

// The ranks of an MPI launch, or one rank. MPI is initialised only when the process was
// started by an MPI launcher, so a plain `drumdem study` never touches the MPI runtime.
class Ranks {
 public:
  Ranks() {
#ifdef DRUMDEM_WITH_MPI
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK")) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      mpi_ = true;
    }
#endif
  }
  ~Ranks() {
#ifdef DRUMDEM_WITH_MPI
    if (mpi_) MPI_Finalize();
#endif
  }
  int rank() const { return rank_; }
  // One rank failed on its own: the others would wait for it forever.
  [[noreturn]] void abort_all(const std::string& why) const {
    std::fprintf(stderr, "drumdem study: rank %d: error: %s\n", rank_, why.c_str());
#ifdef DRUMDEM_WITH_MPI
    if (mpi_) MPI_Abort(MPI_COMM_WORLD, exit_failure);
#endif
    std::exit(exit_failure);
  }
  bool distributed() const { return mpi_ && size_ > 1; }
  int size() const { return size_; }

  // Every rank's strings, on rank 0 (others get an empty list).
  std::vector<std::string> gather(const std::vector<std::string>& mine) const {
    if (!mpi_) return mine;
#ifdef DRUMDEM_WITH_MPI
    std::string packed;
    for (const auto& s : mine) packed += s + '\0';
    int length = static_cast<int>(packed.size());
    std::vector<int> lengths(static_cast<std::size_t>(size_)), offsets(static_cast<std::size_t>(size_));
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      int total = 0;
      for (int r = 0; r < size_; ++r) offsets[r] = total, total += lengths[r];
      all.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(packed.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (std::size_t start = 0; start < all.size();) {
      const std::size_t end = all.find('\0', start);
      out.push_back(all.substr(start, end - start));
      start = end + 1;
    }
    return out;
#else
    return mine;
#endif
  }

  // True on every rank when any rank says true.
  bool any(bool mine) const {
#ifdef DRUMDEM_WITH_MPI
    if (mpi_) {
      int local = mine ? 1 : 0, global = 0;
      MPI_Allreduce(&local, &global, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      return global != 0;
    }
#endif
    return mine;
  }

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;
};

// Grain-steps times force evaluations: what a point costs, for spreading points over ranks.
// A grain-step's cost under the scene's friction law, relative to the slip-only law's: the
// thesis drum on one core (README, Throughput: 2.74e7, 2.24e7 and 1.60e7 grain-steps/s for
// slip-only, static friction, static friction with rolling resistance). Cohesion is not measured
// apart and counts as 1.
constexpr double static_friction_step_cost = 2.74 / 2.24;
constexpr double rolling_resistance_step_cost = 2.74 / 1.60;
double relative_step_cost(const Scene& scene) {
  if (scene.contact.friction_model != FrictionModel::cundall_strack) return 1.0;
  return scene.rolling.enabled() ? rolling_resistance_step_cost : static_friction_step_cost;
}

// A point's work, in grain-steps and in the slip-only grain-steps it costs as much time as.
struct PointCost {
  double grain_steps = 0;
  double slip_only_equivalent = 0;
  double grains = 0;
};

// A note when the points that run at once (at most `jobs` of `points`) hold more kernel threads in
// all than the machine has cores (threads on a point below parallel_grains do not count: it runs on
// one): they then take turns on the cores, and a thread that waits spins on a core another point
// needs. It names the --threads (with these jobs) or --jobs (with these threads) that fit, or both
// when neither alone does. Empty when they fit.
std::string oversubscription_note(int jobs, int threads, double largest_grains, std::size_t points) {
  const long long running = std::min<long long>(jobs, static_cast<long long>(std::max<std::size_t>(points, 1)));
  const long long per_point = largest_grains >= static_cast<double>(parallel_grains) ? threads : 1;
  const long long cores = available_cores();
  if (running * per_point <= cores) return "";
  std::string fits;
  if (running <= cores) fits = "--threads " + std::to_string(cores / running);
  if (per_point <= cores) fits += (fits.empty() ? "--jobs " : " or --jobs ") + std::to_string(cores / per_point);
  if (fits.empty()) fits = "--jobs " + std::to_string(cores) + " --threads 1";
  return "drumdem study: note: " + std::to_string(running) + " point(s) at once x " + std::to_string(per_point) +
         " thread(s) is " + std::to_string(running * per_point) + " kernel threads on " + std::to_string(cores) +
         " core(s): they will take turns on the cores, which costs wall time and changes no result; " + fits +
         " fits them, and OMP_WAIT_POLICY=PASSIVE keeps a waiting thread off the cores\n";
}

// How much faster than one thread --plan takes a run on `threads` to be, `jobs` runs sharing the
// machine's cores (threads beyond a run's share of them add nothing; a scene below
// parallel_grains runs on one thread whatever is asked).
double planned_thread_speedup(double grains, int threads, int jobs) {
  const int usable = std::min(threads, std::max(1, available_cores() / jobs));
  if (usable <= 1 || grains < static_cast<double>(parallel_grains)) return 1.0;
  return 1.0 + planning_gain_per_extra_thread * (usable - 1);
}

PointCost estimated_cost(const Study& study, const ParsedSceneFile& scene_file, const StudyPoint& point) {
  const Scene scene = scene_file.load(parse_overrides(study.run_overrides(point)));
  const double grains = scene.fill ? scene.fill->count : static_cast<double>(scene.grains.size());
  const double evaluations =
      std::visit([](const auto& s) { return double(std::decay_t<decltype(s)>::force_evaluations_per_step); },
                 make_integrator(scene.integrator.scheme));
  // Settling runs at t_c / settle_steps_per_collision whatever the run's dt (one evaluation a
  // step), with the slip-only law whatever the run's.
  const double collision_time = std::numbers::pi * std::sqrt(0.5 * scene.reference_mass() / scene.contact.stiffness);
  const double settle_steps = scene.fill ? scene.fill->settle / (collision_time / settle_steps_per_collision) : 0.0;
  const double run_steps = evaluations * scene.run.duration / scene.integrator.dt;
  return {grains * (run_steps + settle_steps), grains * (relative_step_cost(scene) * run_steps + settle_steps), grains};
}

// Longest point first, each to the rank with the least work so far: deterministic and balanced.
std::vector<int> assign_ranks(const std::vector<double>& cost, int ranks) {
  std::vector<std::pair<double, int>> costs;
  for (std::size_t k = 0; k < cost.size(); ++k) costs.emplace_back(cost[k], static_cast<int>(k));
  std::stable_sort(costs.begin(), costs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> load(static_cast<std::size_t>(ranks), 0.0);
  std::vector<int> owner(cost.size(), 0);
  for (const auto& [point_cost, index] : costs) {
    const auto r = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    owner[static_cast<std::size_t>(index)] = static_cast<int>(r);
    load[r] += point_cost;
  }
  return owner;
}

std::optional<nlohmann::json> read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// What makes a finished point's run reusable: the same scene file text, overrides and engine.
nlohmann::json point_identity(const Study& study, const StudyPoint& point) {
  std::ifstream in(study.scene, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  const std::vector<std::string> overrides = study.run_overrides(point);
  // The code is part of a result: a point run by another engine (its sources or the compiler's
  // flags: cmake/EngineFingerprint.cmake) is run again. A build that changed only the measurement
  // or the reports has the same engine: its runs are reused, and measured again (run_point).
  return {{"scene_text", text.str()},
          {"overrides", overrides},
          {"allow_coarse_dt", study.allow_coarse_dt},
          {"engine", engine_fingerprint}};
}

nlohmann::json profile_json(const RunMeasurements& m) {
  nlohmann::json depth = nlohmann::json::array(), velocity = nlohmann::json::array(),
                 uncertainty = nlohmann::json::array();
  for (std::size_t k = 0; k < m.profile.depth.size(); ++k) {
    depth.push_back(m.profile.depth[k] / m.drum_radius);
    velocity.push_back(m.profile.velocity[k]);
    uncertainty.push_back(m.profile.velocity_uncertainty[k] ? nlohmann::json(*m.profile.velocity_uncertainty[k])
                                                            : nlohmann::json(nullptr));
  }
  return {{"depth_over_R", depth}, {"velocity", velocity}, {"velocity_uncertainty", uncertainty}};
}

// What every point's result starts with: its place in the study and its swept settings.
nlohmann::json point_header(const StudyPoint& point) {
  nlohmann::json header = {
      {"index", point.index}, {"id", point.id}, {"seed", point.seed}, {"configuration", point.configuration}};
  for (const auto& [key, value] : point.settings) header["settings"][key] = value.label;
  return header;
}

// Whether a run folder's run.json is a run of this study's scene with these overrides.
bool ran_with(const std::optional<nlohmann::json>& manifest, const Study& study, const nlohmann::json& overrides) {
  return manifest && (*manifest)["overrides"] == overrides && (*manifest)["scene_file"] == study.scene.string();
}

// What a point's measurement records as made by: the version and the fingerprint of every
// source of this binary (cmake/EngineFingerprint.cmake), so that another build of the same commit
// with other uncommitted changes measures again.
std::string this_build() { return std::string(version) + " sources " + build_fingerprint; }

// Measures a point's completed run into its result: status, observables, uncertainties and
// profile. False when the study was stopped meanwhile (gnuplot interrupted with us: not a failure).
bool measure_point(const std::filesystem::path& run_dir, nlohmann::json& result) {
  try {
    const RunMeasurements m = measure_run(run_dir, -1, run_dir / "analysis", true);
    result["status"] = std::string(to_string(PointStatus::completed));
    result["measured_by"] = this_build();  // a later build of the same engine measures it again (run_point)
    result.erase("diagnostic");            // what an earlier measurement of the same run (--remeasure) said
    result.erase("retry");
    for (const auto& name : study_observables()) {
      if (name == "velocity_profile") continue;
      result["observables"][name] = m.measurements.value(name, nlohmann::ordered_json(nullptr));
      result["uncertainties"][name] = m.measurements.value(name + "_uncertainty", nlohmann::ordered_json(nullptr));
    }
    result["profile"] = profile_json(m);
  } catch (const std::exception& e) {
    if (stop_requested()) return false;
    result["status"] = std::string(to_string(PointStatus::analysis_failed));
    result["measured_by"] = this_build();
    result["diagnostic"] = e.what();
    for (const char* stale : {"observables", "uncertainties", "profile"}) result.erase(stale);
  }
  return true;
}

// Whether a point's result holds this build's measurement, or none is due (its run failed or was
// refused: nothing was measured).
bool measured_by_this_build(const nlohmann::json& done) {
  const std::string status = done.value("status", "");
  const bool measured =
      status == to_string(PointStatus::completed) || status == to_string(PointStatus::analysis_failed);
  return !measured || done.value("measured_by", "") == this_build();
}

// Runs (or resumes, or reuses) one point. Returns its result, or nothing when interrupted.
// run_setup: how this study runs its points ({ranks, jobs, threads}), recorded in the point.json
// of a run this process ran or resumed, so that a partial report can say how its wall times were
// made (a finished study's study.json says it for all of them).
std::optional<nlohmann::json> run_point(const Study& study, const StudyPoint& point, const std::filesystem::path& out,
                                        int threads, const nlohmann::json& run_setup, std::string& line) {
  const std::filesystem::path dir = out / "points" / point.id;
  const std::filesystem::path run_dir = dir / "run";
  const nlohmann::json identity = point_identity(study, point);
  // A point that failed for a cause outside it (killed, a full disk) is tried again; one measured
  // by another build of the same engine is measured again from its run (below: "run already done").
  if (auto done = read_json(dir / "point.json");
      done && (*done)["identity"] == identity && !done->value("retry", false) && measured_by_this_build(*done)) {
    line = "already done";
    return done;
  }
  nlohmann::json result = point_header(point);
  result["identity"] = identity;

  RunOptions run;
  run.scene = study.scene;
  run.out = run_dir;
  run.overrides = identity["overrides"].get<std::vector<std::string>>();
  run.force = true;
  run.allow_coarse_dt = study.allow_coarse_dt;
  run.quiet = true;
  run.paraview = false;
  run.threads = threads;
  const auto manifest = read_json(run_dir / "run.json");
  const bool same_run =
      ran_with(manifest, study, identity["overrides"]) && manifest->value("engine", "") == engine_fingerprint;
  const std::optional<RunResult> earlier = same_run ? recorded_run(run_dir) : std::nullopt;
  const bool completed = earlier && earlier->status == RunStatus::completed;
  const bool resumable = earlier && !completed && earlier->status != RunStatus::failed &&
                         std::filesystem::exists(run_dir / "checkpoint.bin");
  // The run goes on in a process of its own (app/point_process.hpp): a point killed there fails
  // alone, and the study records why.
  std::optional<RunResult> ran;
  std::optional<PointProcess> process;
  auto run_apart = [&](const RunOptions& options) {
    std::filesystem::create_directories(dir);
    process = run_in_own_process(options, dir / "run.log");
    ran = process->signal ? std::nullopt : recorded_run(run_dir);
  };
  if (completed) {
    ran = earlier;  // interrupted during its analysis: only that is redone
    line = "run already done; ";
  } else if (resumable) {
    RunOptions again = run;
    again.out.clear();
    again.resume = run_dir;
    run_apart(again);
    if (process->exit_code == exit_refused)
      run_apart(run);  // the checkpoint is not this point's: start over
    else
      line = "resumed; ";
  } else {
    run_apart(run);
  }
  if (process && !process->log.empty()) std::fputs(process->log.c_str(), stderr);  // a fault's diagnostic, say
  if (process && process->signal && stop_requested()) return std::nullopt;         // stopped with the study
  if (process && process->exit_code == exit_refused) {
    std::string why = process->log;
    if (why.rfind("drumdem: error: ", 0) == 0) why.erase(0, 16);
    while (!why.empty() && why.back() == '\n') why.pop_back();
    result["status"] = std::string(to_string(PointStatus::refused));
    result["diagnostic"] = why;
    ran.reset();  // a refused run leaves the run.json of earlier settings, if any: not this point's
  } else if (process && process->signal) {
    result["status"] = std::string(to_string(PointStatus::failed));
    result["diagnostic"] = "its run was killed by " + process->ended_by() +
                           " (out of memory, or killed by hand); its last checkpoint is kept, and running the "
                           "study again resumes it";
    result["retry"] = true;
  } else if (process && (!ran || ran->status == RunStatus::running)) {
    result["status"] = std::string(to_string(PointStatus::failed));
    result["diagnostic"] = "drumdem run ended with " + process->ended_by() + ": " + process->log;
    result["retry"] = true;
    ran.reset();
  }
  if (ran && ran->status == RunStatus::interrupted) return std::nullopt;
  if (ran) {
    const SimulationReport& report = ran->report;
    if (process) result["run_setup"] = run_setup;  // a reused run's wall time is its earlier run's
    result["steps"] = report.steps;
    result["simulated_time"] = ran->simulated_time();
    result["force_evaluations"] = report.force_evaluations;
    result["wall_seconds"] = report.wall_seconds;
    result["grain_steps_per_second"] = report.grain_steps_per_second;
    result["grains"] = ran->grains;
    result["dt"] = ran->dt;
    result["scheme"] = ran->scheme;
  }
  if (ran && ran->status == RunStatus::failed) {
    result["status"] = std::string(to_string(PointStatus::failed));
    if (ran->write_error) result["retry"] = true;  // the disk may take files again
    result["diagnostic"] = ran->write_error    ? "could not write its output: " + *ran->write_error
                           : ran->report.fault ? ran->report.fault->what
                                               : std::string("numerical fault");
  } else if (ran && ran->status == RunStatus::completed) {
    if (!measure_point(run_dir, result)) return std::nullopt;
  } else if (!result.contains("status")) {
    result["status"] = std::string(to_string(PointStatus::failed));
    result["diagnostic"] =
        "drumdem run ended with status " + std::string(ran ? to_string(ran->status) : std::string_view("unknown"));
  }
  std::filesystem::create_directories(dir);
  write_file_atomically(dir / "point.json", result.dump(1) + "\n");
  line += result["status"].get<std::string>();
  return result;
}

// study.json's "ranks", "jobs" or "threads": `missing` where an older file lacks it, 0 where it is
// null (a partial report whose points did not run one way: StudyReportSettings).
int run_setting(const nlohmann::json& study, const char* key, int missing = 1) {
  if (!study.contains(key)) return missing;
  return study[key].is_number_integer() ? study[key].get<int>() : 0;
}

// --report-only: the points of a finished study, from `written` (its DIR/study.json), and the
// ranks and jobs of the run that made them (the report describes that run, not this command).
std::vector<nlohmann::json> points_from_study_json(const Study& study, const StudyOptions& options,
                                                   const nlohmann::json& written, StudyReportSettings& settings) {
  const std::filesystem::path file = options.out / "study.json";
  // The points' ids encode only the swept values and seeds: the rest of what made them must match.
  const auto& made = written["study"];
  const auto differs = [&](const char* field, const nlohmann::json& mine) {
    if (made.value(field, nlohmann::json()) != mine)
      throw StudyError(file.string() + ": its study's " + field + " is " + made.value(field, nlohmann::json()).dump() +
                       ", " + options.study.string() + "'s is " + mine.dump() +
                       ": was the study file changed since the study ran?");
  };
  differs("set", study.base_overrides());
  differs("seeds", study.seeds);
  if (std::filesystem::path(made.value("scene", "")).filename() != study.scene.filename())
    differs("scene", study.scene.string());
  const auto& points = written["points"];
  if (!points.is_array() || points.size() != study.points.size())
    throw StudyError(file.string() + " has " + std::to_string(points.is_array() ? points.size() : 0) + " points and " +
                     options.study.string() + " has " + std::to_string(study.points.size()) +
                     ": was the study file changed since the study ran?");
  std::vector<nlohmann::json> all;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (points[k].value("id", "") != study.points[k].id)
      throw StudyError(file.string() + ": point " + std::to_string(k) + " is '" + points[k].value("id", "") +
                       "', the study file's is '" + study.points[k].id +
                       "': was the study file changed since the study ran?");
    all.push_back(points[k]);
  }
  settings.ranks = run_setting(made, "ranks");
  settings.jobs = run_setting(made, "jobs");
  settings.threads = run_setting(made, "threads", 0);
  return all;
}

// Throws unless a point's recorded result (DIR/points/ID/point.json) was made with the settings
// this study file gives the point now; the engine that ran it may be another. Returns those
// settings (the point's identity without its engine).
nlohmann::json require_same_settings(const Study& study, const StudyOptions& options, const StudyPoint& point,
                                     const nlohmann::json& done) {
  nlohmann::json now = point_identity(study, point), then = done.value("identity", nlohmann::json::object());
  for (const char* build : {"engine", "drumdem_version"}) {  // drumdem_version: identities before 2026-12-18
    now.erase(build);
    then.erase(build);
  }
  const auto differs = [&](const char* key) { return now[key] != then.value(key, nlohmann::json()); };
  if (now != then)
    throw StudyError((options.out / "points" / point.id / "point.json").string() +
                     ": this point ran with other settings than " + options.study.string() + " gives it now (" +
                     (differs("scene_text")  ? "its scene file's text differs"
                      : differs("overrides") ? "its overrides differ"
                                             : "allow_coarse_dt differs") +
                     "): was the study or its scene changed since the study ran?");
  return now;
}

// A point's result as its DIR/points/ID/point.json records it (without its identity), or a pending
// result when it has not run yet or its run was interrupted (running the study again resumes it).
nlohmann::json recorded_or_pending(const Study& study, const StudyOptions& options, const StudyPoint& point) {
  auto done = read_json(options.out / "points" / point.id / "point.json");
  if (!done || done->value("retry", false)) {
    nlohmann::json waiting = point_header(point);
    waiting["status"] = std::string(to_string(PointStatus::pending));
    waiting["diagnostic"] = done ? "interrupted: " + done->value("diagnostic", std::string()) : "not run yet";
    return waiting;
  }
  require_same_settings(study, options, point, *done);
  done->erase("identity");
  return std::move(*done);
}

// --report-only on an unfinished study (no DIR/study.json, or a partial one): the points finished
// so far and a pending result for every other point. `pending` counts those.
std::vector<nlohmann::json> points_so_far(const Study& study, const StudyOptions& options, std::size_t& pending) {
  std::vector<nlohmann::json> all;
  pending = 0;
  for (const auto& point : study.points) {
    all.push_back(recorded_or_pending(study, options, point));
    if (all.back().value("status", "") == to_string(PointStatus::pending)) ++pending;
  }
  if (pending == study.points.size())
    throw StudyError((options.out / "points").string() + ": no point of " + options.study.string() +
                     " has finished there yet; --report-only writes the report of the points a study has "
                     "finished: run it first without --report-only");
  return all;
}

// The options a study's stand-ins (Study::stand_ins) run and are read with: their own file, in
// DIR/stand-ins.
StudyOptions stand_in_options(const Study& study, const StudyOptions& options) {
  StudyOptions sub = options;
  sub.study = study.stand_ins->file;
  sub.out = options.out / "stand-ins";
  sub.plan = sub.report_only = sub.remeasure = false;
  return sub;
}

// The stand-ins' results as far as they have run (a pending result for each of the others), for
// the grid's claims; none when the study has no stand-ins.
std::optional<std::vector<nlohmann::json>> stand_in_points(const Study& study, const StudyOptions& options) {
  if (!study.stand_ins) return std::nullopt;
  const StudyOptions sub = stand_in_options(study, options);
  if (const auto written = read_json(sub.out / "study.json");
      written && (*written)["study"].value("points_pending", 0) == 0) {  // finished: as the grid's own report does
    StudyReportSettings unused;
    return points_from_study_json(*study.stand_ins, sub, *written, unused);
  }
  std::vector<nlohmann::json> all;
  for (const auto& point : study.stand_ins->points) all.push_back(recorded_or_pending(*study.stand_ins, sub, point));
  return all;
}

// The ranks, concurrent runs and threads that a report's finished points ran with (a partial
// report's, or a whole study's, some of whose points an earlier command may have run), when they
// all record the same (point.json's run_setup); 0 otherwise: the report then says so instead of
// stating a setting that made none of them.
void run_setup_of_finished_points(const std::vector<nlohmann::json>& all, StudyReportSettings& settings) {
  std::optional<std::tuple<int, int, int>> common;  // ranks, jobs, threads
  bool agree = true;
  for (const auto& p : all) {
    if (p.value("status", "") == to_string(PointStatus::pending) || !p.contains("wall_seconds")) continue;
    const auto setup = p.value("run_setup", nlohmann::json::object());
    const std::tuple these{setup.value("ranks", 0), setup.value("jobs", 0), setup.value("threads", 0)};
    if (!common) common = these;
    agree = agree && these == *common && std::get<0>(these) > 0;
  }
  settings.ranks = agree && common ? std::get<0>(*common) : 0;
  settings.jobs = agree && common ? std::get<1>(*common) : 0;
  settings.threads = agree && common ? std::get<2>(*common) : 0;
}

// --remeasure: every point of a finished study measured again by this build from the frames its
// run left in DIR/points (after a measurement was mended, say); the runs themselves are kept as
// they are, made by whichever build made them. A point is taken only if its run had the settings
// this study file gives it now; one that did not complete keeps its result. Nothing when
// interrupted (the points measured so far keep their new point.json, each written whole).
std::optional<std::vector<nlohmann::json>> remeasured_points(const Study& study, const StudyOptions& options) {
  std::vector<nlohmann::json> all;
  for (const auto& point : study.points) {
    if (stop_requested()) return std::nullopt;
    const std::filesystem::path dir = options.out / "points" / point.id;
    auto done = read_json(dir / "point.json");
    if (!done)
      throw StudyError((dir / "point.json").string() +
                       ": no such file (or not JSON); --remeasure measures again the runs of a finished study: run "
                       "it first without --remeasure");
    const auto overrides = require_same_settings(study, options, point, *done)["overrides"];
    const std::filesystem::path run_dir = dir / "run";
    // The run in the folder must be the one point.json describes (a refused rerun leaves an
    // earlier run's run.json in place).
    const auto manifest = read_json(run_dir / "run.json");
    const auto run = ran_with(manifest, study, overrides) ? recorded_run(run_dir) : std::nullopt;
    if (run && run->status == RunStatus::completed && done->value("status", "") != to_string(PointStatus::refused)) {
      if (!measure_point(run_dir, *done)) return std::nullopt;
      write_file_atomically(dir / "point.json", done->dump(1) + "\n");
      if (!options.quiet)
        std::fprintf(stderr, "  %s: measured again: %s\n", point.id.c_str(),
                     (*done)["status"].get<std::string>().c_str());
    } else if (!options.quiet) {
      std::fprintf(stderr, "  %s: kept (%s: no completed run of its settings in %s)\n", point.id.c_str(),
                   done->value("status", "unknown").c_str(), run_dir.c_str());
    }
    done->erase("identity");
    all.push_back(std::move(*done));
  }
  return all;
}

// The study's reports from its points' results, and where they are.
// The stand-ins' results are given when this process has just run them, read from DIR/stand-ins
// otherwise.
int write_reports(const Study& study, const std::vector<nlohmann::json>& all, const StudyOptions& options,
                  const StudyReportSettings& settings, const std::string& whence,
                  const std::vector<nlohmann::json>* stand_in_results = nullptr) {
  std::optional<Verification> verification;
  if (study.verification != "none") {
    if (!options.quiet)
      std::fprintf(stderr, "drumdem study: verification catalogue (%s)\n", study.verification.c_str());
    verification = run_verification({study.verification == "quick"});
  }
  const auto stand_ins = stand_in_results ? std::optional(*stand_in_results) : stand_in_points(study, options);
  const nlohmann::ordered_json selection = write_study_report(study, all, verification ? &*verification : nullptr,
                                                              options.out, settings, stand_ins ? &*stand_ins : nullptr);
  if (options.select_dt || !options.quiet) std::printf("%s", selection_summary(selection).c_str());
  std::printf("drumdem study: report %s%s\n", (options.out / "report.md").c_str(), whence.c_str());
  if (!study.claims.empty())
    std::printf("drumdem study: claims %s\n", (options.out / study.claims / "report.md").c_str());
  return exit_ok;
}

// Runs the study's points that are not finished yet (this rank's share), then writes its reports.
// `stand_in_results`: the stand-ins' results for the claims report; `results_out`, when given, gets
// this study's (on rank 0), for the grid's report when this study is its stand-ins.
int run_study(const Study& study, const StudyOptions& options, Ranks& ranks, int threads_per_point,
              const std::vector<nlohmann::json>* stand_in_results = nullptr,
              std::vector<nlohmann::json>* results_out = nullptr) {
  const ParsedSceneFile scene_file(study.scene);
  std::filesystem::create_directories(options.out / "points");
  install_stop_handlers();

  std::vector<double> cost;
  double largest = 0;
  for (const auto& p : study.points) {
    const PointCost estimate = estimated_cost(study, scene_file, p);
    cost.push_back(estimate.slip_only_equivalent);
    largest = std::max(largest, estimate.grains);
  }
  const std::vector<int> owner = assign_ranks(cost, ranks.size());
  std::vector<const StudyPoint*> mine;
  for (const auto& p : study.points)
    if (owner[static_cast<std::size_t>(p.index)] == ranks.rank()) mine.push_back(&p);
  // Longest first, so the last point to finish is a short one.
  std::stable_sort(mine.begin(), mine.end(), [&](auto* a, auto* b) { return cost[a->index] > cost[b->index]; });
  // The cores are shared between the points that run at once; the results do not depend on it.
  if (!options.quiet && ranks.rank() == 0)
    std::fprintf(stderr,
                 "drumdem study: %s: %zu points (%d configurations x %zu seeds) on %d rank(s) x %d job(s) x %d "
                 "thread(s)%s\n",
                 study.name.c_str(), study.points.size(), study.configurations, study.seeds.size(), ranks.size(),
                 options.jobs, threads_per_point,
                 study.expected_run_time.empty() ? "" : (", expected " + study.expected_run_time).c_str());
  if (!options.quiet && ranks.rank() == 0)
    std::fputs(oversubscription_note(options.jobs, threads_per_point, largest, mine.size()).c_str(), stderr);

  const nlohmann::json run_setup = {{"ranks", ranks.size()}, {"jobs", options.jobs}, {"threads", threads_per_point}};
  std::vector<std::optional<nlohmann::json>> results(mine.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex print;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      if (stop_requested()) return;
      const std::size_t k = next.fetch_add(1);
      if (k >= mine.size()) return;
      const auto started = std::chrono::steady_clock::now();
      std::string line;
      try {
        results[k] = run_point(study, *mine[k], options.out, threads_per_point, run_setup, line);
      } catch (...) {
        std::lock_guard lock(print);
        if (!error) error = std::current_exception();
        request_stop();
        return;
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::lock_guard lock(print);
      const int done = ++finished;
      if (!options.quiet)
        std::fprintf(stderr, "  [rank %d: %d/%zu] %s: %s (%.0f s)\n", ranks.rank(), done, mine.size(),
                     mine[k]->id.c_str(), results[k] ? line.c_str() : "interrupted, checkpoint kept", seconds);
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(options.jobs, static_cast<int>(mine.size())); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) {
    if (!ranks.distributed()) std::rethrow_exception(error);
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      ranks.abort_all(e.what());
    }
  }

  bool incomplete = false;
  std::vector<std::string> texts;
  for (const auto& r : results) {
    if (r)
      texts.push_back(r->dump());
    else
      incomplete = true;
  }
  if (ranks.any(incomplete)) {
    if (ranks.rank() == 0)
      std::fprintf(stderr,
                   "drumdem study: interrupted; finished points are kept in %s, unfinished runs keep their "
                   "checkpoints; run the same command again to continue\n",
                   (options.out / "points").c_str());
    return exit_interrupted;
  }
  const std::vector<std::string> gathered = ranks.gather(texts);
  if (ranks.rank() != 0) return exit_ok;

  std::vector<nlohmann::json> all(study.points.size());
  for (const auto& text : gathered) {
    auto j = nlohmann::json::parse(text);
    j.erase("identity");
    const auto index = j["index"].get<std::size_t>();  // before the move: C++17 evaluates the right side first
    all[index] = std::move(j);
  }
  // Said from the points' own records, not this command's: points finished by an earlier command
  // (resumed with other --jobs, say, or on another machine) keep the wall times it made.
  StudyReportSettings settings;
  run_setup_of_finished_points(all, settings);
  if (results_out) *results_out = all;
  return write_reports(study, all, options, settings, "", stand_in_results);
}

// --plan: every point and its estimated cost, and the whole study's (returned, in minutes).
double print_plan(const Study& study, const StudyOptions& options, const Ranks& ranks, int threads_per_point) {
  const ParsedSceneFile scene_file(study.scene);
  double total = 0, equivalent = 0, largest = 0;
  for (const auto& p : study.points) {
    const PointCost cost = estimated_cost(study, scene_file, p);
    total += cost.grain_steps;
    largest = std::max(largest, cost.grains);
    equivalent += cost.slip_only_equivalent / planned_thread_speedup(cost.grains, threads_per_point, options.jobs);
    std::printf("  %s  %.3g grain-steps  (%s)\n", p.id.c_str(), cost.grain_steps, p.overrides_text().c_str());
  }
  const double workers = static_cast<double>(ranks.size()) * options.jobs;
  const double minutes = equivalent / (planning_grain_steps_per_second * workers) / 60.0;
  std::printf(
      "drumdem study --plan: %zu points, %.3g grain-steps (settling included); about %.1f min with %g "
      "concurrent run(s) of %d thread(s) at %.2g slip-only grain-steps/s each on one thread (each thread more "
      "adds %.2f of it from %zu grains up; a static-friction step counts %.2f, with rolling resistance %.2f)%s\n",
      study.points.size(), total, minutes, workers, threads_per_point, planning_grain_steps_per_second,
      planning_gain_per_extra_thread, parallel_grains, static_friction_step_cost, rolling_resistance_step_cost,
      study.expected_run_time.empty() ? "" : ("; the file says: " + study.expected_run_time).c_str());
  std::fputs(oversubscription_note(options.jobs, threads_per_point, largest, study.points.size()).c_str(), stdout);
  return minutes;
}

}  // namespace

int study_command(const StudyOptions& options) {
  Ranks ranks;
  const Study study = load_study(options.study);
  if (options.jobs < 1 || options.jobs > 256)
    throw StudyError("--jobs = " + std::to_string(options.jobs) + " is out of range; allowed: [1, 256]");
  const int threads_per_point = options.threads.value_or(std::max(1, available_cores() / options.jobs));
  if (options.plan) {
    if (study.stand_ins) {
      std::printf("drumdem study --plan: first the stand-ins, %s, into %s:\n", study.stand_ins->file.c_str(),
                  (options.out / "stand-ins").c_str());
      const double stand_ins = print_plan(*study.stand_ins, stand_in_options(study, options), ranks, threads_per_point);
      std::printf("drumdem study --plan: then the grid, %s:\n", options.study.c_str());
      const double grid = print_plan(study, options, ranks, threads_per_point);
      std::printf(
          "drumdem study --plan: in all, %zu points, about %.1f min (%.1f for the stand-ins, %.1f for the grid)\n",
          study.stand_ins->points.size() + study.points.size(), stand_ins + grid, stand_ins, grid);
      return exit_ok;
    }
    print_plan(study, options, ranks, threads_per_point);
    return exit_ok;
  }
  if (options.report_only) {
    if (ranks.rank() != 0) return exit_ok;
    StudyReportSettings settings;
    const auto written = read_json(options.out / "study.json");
    if (written && (*written)["study"].value("points_pending", 0) == 0) {  // a finished study
      const auto all = points_from_study_json(study, options, *written, settings);
      return write_reports(study, all, options, settings,
                           " (from " + (options.out / "study.json").string() + "; no point run)");
    }
    const auto all = points_so_far(study, options, settings.pending);
    run_setup_of_finished_points(all, settings);
    return write_reports(study, all, options, settings,
                         " (a partial report: " + std::to_string(study.points.size() - settings.pending) + " of " +
                             std::to_string(study.points.size()) + " points finished so far, from " +
                             (options.out / "points").string() + "; no point run)");
  }
  if (options.remeasure) {
    if (ranks.rank() != 0) return exit_ok;
    install_stop_handlers();
    const auto all = remeasured_points(study, options);
    if (!all) {
      std::fprintf(stderr,
                   "drumdem study: interrupted; the points measured again so far keep their new point.json; run "
                   "the same command again to measure them all\n");
      return exit_interrupted;
    }
    StudyReportSettings settings;
    if (const auto written = read_json(options.out / "study.json")) {  // the run that made the points
      settings.ranks = run_setting((*written)["study"], "ranks");
      settings.jobs = run_setting((*written)["study"], "jobs");
      settings.threads = run_setting((*written)["study"], "threads", 0);
    }
    return write_reports(study, *all, options, settings, " (every finished run measured again; no point run)");
  }
  // The stand-ins first: the grid's claims report, written at its end, judges with them.
  if (!study.stand_ins) return run_study(study, options, ranks, threads_per_point);
  std::vector<nlohmann::json> stand_in_results;
  try {
    if (const int status = run_study(*study.stand_ins, stand_in_options(study, options), ranks, threads_per_point,
                                     nullptr, &stand_in_results);
        status != exit_ok)
      return status;
  } catch (const std::exception& e) {
    // Rank 0 writes the stand-ins' report while the others go on to the grid: they would wait for it.
    if (ranks.distributed()) ranks.abort_all(e.what());
    throw;
  }
  return run_study(study, options, ranks, threads_per_point, ranks.rank() == 0 ? &stand_in_results : nullptr);
}

}  // namespace drumdem
