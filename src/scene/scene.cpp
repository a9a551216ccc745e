#include "scene/scene.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include <toml.hpp>

#include "scene/toml_text.hpp"

namespace drumdem {

double DrumSpec::angular_velocity() const { return rpm * 2.0 * std::numbers::pi / 60.0; }

double Scene::reference_mass() const {
  if (fill) {
    if (fill->mass > 0) return fill->mass;
    return fill->density * std::numbers::pi * fill->radius * fill->radius;
  }
  double sum = 0;
  for (const auto& g : grains) sum += g.mass;
  return grains.empty() ? 0.0 : sum / static_cast<double>(grains.size());
}

double Scene::max_radius() const {
  double r = 0;
  if (fill) r = fill->radius * (1.0 + fill->spread);
  for (const auto& g : grains) r = std::max(r, g.radius);
  return r;
}

namespace {

// Sizes past which a scene is refused before any allocation: they bound memory and time.
constexpr int max_grain_count = 2'000'000;
constexpr double max_frames = 1e6;

// Shortest text that reads back to v, so messages quote exactly what the user wrote.
std::string format_number(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

std::string where(const toml::value& v, const std::string& origin) {
  const auto loc = v.location();
  if (loc.file_name() == "--set") return origin + " (with --set): ";  // the value came from an override
  if (loc.line() == 0) return origin + ": ";
  return origin + ":" + std::to_string(loc.line()) + ": ";
}

// Reads one table, remembering which keys were consumed so that unknown keys are refused.
class TableReader {
 public:
  TableReader(const toml::value& table, std::string section, std::string origin)
      : table_(table), section_(std::move(section)), origin_(std::move(origin)) {}

  std::string name(const std::string& key) const { return section_.empty() ? key : section_ + "." + key; }

  bool has(const std::string& key) {
    known_.insert(key);
    return table_.as_table().count(key) != 0;
  }

  const toml::value& raw(const std::string& key) {
    known_.insert(key);
    return table_.as_table().at(key);
  }

  [[noreturn]] void fail(const std::string& key, const std::string& message) {
    const bool present = has(key);
    const toml::value& v = present ? raw(key) : table_;
    const bool is_value = !message.empty() && message[0] == '=';
    throw SceneError(where(v, origin_) + name(key) + (is_value ? " " : ": ") + message +
                     (present ? "" : typo_hint(key)));
  }

  // A missing key is often a misspelt one: name the table's key closest to it.
  std::string typo_hint(const std::string& key) const {
    for (const auto& [present, value] : table_.as_table())
      if (present != key && !known_.count(present) && edit_distance(present, key) <= 2)
        return "; this table has '" + present + "', which is not a known key: a typo of '" + key + "'?";
    return "";
  }

  static std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
      std::size_t diagonal = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diagonal = up;
      }
    }
    return row[b.size()];
  }

  double number(const std::string& key) {
    if (!has(key)) fail(key, "missing required key (a number)");
    const auto& v = raw(key);
    double out;
    if (v.is_integer())
      out = static_cast<double>(v.as_integer());
    else if (v.is_floating())
      out = v.as_floating();
    else
      throw SceneError(where(v, origin_) + name(key) + ": expected a number, got " + type_name(v));
    if (!std::isfinite(out))
      throw SceneError(where(v, origin_) + name(key) + " = " + format_number(out) + ": must be a finite number");
    return out;
  }

  double number_or(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

  std::optional<double> optional_number(const std::string& key) {
    if (!has(key)) return std::nullopt;
    return number(key);
  }

  std::string string(const std::string& key, const std::string& fallback) {
    if (!has(key)) return fallback;
    const auto& v = raw(key);
    if (!v.is_string()) throw SceneError(where(v, origin_) + name(key) + ": expected a string, got " + type_name(v));
    return v.as_string().str;
  }

  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const auto& v = raw(key);
    if (!v.is_boolean())
      throw SceneError(where(v, origin_) + name(key) + ": expected true or false, got " + type_name(v));
    return v.as_boolean();
  }

  std::int64_t integer(const std::string& key, std::int64_t fallback) {
    if (!has(key)) return fallback;
    const auto& v = raw(key);
    if (v.is_integer()) return v.as_integer();
    if (v.is_floating()) {
      const double d = v.as_floating();
      if (std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9e15) return static_cast<std::int64_t>(d);
    }
    throw SceneError(where(v, origin_) + name(key) + ": expected an integer, got " + type_name(v) +
                     (v.is_floating() ? " " + format_number(v.as_floating()) : ""));
  }

