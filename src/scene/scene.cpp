#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <sstream>

#include <toml.hpp>

#include "measure/run_frames.hpp"
#include "scene/toml_reader.hpp"
#include "scene/toml_text.hpp"

namespace drumdem {

const char* friction_model_key(FrictionModel model) {
  return model == FrictionModel::cundall_strack ? "cundall-strack" : "coulomb";
}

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
constexpr std::int64_t max_threads = 1024;
constexpr std::int64_t max_sort_every = 1'000'000'000;

using Reader = TableReader<SceneError>;

void apply_override(toml::value& root, const Override& o) {
  std::vector<std::string> path;
  std::stringstream ss(o.key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw SceneError("--set " + o.key + "=" + o.value + ": empty key component");
    path.push_back(part);
  }
  if (path.empty()) throw SceneError("--set: missing key in '" + o.key + "'");

  if (const auto problem = toml_text_problem(o.value)) throw SceneError("--set " + o.key + ": " + *problem);
  if (const auto problem = toml_structure_problem(o.value, scene_toml_limits, true))
    throw SceneError("--set " + o.key + ": " + *problem);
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

// [grains] from = "FRAME.csv": an earlier run's frame gives the radii, positions, velocities and
// spins (a settled million-grain pile is not a 100-MB list of [[grains]]); the table gives the
// masses (mass per grain, or an areal density) and the inertia factor, as [fill] does. A relative
// path is resolved against the scene file's folder.
void grains_from_frame(Reader& r, const std::string& origin, Scene& scene) {
  if (!r.has("from"))
    r.fail("from", "missing required key (a frame of an earlier run, e.g. \"frames/frame_000040.csv\")");
  const std::string from = r.string("from", "");
  if (r.has("mass") == r.has("density"))
    r.fail("mass", "give exactly one of 'mass' (kg per grain) or 'density' (areal, kg/m^2)");
  const double mass = r.has("mass") ? r.positive("mass") : 0.0;
  const double density = r.has("density") ? r.positive("density") : 0.0;
  const double inertia_factor = r.number_or("inertia_factor", 0.5);
  r.within("inertia_factor", inertia_factor, 0.0, 1.0, true, false);
  r.refuse_unknown_keys();
  std::filesystem::path path = from;
  const std::filesystem::path scene_file = origin;
  std::error_code not_a_file;  // a path the system cannot look up (e.g. too long) is no file, not a crash
  if (path.is_relative() && std::filesystem::is_regular_file(scene_file, not_a_file))
    path = scene_file.parent_path() / path;
  Frame frame;
  try {
    frame = read_frame(path);
  } catch (const FrameError& e) {
    r.fail("from",
           "= \"" + from + "\"" + (path.string() == from ? "" : " (read as " + path.string() + ")") + ": " + e.what());
  }
  if (frame.size() == 0) r.fail("from", "= \"" + from + "\": the frame has no grains");
  if (frame.size() > static_cast<std::size_t>(max_grain_count))
    r.fail("from", "= \"" + from + "\" holds " + std::to_string(frame.size()) + " grains; allowed: at most " +
                       std::to_string(max_grain_count));
  scene.grains.reserve(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const double r_i = frame.radius[i];
    scene.grains.push_back({frame.x[i], frame.y[i], frame.vx[i], frame.vy[i], frame.omega[i], r_i,
                            mass > 0 ? mass : density * std::numbers::pi * r_i * r_i, inertia_factor});
  }
}

Scene build(const toml::value& root, const std::string& origin) {
  if (!root.is_table()) throw SceneError(origin + ": a scene must be a TOML table");
  Scene scene;
  Reader top(root, "", origin);
  scene.name = top.string("name", "unnamed");
  scene.gravity = top.at_least("gravity", top.number_or("gravity", 9.81), 0.0);

  if (const auto* t = top.section("drum")) {
    Reader r(*t, "drum", origin);
    DrumSpec drum;
    drum.radius = r.positive("radius");
    drum.rpm = r.number_or("rpm", 0.0);
    r.within("rpm", drum.rpm, -1e5, 1e5, false, false);
    drum.spin_up = r.number_or("spin_up", 0.0);
    r.within("spin_up", drum.spin_up, 0.0, 1e4, false, false);
    r.refuse_unknown_keys();
    scene.drum = drum;
  }

  {
    const auto* t = top.section("contact");
    if (!t) throw SceneError(origin + ": missing required table [contact]");
    Reader r(*t, "contact", origin);
    auto& c = scene.contact;
    c.restitution = r.number("restitution");
    r.within("restitution", c.restitution, 0.0, 1.0, true, false);
    c.friction = r.at_least("friction", r.number_or("friction", 0.0), 0.0);
    const std::string model = r.string("friction_model", "coulomb");
    if (model == "coulomb")
      c.friction_model = FrictionModel::coulomb_slip;
    else if (model == "cundall-strack")
      c.friction_model = FrictionModel::cundall_strack;
    else
      r.fail("friction_model", "= \"" + model +
                                   "\" is not a known friction model; allowed: \"coulomb\" "
                                   "(thesis: slip-only Coulomb), \"cundall-strack\" (static friction: a tangential "
                                   "spring capped by Coulomb)");
    if (c.friction_model == FrictionModel::cundall_strack) {
      if (r.has("tangential_stiffness") && r.has("tangential_stiffness_ratio"))
        r.fail("tangential_stiffness_ratio",
               "give at most one of 'tangential_stiffness' (N/m) or 'tangential_stiffness_ratio' (k_t / k_n)");
      if (r.has("tangential_stiffness")) c.tangential_stiffness_value = r.positive("tangential_stiffness");
      c.tangential_stiffness_ratio = r.number_or("tangential_stiffness_ratio", 2.0 / 7.0);
      r.within("tangential_stiffness_ratio", c.tangential_stiffness_ratio, 0.0, 1.0, true, false);
      c.tangential_damping_ratio = r.number_or("tangential_damping_ratio", 0.5);
      r.within("tangential_damping_ratio", c.tangential_damping_ratio, 0.0, 1.0, false, false);
    } else {
      for (const char* key : {"tangential_stiffness", "tangential_stiffness_ratio", "tangential_damping_ratio"})
        if (r.has(key)) r.fail(key, "is only meaningful with friction_model = \"cundall-strack\"");
    }
    c.clip_attractive = r.boolean("clip_attractive", false);
    c.overlap_fault_fraction = r.number_or("overlap_fault_fraction", 0.2);
    r.within("overlap_fault_fraction", c.overlap_fault_fraction, 0.0, 1.0, true, true);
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

  if (const auto* t = top.section("cohesion")) {
    Reader r(*t, "cohesion", origin);
    scene.cohesion.bond = r.at_least("bond", r.number_or("bond", 0.0), 0.0);
    if (scene.cohesion.bond > 0)
      scene.cohesion.range = r.positive("range");
    else if (r.has("range"))
      scene.cohesion.range = r.positive("range");
    r.refuse_unknown_keys();
  }

  if (const auto* t = top.section("rolling")) {
    Reader r(*t, "rolling", origin);
    scene.rolling.friction = r.number_or("friction", 0.0);
    r.within("friction", scene.rolling.friction, 0.0, 1.0, false, false);
    scene.rolling.damping = r.number_or("damping", 0.3);
    r.within("damping", scene.rolling.damping, 0.0, 1.0, false, false);
    if (scene.rolling.enabled() &&
        (scene.contact.friction_model != FrictionModel::cundall_strack || !(scene.contact.friction > 0)))
      r.fail("friction",
             "= " + exact_text(scene.rolling.friction) +
                 " needs static friction: contact.friction_model = \"cundall-strack\" with contact.friction > 0");
    r.refuse_unknown_keys();
  }

  {
    const auto* t = top.section("integrator");
    if (!t) throw SceneError(origin + ": missing required table [integrator]");
    Reader r(*t, "integrator", origin);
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
    const auto* t = top.section("run");
    if (!t) throw SceneError(origin + ": missing required table [run]");
    Reader r(*t, "run", origin);
    scene.run.duration = r.positive("duration");
    scene.run.fps = r.positive("fps");
    scene.run.transient = r.at_least("transient", r.number_or("transient", 0.0), 0.0);
    // The seed is checked alone: a study checks each further seed with its first configuration
    // only (studies/study_file.cpp), so a check tying the seed to other keys must change that.
    const auto seed = r.integer("seed", 1);
    if (seed < 0) r.fail("seed", "= " + std::to_string(seed) + " is out of range; allowed: >= 0");
    scene.run.seed = static_cast<std::uint64_t>(seed);
    if (r.has("checkpoint_every")) scene.run.checkpoint_every = r.positive("checkpoint_every");
    const std::string frames = r.string("frame_format", "csv");
    if (frames == "vtk")
      scene.run.frame_format = FrameFormat::vtk;
    else if (frames != "csv")
      r.fail("frame_format",
             "= \"" + frames.substr(0, 40) +
                 "\" is not a frame format; allowed: \"csv\" (text, the default) or \"vtk\" (binary .vtp)");
    if (r.has("threads")) {
      const auto threads = r.integer("threads", 1);
      if (threads < 1 || threads > max_threads)
        r.fail("threads", "= " + std::to_string(threads) + " is out of range; allowed: 1 to " +
                              std::to_string(max_threads) + " (leave it out to use every core)");
      scene.run.threads = static_cast<int>(threads);
    }
    const auto sort_every = r.integer("sort_every", static_cast<std::int64_t>(RunSpec::default_sort_every));
    if (sort_every < 0 || sort_every > max_sort_every)
      r.fail("sort_every", "= " + std::to_string(sort_every) + " is out of range; allowed: 0 (never re-sort) to " +
                               std::to_string(max_sort_every) + " steps");
    scene.run.sort_every = static_cast<std::uint64_t>(sort_every);
    if (scene.run.duration * scene.run.fps > max_frames)
      r.fail("fps", "= " + exact_text(scene.run.fps) + " with duration " + exact_text(scene.run.duration) +
                        " s asks for " + exact_text(scene.run.duration * scene.run.fps) + " frames; allowed: at most " +
                        exact_text(max_frames));
    if (scene.run.transient >= scene.run.duration)
      r.fail("transient", "= " + exact_text(scene.run.transient) + " is out of range; allowed: < run.duration (" +
                              exact_text(scene.run.duration) + ")");
    r.refuse_unknown_keys();
  }

  if (const auto* t = top.section("fill")) {
    Reader r(*t, "fill", origin);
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

  if (top.has("grains") && top.raw("grains").is_table()) {
    Reader r(top.raw("grains"), "grains", origin);
    grains_from_frame(r, origin, scene);
  } else if (top.has("grains")) {
    const auto& list = top.raw("grains");
    if (!list.is_array())
      throw SceneError(
          top.where(list) +
          "grains must be an array of tables ([[grains]]) or one table [grains] with from = \"FRAME.csv\"");
    if (list.as_array().size() > static_cast<std::size_t>(max_grain_count))
      throw SceneError(top.where(list) + "grains: too many explicit grains; allowed: at most " +
                       std::to_string(max_grain_count));
    std::size_t index = 0;
    for (const auto& g : list.as_array()) {
      if (!g.is_table()) throw SceneError(top.where(g) + "grains[" + std::to_string(index) + "] must be a table");
      Reader r(g, "grains[" + std::to_string(index) + "]", origin);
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
    throw SceneError(origin + ": no grains: give a [fill] table, [[grains]] tables or [grains] from = \"FRAME.csv\"");
  if (scene.fill && !scene.grains.empty())
    throw SceneError(origin + ": give either [fill] or [[grains]] / [grains] from, not both");
  // The analysis takes the drum at full speed (its frame's velocities subtract omega_d r).
  if (scene.drum && scene.drum->spin_up > scene.run.transient)
    throw SceneError(origin + ": drum.spin_up = " + exact_text(scene.drum->spin_up) +
                     " s is out of range; allowed: at most run.transient (" + exact_text(scene.run.transient) +
                     " s), so that the analysed frames are all at full speed");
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
    throw SceneError(origin + ": run.fps = " + exact_text(scene.run.fps) +
                     " is out of range; allowed: at most one frame per step, 1/integrator.dt = " +
                     exact_text(1.0 / scene.integrator.dt));
  if (scene.run.duration / scene.integrator.dt > 1e13)
    throw SceneError(origin + ": run.duration / integrator.dt = " +
                     exact_text(scene.run.duration / scene.integrator.dt) + " steps; allowed: at most 1e13");
  if (scene.fill && scene.drum->radius / scene.fill->radius > 1e5)
    throw SceneError(origin + ": drum.radius / fill.radius = " + exact_text(scene.drum->radius / scene.fill->radius) +
                     " is out of range; allowed: at most 1e5");
  if (scene.drum && scene.max_radius() >= scene.drum->radius)
    throw SceneError(origin + ": drum.radius = " + exact_text(scene.drum->radius) +
                     " m is not larger than the largest grain radius " + exact_text(scene.max_radius()) + " m");
  return scene;
}

}  // namespace

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw SceneError("--set '" + text + "': expected section.key=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

std::vector<Override> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<Override> out;
  for (const auto& o : texts) out.push_back(parse_override(o));
  return out;
}

namespace {
Scene load_parsed(toml::value root, const std::string& origin, const std::vector<Override>& overrides) {
  for (const auto& o : overrides) apply_override(root, o);
  try {
    return build(root, origin);
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {
    throw SceneError(origin + ": " + e.what());
  }
}

Scene load(const std::string& text, const std::string& origin, const std::vector<Override>& overrides) {
  return load_parsed(parse_toml<SceneError>(text, origin, scene_toml_limits), origin, overrides);
}
}  // namespace

Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides) {
  const auto text = read_toml_file(file, scene_toml_limits.max_bytes);
  if (!text) throw SceneError("cannot open scene file '" + file.string() + "'");
  return load(*text, file.string(), overrides);
}

struct ParsedSceneFile::Document {
  toml::value root;
};

ParsedSceneFile::ParsedSceneFile(const std::filesystem::path& file) : origin_(file.string()) {
  const auto text = read_toml_file(file, scene_toml_limits.max_bytes);
  if (!text) throw SceneError("cannot open scene file '" + origin_ + "'");
  document_ = std::make_shared<const Document>(Document{parse_toml<SceneError>(*text, origin_, scene_toml_limits)});
}

Scene ParsedSceneFile::load(const std::vector<Override>& overrides) const {
  return load_parsed(document_->root, origin_, overrides);
}

Scene load_scene_from_string(const std::string& toml_text, const std::vector<Override>& overrides,
                             const std::string& origin) {
  return load(toml_text, origin, overrides);
}

}  // namespace drumdem
