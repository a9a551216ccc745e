#include "studies/study_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <tuple>

#include "integrators/integrators.hpp"
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

namespace drumdem {

namespace {

// Tables iterate their keys in sorted order, so points are numbered the same way whatever the
// file's layout.
using Value = SortedTomlValue;
using Reader = TableReader<StudyError, Value>;

// Sizes past which a study is refused: they bound memory and time before anything runs.
constexpr std::size_t max_points = 10000;
constexpr std::size_t max_seeds = 1000;

// A swept or set value as the text `--set` reads back, and its label. `where()` is the prefix of
// any message: the value's location and name (computed only for a message: a value's line is
// counted from the start of the file).
template <class Where>
SweepValue sweep_value(const Value& v, const Where& where) {
  if (v.is_integer())
    return {std::to_string(v.as_integer()), static_cast<double>(v.as_integer()), std::to_string(v.as_integer())};
  if (v.is_floating()) {
    const double d = v.as_floating();
    if (!std::isfinite(d)) throw StudyError(where() + " = " + exact_text(d) + ": must be a finite number");
    return {exact_text(d), d, exact_text(d)};
  }
  if (v.is_boolean())
    return {v.as_boolean() ? "true" : "false", v.as_boolean() ? 1.0 : 0.0, v.as_boolean() ? "true" : "false"};
  if (v.is_string()) {
    const std::string& s = v.as_string().str;
    std::string quoted = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\') quoted += '\\';
      if (static_cast<unsigned char>(c) < 0x20)
        throw StudyError(where() + ": control characters are not allowed in a value");
      quoted += c;
    }
    return {quoted + "\"", NAN, s};
  }
  throw StudyError(where() + ": expected a number, a string or a boolean, got " + toml_type_name(v));
}

}  // namespace

const std::vector<std::string>& study_observables() {
  static const std::vector<std::string> names = {"angle_global_deg",
                                                 "angle_bottom_deg",
                                                 "angle_mid_deg",
                                                 "angle_top_deg",
                                                 "fluct_spatiotemporal_over_d",
                                                 "fluct_theta_mid_deg",
                                                 "surface_velocity",
                                                 "flowing_layer_depth_over_R",
                                                 "plug_flow_depth_over_R",
                                                 "isoperimetric_ratio",
                                                 "velocity_profile"};
  return names;
}

std::vector<std::string> StudyPoint::overrides() const {
  std::vector<std::string> out;
  for (const auto& [key, value] : settings) out.push_back(key + "=" + value.text);
  out.push_back("run.seed=" + std::to_string(seed));
  return out;
}

std::string StudyPoint::overrides_text() const {
  std::string text;
  for (const auto& o : overrides()) text += (text.empty() ? "" : ", ") + o;
  return text;
}

std::string setting_name(const std::string& key, const std::vector<std::string>& swept_keys) {
  const auto after_section = [](const std::string& k) { return k.substr(k.find('.') + 1); };
  const std::string name = after_section(key);
  for (const auto& other : swept_keys)
    if (other != key && after_section(other) == name) return key;
  return name;
}

bool Study::sweeps(const std::string& key) const {
  for (const auto& s : sweep)
    if (s.first == key) return true;
  return false;
}

std::vector<std::string> Study::base_overrides() const {
  std::vector<std::string> out;
  for (const auto& [key, text] : set) out.push_back(key + "=" + text);
  return out;
}

std::vector<std::string> Study::run_overrides(const StudyPoint& point) const {
  std::vector<std::string> out = base_overrides();
  for (auto& o : point.overrides()) out.push_back(std::move(o));
  return out;
}

namespace {
// What a stand-in must share with the grid configuration it stands in for: the friction law and its
// rolling resistance, the speed, Bo and mu (as the scene reads them, whichever keys set them).
using ClaimCoordinates = std::tuple<FrictionModel, double, double, double, double>;

// A study, and for each of its points with the first seed the coordinates its scene reads, taken
// from the load that checks the point's scene (by the point's index): match_stand_ins needs them and
// loads no scene again.
struct LoadedStudy {
  Study study;
  std::vector<std::pair<int, ClaimCoordinates>> first_seed_coordinates;
};
LoadedStudy load_study_text(const std::string& text, const std::filesystem::path& file, bool as_stand_in);
}  // namespace