  // Range checks: each message names the key, the value and the allowed range.
  double positive(const std::string& key) {
    const double v = number(key);
    if (!(v > 0)) fail(key, "= " + format_number(v) + " is out of range; allowed: > 0");
    return v;
  }
  double at_least(const std::string& key, double v, double low) {
    if (!(v >= low)) fail(key, "= " + format_number(v) + " is out of range; allowed: >= " + format_number(low));
    return v;
  }
  double within(const std::string& key, double v, double low, double high, bool low_open, bool high_open) {
    const bool ok = (low_open ? v > low : v >= low) && (high_open ? v < high : v <= high);
    if (!ok)
      fail(key, "= " + format_number(v) + " is out of range; allowed: " + (low_open ? "(" : "[") + format_number(low) +
                    ", " + format_number(high) + (high_open ? ")" : "]"));
    return v;
  }

  void refuse_unknown_keys() {
    for (const auto& [key, value] : table_.as_table()) {
      if (known_.count(key)) continue;
      std::string allowed;
      for (const auto& k : known_) allowed += (allowed.empty() ? "" : ", ") + k;
      throw SceneError(where(value, origin_) + "unknown key '" + name(key) + "'" +
                       (allowed.empty() ? "" : "; known keys here: " + allowed));
    }
  }

  static std::string type_name(const toml::value& v) {
    std::ostringstream s;
    s << v.type();
    return s.str();
  }

 private:
  const toml::value& table_;
  std::string section_;
  std::string origin_;
  std::set<std::string> known_;
};

const toml::value* section(const toml::value& root, const std::string& key, const std::string& origin) {
  const auto& t = root.as_table();
  auto it = t.find(key);
  if (it == t.end()) return nullptr;
  if (!it->second.is_table())
    throw SceneError(where(it->second, origin) + "[" + key + "] must be a table, got " +
                     TableReader::type_name(it->second));
  return &it->second;
}

void apply_override(toml::value& root, const Override& o) {
  std::vector<std::string> path;
  std::stringstream ss(o.key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw SceneError("--set " + o.key + "=" + o.value + ": empty key component");
    path.push_back(part);
  }
  if (path.empty()) throw SceneError("--set: missing key in '" + o.key + "'");

  if (const auto problem = toml_text_problem(o.value)) throw SceneError("--set " + o.key + ": " + *problem);
  toml::value parsed;
  try {
    std::istringstream in("v = " + o.value);
    parsed = toml::find(toml::parse(in, "--set"), "v");
  } catch (const std::exception&) {
    parsed = toml::value(o.value);  // a bare word such as euler is a string
  }

  toml::value* node = &root;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    auto& table = node->as_table();
    auto it = table.find(path[i]);
    if (it == table.end()) it = table.emplace(path[i], toml::table{}).first;
    if (!it->second.is_table()) throw SceneError("--set " + o.key + ": '" + path[i] + "' is not a table in this scene");
    node = &it->second;
  }
  node->as_table()[path.back()] = parsed;
}

