#pragma once
// A scene: everything one run needs, read from a TOML file (see scenes/*.toml and README.md
// for every key). Values are SI. Parsing validates every value and throws SceneError naming the
// key, the value and the allowed range before anything is written.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/frame_format.hpp"

namespace drumdem {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ExplicitGrain {
  double x = 0, y = 0, vx = 0, vy = 0, omega = 0;
  double radius = 0, mass = 0;
  double inertia_factor = 0.5;
};

// Generated polydisperse fill of the drum (needs a drum).
struct FillSpec {
  int count = 0;
  double radius = 0;            // mean radius, m
  double spread = 0;            // relative half-width of the uniform radius distribution
  double mass = 0;              // fixed mass per grain, kg (thesis), or 0 when density is used
  double density = 0;           // areal density, kg/m^2 (mass = density * pi r^2), or 0
  double inertia_factor = 0.5;  // I = factor * m r^2 (1/2: disk, 2/5: sphere)
  // Seconds of settling before t = 0: the lattice fill falls into a pile in the stopped drum,
  // with the scene's contact law but without cohesion, so a cohesive scene starts from a
  // packed pile instead of a gapped lattice that cohesion would snap shut. 0 = start at once.
  double settle = 0;
};

struct DrumSpec {
  double radius = 0;                // m
  double rpm = 0;                   // counter-clockwise positive
  double spin_up = 0;               // s from rest to rpm, linearly from t = 0 (0: at full speed from t = 0)
  double angular_velocity() const;  // rad/s, at full speed
};

// coulomb_slip: the thesis's slip-only Coulomb law (no force at zero slip); cundall_strack:
// a tangential spring with history capped by Coulomb (static friction; MODEL.md §3b).
enum class FrictionModel { coulomb_slip, cundall_strack };
const char* friction_model_key(FrictionModel model);  // "coulomb", "cundall-strack"

struct ContactSpec {
  double stiffness = 0;                        // k_n, N/m (given, or from delta_max)
  std::optional<double> delta_max;             // m, when the stiffness comes from the allowed overlap
  std::optional<double> characteristic_speed;  // m/s, with delta_max
  double restitution = 1;                      // epsilon in (0, 1]
  double friction = 0;                         // mu >= 0
  FrictionModel friction_model = FrictionModel::coulomb_slip;
  // cundall-strack only: k_t given in N/m, or as k_t / k_n (LAMMPS's default 2/7), and
  // eta_t / eta_n (default 1/2).
  std::optional<double> tangential_stiffness_value;  // N/m
  double tangential_stiffness_ratio = 2.0 / 7.0;
  double tangential_damping_ratio = 0.5;
  bool clip_attractive = false;  // clip an attractive spring+dashpot force to 0 (off: thesis)
  // An overlap beyond this fraction of the smaller radius stops the run as a fault (a contact too
  // soft for its load, or a step too coarse); run.json reports the largest overlap reached.
  double overlap_fault_fraction = 0.2;
  double tangential_stiffness() const {  // k_t, N/m
    return tangential_stiffness_value ? *tangential_stiffness_value : tangential_stiffness_ratio * stiffness;
  }
};

// Rolling resistance (EPSD, Ai et al. 2011; MODEL.md §3b), on top of static friction.
struct RollingSpec {
  double friction = 0;   // mu_r >= 0; 0 = off
  double damping = 0.3;  // zeta_r, the rolling mode's damping ratio
  bool enabled() const { return friction > 0; }
};

struct CohesionSpec {
  double bond = 0;   // Bo = F_c / (m g); 0 = off
  double range = 0;  // p, surface-to-surface, m
  bool enabled() const { return bond > 0; }
};

struct IntegratorSpec {
  std::string scheme = "position-leapfrog";
  double dt = 0;                    // s (given, or from dt_factor)
  std::optional<double> dt_factor;  // c in dt = c pi sqrt(m/k)
};

struct RunSpec {
  double duration = 0;   // simulated seconds
  double fps = 0;        // frames per simulated second
  double transient = 0;  // seconds the analysis skips
  std::uint64_t seed = 1;
  // Simulated seconds between checkpoints; unset: after every frame (and, always, every five
  // minutes of wall time, at the end, and on SIGINT/SIGTERM).
  std::optional<double> checkpoint_every;
  // Threads of the kernel (1 to 1024); unset: every core. The results do not depend on it.
  // drumdem run --threads overrides it.
  std::optional<int> threads;
  FrameFormat frame_format = FrameFormat::csv;  // "csv" or "vtk" (binary .vtp frames)
  // Steps between re-sorts of the grains into cell order in memory (core/grain_order.hpp); 0:
  // never. Invisible in every output (frames, analyses, diagnostics name grains by id), but it
  // sets the order forces are summed in, so it belongs to a run's identity like dt.
  std::uint64_t sort_every = default_sort_every;
  static constexpr std::uint64_t default_sort_every = 1000;
};

struct Scene {
  std::string name;
  std::optional<DrumSpec> drum;
  double gravity = 9.81;  // m/s^2 along -y, 0 = off
  ContactSpec contact;
  CohesionSpec cohesion;
  RollingSpec rolling;
  IntegratorSpec integrator;
  RunSpec run;
  std::optional<FillSpec> fill;
  std::vector<ExplicitGrain> grains;

  // Mass the thesis's formulas use (k from delta_max, dt from c, F_c = Bo m g): the fill's
  // fixed or mean mass, or the mean of the explicit grains.
  double reference_mass() const;
  double max_radius() const;
  double cohesion_force() const { return cohesion.bond * reference_mass() * gravity_for_bond(); }
  // Bo is defined with g; a scene without gravity still uses 9.81 to turn Bo into a force.
  double gravity_for_bond() const { return gravity > 0 ? gravity : 9.81; }
};

// One "--set section.key=value" override; value is TOML (a bare word is read as a string).
struct Override {
  std::string key;
  std::string value;
};
Override parse_override(const std::string& text);
std::vector<Override> parse_overrides(const std::vector<std::string>& texts);

// Reads, applies the overrides, validates, resolves stiffness and dt. Throws SceneError.
Scene load_scene(const std::filesystem::path& file, const std::vector<Override>& overrides = {});
Scene load_scene_from_string(const std::string& toml_text, const std::vector<Override>& overrides = {},
                             const std::string& origin = "scene");

// A scene file read and parsed once, then loaded with many sets of overrides: a study checks
// every point's scene before it runs any, and parsing the same file for each of hundreds of
// points dominated that check (measured under the fuzzer's sanitizers: 23 ms a point, 7 s for
// the 306 points of studies/thesis-section4.toml). Each load() gives what load_scene(file,
// overrides) gives.
class ParsedSceneFile {
 public:
  explicit ParsedSceneFile(const std::filesystem::path& file);  // throws SceneError
  Scene load(const std::vector<Override>& overrides = {}) const;

 private:
  struct Document;
  std::string origin_;
  std::shared_ptr<const Document> document_;
};

}  // namespace drumdem
