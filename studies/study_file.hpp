#pragma once
// A study: a base scene, the scene keys it sweeps, the seeds each configuration repeats with,
// the observables it compares (with tolerances) and the reference they are compared with.
// Read from a TOML file (see studies/*.toml and the README); every mistake is refused before
// anything runs, naming the key, the value and what is allowed, and every point's scene is
// loaded and validated up front.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace drumdem {

struct StudyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One value of a swept key: the TOML text given to `--set key=text`, and the number it reads as
// (NaN for strings), for sorting, plotting and picking the finest dt.
struct SweepValue {
  std::string text;
  double number;
  std::string label;  // for tables and legends: the string without quotes, or the number
};

struct StudyPoint {
  int index = 0;                                             // position in the study, 0-based
  std::vector<std::pair<std::string, SweepValue>> settings;  // swept key -> value, in sweep order
  std::uint64_t seed = 1;
  int configuration = 0;                       // index of its settings without the seed
  std::string id;                              // directory name under DIR/points
  std::vector<std::string> overrides() const;  // base [set] not included
  std::string overrides_text() const;          // overrides(), joined by ", " for messages and plans
};

struct Study {
  std::filesystem::path file;
  std::string name, description, expected_run_time;
  std::filesystem::path scene;                           // resolved against the study file's folder
  std::vector<std::pair<std::string, std::string>> set;  // base overrides, key -> TOML text
  std::vector<std::pair<std::string, std::vector<SweepValue>>> sweep;
  std::vector<std::uint64_t> seeds{1};
  std::vector<std::pair<std::string, double>> tolerances;  // observable -> absolute tolerance
  std::map<std::string, std::string> reference;            // swept key -> value label
  std::string work_precision_observable;
  std::string verification = "quick";  // none | quick | full
  // A report of claims checked against the study's results, besides report.md: "" (none) or
  // "thesis-section4" (studies/thesis_claims.hpp, written to DIR/thesis-section4/).
  std::string claims;
  // With claims = "thesis-section4" only: a companion study (stand_ins = "FILE", relative to this
  // one) on the same scene whose configurations ran with other numerics (a stiffer contact at a
  // smaller dt, say) where the grid's own stop at a fault. The claims take a stand-in's result in
  // place of a grid configuration that stopped at a fault, say so, and give the stand-in's offset
  // from the grid where both completed. `drumdem study` runs it into DIR/stand-ins, before the
  // grid's points. A stand-in study names no stand-ins of its own.
  std::shared_ptr<const Study> stand_ins;
  bool allow_coarse_dt = false;
  std::vector<StudyPoint> points;  // grid of every sweep value, times the seeds
  int configurations = 0;

  bool sweeps(const std::string& key) const;
  std::vector<std::string> base_overrides() const;  // "key=text" for [set]
  // What a point's run is given: [set]'s overrides, then the point's settings and seed (the study
  // refuses a key in both, so the order only fixes the text of the run's identity).
  std::vector<std::string> run_overrides(const StudyPoint& point) const;
};

// The name a report gives a swept key among the keys its configurations are swept in: the part
// after the section ("rpm" for drum.rpm), or the whole key where another of them ends the same
// way (contact.friction and rolling.friction, both "friction" otherwise). Point ids keep the short
// part: they are the names of finished points on disk.
std::string setting_name(const std::string& key, const std::vector<std::string>& swept_keys);
template <class Value>
std::string setting_name(const std::string& key, const std::vector<std::pair<std::string, Value>>& settings) {
  std::vector<std::string> keys;
  keys.reserve(settings.size());
  for (const auto& setting : settings) keys.push_back(setting.first);
  return setting_name(key, keys);
}

// Observables a study may name: the numeric keys of measurements.json, and "velocity_profile"
// (the RMS difference of the rotating-frame profile from the reference's, m/s).
const std::vector<std::string>& study_observables();

// Parses and validates; loads every point's scene (throws StudyError naming the point and the
// scene's own message when one is refused).
Study load_study(const std::filesystem::path& file);
Study load_study_from_string(const std::string& text, const std::filesystem::path& file);

}  // namespace drumdem