Scene build(const toml::value& root, const std::string& origin) {
  if (!root.is_table()) throw SceneError(origin + ": a scene must be a TOML table");
  Scene scene;
  TableReader top(root, "", origin);
  scene.name = top.string("name", "unnamed");
  scene.gravity = top.at_least("gravity", top.number_or("gravity", 9.81), 0.0);

  if (const auto* t = section(root, "drum", origin)) {
    top.has("drum");
    TableReader r(*t, "drum", origin);
    DrumSpec drum;
    drum.radius = r.positive("radius");
    drum.rpm = r.number_or("rpm", 0.0);
    r.within("rpm", drum.rpm, -1e5, 1e5, false, false);
    r.refuse_unknown_keys();
    scene.drum = drum;
  }

  {
    const auto* t = section(root, "contact", origin);
    if (!t) throw SceneError(origin + ": missing required table [contact]");
    top.has("contact");
    TableReader r(*t, "contact", origin);
    auto& c = scene.contact;
    c.restitution = r.number("restitution");
    r.within("restitution", c.restitution, 0.0, 1.0, true, false);
    c.friction = r.at_least("friction", r.number_or("friction", 0.0), 0.0);
    const std::string model = r.string("friction_model", "coulomb");
    if (model == "coulomb")
      c.friction_model = FrictionModel::coulomb_slip;
    else
      r.fail("friction_model", "= \"" + model +
                                   "\" is not a known friction model; allowed: \"coulomb\" "
                                   "(thesis: slip-only Coulomb)");
    c.clip_attractive = r.boolean("clip_attractive", false);
    const bool has_k = r.has("stiffness");
    const bool has_dmax = r.has("delta_max");
    if (has_k == has_dmax)
      r.fail(has_k ? "delta_max" : "stiffness",
             "give exactly one of 'stiffness' (N/m) or 'delta_max' (m, with 'characteristic_speed')");
    if (has_k) {
      c.stiffness = r.positive("stiffness");
      if (r.has("characteristic_speed"))
        r.fail("characteristic_speed", "only meaningful with 'delta_max', not with 'stiffness'");
    } else {
      c.delta_max = r.positive("delta_max");
      c.characteristic_speed = r.positive("characteristic_speed");
    }
    r.refuse_unknown_keys();
  }

  if (const auto* t = section(root, "cohesion", origin)) {
    top.has("cohesion");
    TableReader r(*t, "cohesion", origin);
    scene.cohesion.bond = r.at_least("bond", r.number_or("bond", 0.0), 0.0);
    if (scene.cohesion.bond > 0)
      scene.cohesion.range = r.positive("range");
    else if (r.has("range"))
      scene.cohesion.range = r.positive("range");
    r.refuse_unknown_keys();
  }

  {
    const auto* t = section(root, "integrator", origin);
    if (!t) throw SceneError(origin + ": missing required table [integrator]");
    top.has("integrator");
    TableReader r(*t, "integrator", origin);
    scene.integrator.scheme = r.string("scheme", "position-leapfrog");
    const bool has_dt = r.has("dt");
    const bool has_c = r.has("dt_factor");
    if (has_dt == has_c)
      r.fail(has_dt ? "dt_factor" : "dt", "give exactly one of 'dt' (s) or 'dt_factor' (c in dt = c pi sqrt(m/k))");
    if (has_dt)
      scene.integrator.dt = r.positive("dt");
    else
      scene.integrator.dt_factor = r.positive("dt_factor");
    r.refuse_unknown_keys();
  }

  {
    const auto* t = section(root, "run", origin);
    if (!t) throw SceneError(origin + ": missing required table [run]");
    top.has("run");
    TableReader r(*t, "run", origin);
    scene.run.duration = r.positive("duration");
    scene.run.fps = r.positive("fps");
    scene.run.transient = r.at_least("transient", r.number_or("transient", 0.0), 0.0);
    const auto seed = r.integer("seed", 1);
    if (seed < 0) r.fail("seed", "= " + std::to_string(seed) + " is out of range; allowed: >= 0");
    scene.run.seed = static_cast<std::uint64_t>(seed);
    if (r.has("checkpoint_every")) scene.run.checkpoint_every = r.positive("checkpoint_every");
    if (scene.run.duration * scene.run.fps > max_frames)
      r.fail("fps", "= " + format_number(scene.run.fps) + " with duration " + format_number(scene.run.duration) +
                        " s asks for " + format_number(scene.run.duration * scene.run.fps) +
                        " frames; allowed: at most " + format_number(max_frames));
    if (scene.run.transient >= scene.run.duration)
      r.fail("transient", "= " + format_number(scene.run.transient) + " is out of range; allowed: < run.duration (" +
                              format_number(scene.run.duration) + ")");
    r.refuse_unknown_keys();
  }

  if (const auto* t = section(root, "fill", origin)) {
    top.has("fill");
    TableReader r(*t, "fill", origin);
    FillSpec f;
    const auto count = r.integer("count", 0);
    if (!r.has("count")) r.fail("count", "missing required key (number of grains)");
    if (count < 1 || count > max_grain_count)
      r.fail("count",
             "= " + std::to_string(count) + " is out of range; allowed: [1, " + std::to_string(max_grain_count) + "]");
    f.count = static_cast<int>(count);
    f.radius = r.positive("radius");
    f.spread = r.number_or("spread", 0.0);
    r.within("spread", f.spread, 0.0, 1.0, false, true);
    if (r.has("mass") == r.has("density"))
      r.fail("mass", "give exactly one of 'mass' (kg per grain) or 'density' (areal, kg/m^2)");
    if (r.has("mass"))
      f.mass = r.positive("mass");
    else
      f.density = r.positive("density");
    f.inertia_factor = r.number_or("inertia_factor", 0.5);
    r.within("inertia_factor", f.inertia_factor, 0.0, 1.0, true, false);
    f.settle = r.number_or("settle", 0.0);
    r.within("settle", f.settle, 0.0, 100.0, false, false);
    r.refuse_unknown_keys();
    scene.fill = f;
  }

  if (top.has("grains")) {
    const auto& list = top.raw("grains");
    if (!list.is_array()) throw SceneError(where(list, origin) + "grains must be an array of tables ([[grains]])");
    if (list.as_array().size() > static_cast<std::size_t>(max_grain_count))
      throw SceneError(where(list, origin) + "grains: too many explicit grains; allowed: at most " +
                       std::to_string(max_grain_count));
    std::size_t index = 0;
    for (const auto& g : list.as_array()) {
      if (!g.is_table()) throw SceneError(where(g, origin) + "grains[" + std::to_string(index) + "] must be a table");
      TableReader r(g, "grains[" + std::to_string(index) + "]", origin);
      ExplicitGrain e;
      e.x = r.number("x");
      e.y = r.number("y");
      e.vx = r.number_or("vx", 0.0);
      e.vy = r.number_or("vy", 0.0);
      e.omega = r.number_or("omega", 0.0);
      e.radius = r.positive("radius");
      e.mass = r.positive("mass");
      e.inertia_factor = r.number_or("inertia_factor", 0.5);
      r.within("inertia_factor", e.inertia_factor, 0.0, 1.0, true, false);
      r.refuse_unknown_keys();
      scene.grains.push_back(e);
      ++index;
    }
  }
  top.refuse_unknown_keys();

  if (!scene.fill && scene.grains.empty())
    throw SceneError(origin + ": no grains: give a [fill] table or [[grains]] tables");
  if (scene.fill && !scene.grains.empty()) throw SceneError(origin + ": give either [fill] or [[grains]], not both");
  if (scene.fill && !scene.drum)
    throw SceneError(origin + ": [fill] generates grains inside the drum and needs a [drum] table");

  // Derived values that depend on the grains.
  const double m = scene.reference_mass();
  if (scene.contact.delta_max) {
    const double v = *scene.contact.characteristic_speed;
    scene.contact.stiffness = m * v * v / (*scene.contact.delta_max * *scene.contact.delta_max);
  }
  if (scene.integrator.dt_factor)
    scene.integrator.dt = *scene.integrator.dt_factor * std::numbers::pi * std::sqrt(m / scene.contact.stiffness);
  if (scene.run.fps * scene.integrator.dt > 1.0)
    throw SceneError(origin + ": run.fps = " + format_number(scene.run.fps) +
                     " is out of range; allowed: at most one frame per step, 1/integrator.dt = " +
                     format_number(1.0 / scene.integrator.dt));
  if (scene.run.duration / scene.integrator.dt > 1e13)
    throw SceneError(origin + ": run.duration / integrator.dt = " +
                     format_number(scene.run.duration / scene.integrator.dt) + " steps; allowed: at most 1e13");
  if (scene.fill && scene.drum->radius / scene.fill->radius > 1e5)
    throw SceneError(origin + ": drum.radius / fill.radius = " +
                     format_number(scene.drum->radius / scene.fill->radius) + " is out of range; allowed: at most 1e5");
  if (scene.drum && scene.max_radius() >= scene.drum->radius)
    throw SceneError(origin + ": drum.radius = " + format_number(scene.drum->radius) +
                     " m is not larger than the largest grain radius " + format_number(scene.max_radius()) + " m");
  return scene;
}

}  // namespace

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw SceneError("--set '" + text + "': expected section.key=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

namespace {
Scene load(const std::string& text, const std::string& origin, const std::vector<Override>& overrides) {
  if (const auto problem = toml_text_problem(text)) throw SceneError(origin + ": " + *problem);
  toml::value root;
  try {
    std::istringstream in(text);
    root = toml::parse(in, origin);
  } catch (const toml::syntax_error& e) {
    throw SceneError(std::string("TOML syntax error in ") + e.what());
  } catch (const std::exception& e) {
    throw SceneError(std::string("cannot read ") + origin + ": " + e.what());
  }
  for (const auto& o : overrides) apply_override(root, o);
  try {
    return build(root, origin);
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {
    throw SceneError(origin + ": " + e.what());
  }
}
}  // namespace

Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError("cannot open scene file '" + file.string() + "'");
  std::stringstream text;
  text << in.rdbuf();
  return load(text.str(), file.string(), overrides);
}

Scene load_scene_from_string(const std::string& toml_text, const std::vector<Override>& overrides,
                             const std::string& origin) {
  return load(toml_text, origin, overrides);
}

}  // namespace drumdem