Study load_study_from_string(const std::string& text, const std::filesystem::path& file) {
  return load_study_text(text, file, false).study;
}

namespace {

ClaimCoordinates claim_coordinates(const Scene& scene) {
  return {scene.contact.friction_model, scene.rolling.friction, scene.drum ? scene.drum->rpm : 0.0, scene.cohesion.bond,
          scene.contact.friction};
}

// Every stand-in configuration stands in for exactly one grid configuration, and no two for the same
// one: refused before anything runs, not when the report is written hours later.
void match_stand_ins(const LoadedStudy& grid_loaded, const LoadedStudy& stand_ins_loaded) {
  const Study& grid = grid_loaded.study;
  const Study& stand_ins = stand_ins_loaded.study;
  std::map<ClaimCoordinates, std::vector<const StudyPoint*>> grid_at;
  for (const auto& [index, at] : grid_loaded.first_seed_coordinates)
    grid_at[at].push_back(&grid.points[static_cast<std::size_t>(index)]);
  std::map<const StudyPoint*, const StudyPoint*> taken;
  const std::string origin = grid.file.string() + ": stand_ins: " + stand_ins.file.string() + ": point ";
  for (const auto& [index, at] : stand_ins_loaded.first_seed_coordinates) {
    const StudyPoint& q = stand_ins.points[static_cast<std::size_t>(index)];
    const auto found = grid_at.find(at);
    if (found == grid_at.end())
      throw StudyError(origin + std::to_string(q.index) + " (" + q.overrides_text() +
                       ") stands in for no configuration of the grid; allowed: the friction law, rolling "
                       "resistance, rpm, Bo and mu of one of its configurations");
    if (found->second.size() > 1)
      throw StudyError(origin + std::to_string(q.index) + " (" + q.overrides_text() + ") could stand in for point " +
                       std::to_string(found->second[0]->index) + " or point " +
                       std::to_string(found->second[1]->index) + " of the grid (" + found->second[1]->overrides_text() +
                       "); allowed: one grid configuration with its friction law, rolling resistance, rpm, Bo and mu");
    if (const auto [held, fresh] = taken.emplace(found->second[0], &q); !fresh)
      throw StudyError(origin + std::to_string(q.index) + " and point " + std::to_string(held->second->index) +
                       " both stand in for point " + std::to_string(found->second[0]->index) + " of the grid (" +
                       found->second[0]->overrides_text() + "); allowed: one stand-in per grid configuration");
  }
}

LoadedStudy load_study_text(const std::string& text, const std::filesystem::path& file, bool as_stand_in) {
  const std::string origin = file.string();
  const Value root = parse_toml<StudyError, Value>(text, origin, study_toml_limits);
  if (!root.is_table()) throw StudyError(origin + ": a study must be a TOML table");
  Reader top(root, "", origin);
  // Every key a study may have is known before any is read, so an unknown key is refused first.
  for (const char* key :
       {"name", "description", "expected_run_time", "scene", "allow_coarse_dt", "seeds", "verification",
        "work_precision", "set", "sweep", "reference", "tolerance", "claims", "stand_ins"})
    top.has(key);
  top.refuse_unknown_keys();

  LoadedStudy loaded;
  Study& s = loaded.study;
  s.file = file;
  s.name = top.string("name", file.stem().string());
  s.description = top.string("description", "");
  s.expected_run_time = top.string("expected_run_time", "");
  if (!top.has("scene"))
    throw StudyError(origin + ": missing required key 'scene' (the base scene file, relative to the study file)");
  s.scene = (file.parent_path() / top.string("scene", "")).lexically_normal();
  std::error_code lookup;  // a path the system cannot look up (e.g. too long) is refused like a missing one
  if (!std::filesystem::is_regular_file(s.scene, lookup))
    top.fail("scene",
             "= '" + s.scene.string() + "': no such file" +
                 (lookup && lookup != std::errc::no_such_file_or_directory ? " (" + lookup.message() + ")" : ""));
  s.allow_coarse_dt = top.boolean("allow_coarse_dt", s.allow_coarse_dt);
  s.verification = top.string("verification", s.verification);
  if (s.verification != "none" && s.verification != "quick" && s.verification != "full")
    top.fail("verification", "= \"" + s.verification + "\" is not known; allowed: \"none\", \"quick\", \"full\"");
  s.claims = top.string("claims", "");
  if (!s.claims.empty() && s.claims != "thesis-section4")
    top.fail("claims", "= \"" + s.claims + "\" is not known; allowed: \"thesis-section4\" (or no key)");
  std::filesystem::path stand_ins_file;
  if (top.has("stand_ins")) {
    const std::string named = top.string("stand_ins", "");
    if (as_stand_in)
      top.fail("stand_ins", "= \"" + named + "\": a stand-in study names no stand-ins of its own; allowed: no key");
    if (s.claims != "thesis-section4")
      top.fail(
          "stand_ins",
          "= \"" + named + "\": stand-ins serve the claims report; allowed only with claims = \"thesis-section4\"");
    stand_ins_file = (file.parent_path() / named).lexically_normal();
    std::error_code stand_in_lookup;
    if (named.empty() || !std::filesystem::is_regular_file(stand_ins_file, stand_in_lookup))
      top.fail("stand_ins", "= '" + stand_ins_file.string() + "': no such file; allowed: a study file, relative to " +
                                file.filename().string());
  }
  if (top.has("seeds")) {
    const auto& v = top.raw("seeds");
    const std::string where = top.where(v) + "seeds: ";
    if (!v.is_array()) throw StudyError(where + "expected an array of integers, got " + toml_type_name(v));
    if (v.as_array().empty()) throw StudyError(where + "empty list; allowed: at least one seed");
    if (v.as_array().size() > max_seeds)
      throw StudyError(where + std::to_string(v.as_array().size()) + " seeds; allowed: at most " +
                       std::to_string(max_seeds));
    s.seeds.clear();
    for (const auto& e : v.as_array()) {
      if (!e.is_integer() || e.as_integer() < 0)
        throw StudyError(top.where(e) + "seeds: every seed must be an integer >= 0, got " +
                         (e.is_integer() ? std::to_string(e.as_integer()) : toml_type_name(e)));
      s.seeds.push_back(static_cast<std::uint64_t>(e.as_integer()));
    }
    if (std::set<std::uint64_t>(s.seeds.begin(), s.seeds.end()).size() != s.seeds.size())
      throw StudyError(where + "a seed is repeated; each repeat needs its own seed");
  }

  if (const Value* set_table = top.section("set"))
    for (const auto& entry : set_table->as_table()) {
      // Named references, not a structured binding: clang 14 cannot capture one in a lambda.
      const std::string& key = entry.first;
      const Value& value = entry.second;
      const auto where = [&] { return top.where(value) + "set."; };
      if (value.is_table())
        throw StudyError(where() + key + ": write dotted keys in quotes, e.g. \"run.duration\" = 3.0");
      if (key.empty()) throw StudyError(where() + "\"\": an empty key; allowed: a scene key, e.g. \"run.duration\"");
      if (key == "run.seed")
        throw StudyError(where() + "\"run.seed\": each point sets its own seed; give the seeds as seeds = [...]");
      s.set.emplace_back(key, sweep_value(value, [&] { return where() + "\"" + key + "\""; }).text);
    }

  // [sweep] is one grid; [[sweep]] repeated is a union of grids (each a product of its lists),
  // which is how the thesis's Figure 21 is laid out: rpm at three Bo, Bo at two rpm, mu at two Bo.
  if (!top.has("sweep")) throw StudyError(origin + ": missing table [sweep]: a study sweeps at least one scene key");
  const Value& sweep = top.raw("sweep");
  std::vector<const Value*> grid_tables;
  if (sweep.is_table()) {
    grid_tables.push_back(&sweep);
  } else if (sweep.is_array() && !sweep.as_array().empty()) {
    for (const auto& g : sweep.as_array()) {
      if (!g.is_table())
        throw StudyError(top.where(g) + "sweep: [[sweep]] entries must be tables, got " + toml_type_name(g));
      grid_tables.push_back(&g);
    }
  } else {
    throw StudyError(top.where(sweep) + "sweep must be a table [sweep] or tables [[sweep]], got " +
                     toml_type_name(sweep));
  }
  using Grid = std::vector<std::pair<std::string, std::vector<SweepValue>>>;
  std::vector<Grid> grids;
  for (std::size_t g = 0; g < grid_tables.size(); ++g) {
    const Value& table = *grid_tables[g];
    const std::string grid_name = grid_tables.size() > 1 ? "sweep[" + std::to_string(g + 1) + "]" : "sweep";
    Grid grid;
    for (const auto& entry : table.as_table()) {
      const std::string& key = entry.first;
      const Value& value = entry.second;
      const std::string name = grid_name + ".\"" + key + "\"";
      const auto where = [&] { return top.where(value) + name; };
      if (value.is_table())
        throw StudyError(where() + ": write dotted keys in quotes, e.g. \"integrator.dt\" = [1e-5, 2e-5]");
      if (key.empty()) throw StudyError(where() + ": an empty key; allowed: a scene key, e.g. \"integrator.dt\"");
      if (!value.is_array()) throw StudyError(where() + ": expected a list of values, got " + toml_type_name(value));
      if (value.as_array().empty()) throw StudyError(where() + ": empty sweep; allowed: at least one value");
      if (key == "run.seed") throw StudyError(where() + ": seeds are repeats, not a sweep: give them as seeds = [...]");
      std::vector<SweepValue> values;
      std::set<std::string> seen;
      for (const auto& e : value.as_array()) {
        values.push_back(sweep_value(e, [&] { return top.where(e) + name; }));
        if (!seen.insert(values.back().text).second)
          throw StudyError(top.where(e) + name + ": the value " + values.back().label + " is repeated");
      }
      grid.emplace_back(key, std::move(values));
    }
    if (grid.empty())
      throw StudyError(top.where(table) + "[" + grid_name + "] is empty: a study sweeps at least one scene key");
    // Every grid names the same keys, so that every point has a value for each swept key (the
    // tables, figures and the reference need one); a key held fixed in a grid is a list of one.
    if (!grids.empty()) {
      std::string first_keys, these_keys;
      for (const auto& kv : grids.front()) first_keys += (first_keys.empty() ? "" : ", ") + kv.first;
      for (const auto& kv : grid) these_keys += (these_keys.empty() ? "" : ", ") + kv.first;
      if (first_keys != these_keys)
        throw StudyError(top.where(table) + "[[sweep]] number " + std::to_string(g + 1) + " sweeps " + these_keys +
                         "; the first sweeps " + first_keys +
                         ": every [[sweep]] names the same keys (a fixed one as a list of one value)");
    }
    grids.push_back(std::move(grid));
  }
  // The study's swept values of each key: the union over the grids, in order of appearance.
  for (const auto& [key, values] : grids.front()) s.sweep.emplace_back(key, std::vector<SweepValue>{});
  for (const auto& grid : grids)
    for (std::size_t k = 0; k < grid.size(); ++k)
      for (const auto& v : grid[k].second) {
        auto& all = s.sweep[k].second;
        if (std::none_of(all.begin(), all.end(), [&](const SweepValue& a) { return a.text == v.text; }))
          all.push_back(v);
      }
  for (const auto& [key, value_text] : s.set)
    if (s.sweeps(key)) throw StudyError(origin + ": \"" + key + "\" is both in [set] and in [sweep]; keep one");

  const Value* tolerance = top.section("tolerance");
  if (!tolerance)
    throw StudyError(origin + ": missing table [tolerance]: name at least one observable and its tolerance");
  Reader tolerances(*tolerance, "tolerance", origin);
  const auto& names = study_observables();
  std::string allowed;
  for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
  for (const auto& [key, value] : tolerance->as_table()) {
    if (std::find(names.begin(), names.end(), key) == names.end())
      tolerances.fail(key, "no such observable; allowed: " + allowed);
    if (!value.is_floating() && !value.is_integer())
      tolerances.fail(key, "expected a number, got " + toml_type_name(value));
    const double tol = value.is_integer() ? static_cast<double>(value.as_integer()) : value.as_floating();
    if (!(tol > 0) || !std::isfinite(tol))
      tolerances.fail(key, "= " + exact_text(tol) + " is out of range; allowed: > 0, finite");
    s.tolerances.emplace_back(key, tol);
  }
  if (s.tolerances.empty())
    throw StudyError(top.where(*tolerance) + "[tolerance] is empty: name at least one observable and its tolerance");
  s.work_precision_observable = top.string("work_precision", s.tolerances.front().first);
  bool found = false;
  for (const auto& [k, tol] : s.tolerances) found |= k == s.work_precision_observable;
  if (!found) top.fail("work_precision", "= \"" + s.work_precision_observable + "\" is not in [tolerance]");

  if (const Value* reference = top.section("reference"))
    for (const auto& entry : reference->as_table()) {
      const std::string& key = entry.first;
      const Value& value = entry.second;
      const auto where = [&] { return top.where(value) + "reference.\"" + key + "\""; };
      if (!s.sweeps(key)) throw StudyError(where() + ": not a swept key; the reference picks one value of a swept key");
      const SweepValue v = sweep_value(value, where);
      bool swept = false;
      for (const auto& [k, values] : s.sweep)
        if (k == key)
          for (const auto& sv : values) swept |= sv.text == v.text;
      if (!swept) throw StudyError(where() + " = " + v.label + " is not one of the swept values");
      s.reference[key] = v.label;
    }

  // Each grid in sorted key order, the last key fastest, the grids one after the other; a
  // configuration that an earlier grid already has is not repeated. Seeds innermost.
  std::vector<std::vector<const SweepValue*>> combinations;
  std::set<std::vector<std::string>> seen_combinations;
  for (const auto& grid : grids) {
    std::size_t count = 1;
    for (const auto& [key, values] : grid) {
      count *= values.size();
      if (count * s.seeds.size() > max_points)
        throw StudyError(origin + ": the sweep has more than " + std::to_string(max_points) +
                         " points; allowed: at most " + std::to_string(max_points));
    }
    std::vector<std::size_t> digit(grid.size(), 0);
    for (std::size_t c = 0; c < count; ++c) {
      std::size_t rest = c;
      for (std::size_t k = grid.size(); k-- > 0;) {
        digit[k] = rest % grid[k].second.size();
        rest /= grid[k].second.size();
      }
      std::vector<const SweepValue*> combination;
      std::vector<std::string> texts;
      for (std::size_t k = 0; k < grid.size(); ++k) {
        combination.push_back(&grid[k].second[digit[k]]);
        texts.push_back(grid[k].second[digit[k]].text);
      }
      if (seen_combinations.insert(texts).second) combinations.push_back(std::move(combination));
    }
    if (combinations.size() * s.seeds.size() > max_points)
      throw StudyError(origin + ": the sweep has more than " + std::to_string(max_points) +
                       " points; allowed: at most " + std::to_string(max_points));
  }
  const std::size_t configurations = combinations.size();
  for (std::size_t c = 0; c < configurations; ++c) {
    for (std::uint64_t seed : s.seeds) {
      StudyPoint p;
      p.index = static_cast<int>(s.points.size());
      p.configuration = static_cast<int>(c);
      p.seed = seed;
      for (std::size_t k = 0; k < s.sweep.size(); ++k) p.settings.emplace_back(s.sweep[k].first, *combinations[c][k]);
      char prefix[16];
      std::snprintf(prefix, sizeof prefix, "p%04d", p.index);
      p.id = prefix;
      for (const auto& [key, value] : p.settings) {
        // Appended piece by piece: "_" + substr(...) trips GCC 12's false -Wrestrict (PR 105329).
        p.id += '_';
        p.id.append(key, key.find('.') + 1);
        p.id += '-';
        for (char ch : value.label)
          p.id += std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' ? ch : '_';
      }
      p.id += "_seed-" + std::to_string(seed);
      s.points.push_back(std::move(p));
    }
  }
  s.configurations = static_cast<int>(configurations);
  // With several grids each [reference] value is swept, but their combination may not be.
  if (!s.reference.empty()) {
    const bool found_reference = std::any_of(s.points.begin(), s.points.end(), [&](const StudyPoint& p) {
      for (const auto& [key, value] : p.settings)
        if (s.reference.count(key) && s.reference.at(key) != value.label) return false;
      return true;
    });
    if (!found_reference) {
      std::string named;
      for (const auto& [key, label] : s.reference) named += (named.empty() ? "" : ", ") + key + " = " + label;
      throw StudyError(origin + ": [reference] (" + named +
                       ") is no configuration of the grids; allowed: a combination one [[sweep]] runs");
    }
  }

  // Every point's scene is loaded now, so a bad value stops the study before anything runs.
  std::optional<ParsedSceneFile> scene_file;
  try {
    parse_overrides(s.base_overrides());
    scene_file.emplace(s.scene);
  } catch (const SceneError& e) {
    throw StudyError(origin + ": scene: " + e.what());
  }
  for (const auto& p : s.points) {
    // A seed is checked against its range alone, so each configuration is loaded with the first
    // seed and each further seed with the first configuration: every value any point sets is
    // checked, in every combination that a scene check could tell apart.
    if (p.configuration != 0 && p.seed != s.seeds.front()) continue;
    try {
      const Scene scene = scene_file->load(parse_overrides(s.run_overrides(p)));
      make_integrator(scene.integrator.scheme);
      if (p.seed == s.seeds.front()) loaded.first_seed_coordinates.emplace_back(p.index, claim_coordinates(scene));
    } catch (const SceneError& e) {
      throw StudyError(origin + ": point " + std::to_string(p.index) + " (" + p.overrides_text() + "): " + e.what());
    }
  }

  if (!stand_ins_file.empty()) {
    const auto stand_in_text = read_toml_file(stand_ins_file, study_toml_limits.max_bytes);
    if (!stand_in_text)
      throw StudyError(origin + ": stand_ins: cannot open study file '" + stand_ins_file.string() + "'");
    LoadedStudy stand_ins_loaded = [&] {
      try {
        return load_study_text(*stand_in_text, stand_ins_file, true);
      } catch (const StudyError& e) {
        throw StudyError(origin + ": stand_ins: " + e.what());
      }
    }();
    const Study& stand_ins = stand_ins_loaded.study;
    std::error_code same_check;
    if (!std::filesystem::equivalent(stand_ins.scene, s.scene, same_check))
      throw StudyError(origin + ": stand_ins: " + stand_ins_file.string() + " runs the scene '" +
                       stand_ins.scene.string() + "', this study '" + s.scene.string() +
                       "'; allowed: the same scene file (a stand-in changes numerics, not the drum)");
    match_stand_ins(loaded, stand_ins_loaded);
    s.stand_ins = std::make_shared<const Study>(std::move(stand_ins_loaded.study));
  }
  return loaded;
}

}  // namespace

Study load_study(const std::filesystem::path& file) {
  const auto text = read_toml_file(file, study_toml_limits.max_bytes);
  if (!text) throw StudyError("cannot open study file '" + file.string() + "'");
  return load_study_from_string(*text, file);
}

}  // namespace drumdem
