// Scene files: every key read, every bad value refused with the key, the value and the range.
#include <boost/test/unit_test.hpp>

#include "test_support.hpp"

#include <cmath>
#include <filesystem>
#include <string>

#include "integrators/integrators.hpp"
#include "physics/kernel_factory.hpp"
#include "scene/initial_state.hpp"
#include "scene/scene.hpp"
#include "scene/scene_json.hpp"

using namespace drumdem;

namespace {

const std::string drum_scene = R"(
name = "small"
gravity = 9.81
[drum]
radius = 0.01
rpm = 30
[fill]
count = 100
radius = 5e-4
spread = 0.1
mass = 4e-6
[contact]
stiffness = 200.0
restitution = 0.9
friction = 0.6
[integrator]
scheme = "position-leapfrog"
dt = 5e-6
[run]
duration = 0.1
fps = 10
seed = 3
)";

const std::string pair_scene = R"(
gravity = 0
[contact]
stiffness = 200.0
restitution = 0.9
[integrator]
dt = 5e-6
[run]
duration = 0.01
fps = 100
[[grains]]
x = -6e-4
y = 0
vx = 0.1
radius = 5e-4
mass = 4e-6
[[grains]]
x = 6e-4
y = 0
radius = 5e-4
mass = 4e-6
)";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  std::vector<Override> overrides;
  for (const auto& s : sets) overrides.push_back(parse_override(s));
  try {
    const Scene scene = load_scene_from_string(text, overrides, "test.toml");
    make_integrator(scene.integrator.scheme);
    initial_grains(scene);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

BOOST_AUTO_TEST_SUITE(scene)

BOOST_AUTO_TEST_CASE(valid_scenes_load_with_every_value) {
  const Scene s = load_scene_from_string(drum_scene);
  BOOST_TEST(s.name == "small");
  BOOST_TEST(s.drum->radius == 0.01);
  BOOST_TEST(s.drum->rpm == 30.0);
  BOOST_TEST(s.fill->count == 100);
  BOOST_TEST(s.contact.friction == 0.6);
  BOOST_TEST(s.integrator.dt == 5e-6);
  BOOST_TEST(s.run.seed == 3u);
  BOOST_TEST(!s.cohesion.enabled());
  const Grains g = initial_grains(s);
  BOOST_TEST(g.size() == 100u);
}

BOOST_AUTO_TEST_CASE(shipped_scenes_load) {
  for (const char* name : {"thesis-drum", "thesis-drum-cohesive", "two-grain"}) {
    const Scene s = load_scene(std::string(DRUMDEM_SOURCE_DIR "/scenes/") + name + ".toml");
    BOOST_TEST(s.integrator.dt == 5e-6);
    BOOST_TEST(s.contact.stiffness == 200.0);
  }
  const Scene thesis = load_scene(DRUMDEM_SOURCE_DIR "/scenes/thesis-drum.toml");
  BOOST_TEST(thesis.fill->count == 4000);
  BOOST_TEST(thesis.contact.restitution == 0.9);
  BOOST_TEST(thesis.contact.friction == 0.6);
  BOOST_TEST(thesis.drum->rpm == 30.0);
  BOOST_TEST(load_scene(DRUMDEM_SOURCE_DIR "/scenes/thesis-drum-cohesive.toml").cohesion.bond == 10.0);
  const Grains g = initial_grains(thesis);
  BOOST_TEST(g.size() == 4000u);
}

// drum.spin_up reaches the kernel's wall (physics/kernel_factory.cpp); 0 when not given.
BOOST_AUTO_TEST_CASE(the_drum_spin_up_reaches_the_kernels_wall) {
  const Scene ramped = load_scene(DRUMDEM_SOURCE_DIR "/scenes/small-drum.toml", {parse_override("drum.spin_up=0.25")});
  BOOST_TEST(ramped.drum->spin_up == 0.25);
  BOOST_TEST(kernel_settings(ramped).wall->spin_up == 0.25);
  BOOST_TEST(kernel_settings(ramped).wall->angular_velocity == ramped.drum->angular_velocity());
  BOOST_TEST(kernel_settings(load_scene(DRUMDEM_SOURCE_DIR "/scenes/small-drum.toml")).wall->spin_up == 0.0);
}

BOOST_AUTO_TEST_CASE(overrides_set_any_key) {
  const Scene s = load_scene_from_string(
      drum_scene, {parse_override("contact.restitution=0.5"), parse_override("integrator.scheme=euler"),
                   parse_override("cohesion.bond=10"), parse_override("cohesion.range=5e-4"),
                   parse_override("gravity=0"), parse_override("run.seed=9")});
  BOOST_TEST(s.contact.restitution == 0.5);
  BOOST_TEST(s.integrator.scheme == "euler");
  BOOST_TEST(s.cohesion.bond == 10.0);
  BOOST_TEST(s.gravity == 0.0);
  BOOST_TEST(s.run.seed == 9u);
  BOOST_CHECK_THROW(parse_override("contact.restitution"), SceneError);
}

BOOST_AUTO_TEST_CASE(stiffness_from_delta_max_and_dt_from_factor) {
  std::string soft = drum_scene;
  soft.replace(soft.find("stiffness = 200.0"), 17, "");
  soft.replace(soft.find("dt = 5e-6"), 9, "");
  const Scene s = load_scene_from_string(
      soft, {parse_override("contact.delta_max=5e-6"), parse_override("contact.characteristic_speed=0.5"),
             parse_override("integrator.dt_factor=0.05")});
  BOOST_TEST(s.contact.stiffness == 4e-6 * 0.25 / (5e-6 * 5e-6), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(s.integrator.dt == 0.05 * 3.141592653589793 * std::sqrt(4e-6 / s.contact.stiffness),
             boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(bad_values_name_key_value_and_range) {
  struct Case {
    std::vector<std::string> sets;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {{"contact.restitution=1.5"}, {"contact.restitution = 1.5", "allowed: (0, 1]"}},
      {{"contact.restitution=0"}, {"contact.restitution = 0", "allowed: (0, 1]"}},
      {{"contact.friction=-0.1"}, {"contact.friction = -0.1", "allowed: >= 0"}},
      {{"cohesion.bond=-1"}, {"cohesion.bond = -1", "allowed: >= 0"}},
      {{"cohesion.bond=5", "cohesion.range=0"}, {"cohesion.range = 0", "allowed: > 0"}},
      {{"cohesion.bond=5"}, {"cohesion.range", "missing required key"}},
      {{"integrator.dt=0"}, {"integrator.dt = 0", "allowed: > 0"}},
      {{"integrator.dt=-1e-6"}, {"integrator.dt = -1e-06", "allowed: > 0"}},
      {{"fill.radius=0"}, {"fill.radius = 0", "allowed: > 0"}},
      {{"fill.mass=-4e-6"}, {"fill.mass = -4e-06", "allowed: > 0"}},
      {{"fill.count=100000"}, {"fill.count = 100000", "do not fit in the drum", "allowed: at most"}},
      {{"fill.count=1000000000"}, {"fill.count = 1000000000", "allowed: [1, 2000000]"}},
      {{"drum.radius=4e-4"}, {"drum.radius = 4e-04", "not larger than the largest grain radius"}},
      {{"run.duration=-1"}, {"run.duration = -1", "allowed: > 0"}},
      {{"run.fps=1e9"}, {"run.fps = 1e+09", "asks for 1e+08 frames; allowed: at most 1e+06"}},
      {{"run.duration=nan"}, {"run.duration = nan", "finite"}},
      {{"gravity=inf"}, {"gravity = inf", "finite"}},
      {{"contact.stiffness=\"soft\""}, {"contact.stiffness", "expected a number"}},
      {{"integrator.scheme=rk4"},
       {"integrator.scheme = \"rk4\"",
        "euler|trapezoid|velocity-leapfrog|position-leapfrog|velocity-leapfrog-predicted|position-leapfrog-predicted"}},
      {{"contact.colour=3"}, {"unknown key 'contact.colour'"}},
      {{"speed=3"}, {"unknown key 'speed'"}},
      {{"contact.friction_model=\"cundall\""}, {"contact.friction_model", "allowed: \"coulomb\""}},
      {{"integrator.dt_factor=0.05"}, {"exactly one of 'dt'"}},
      {{"contact.delta_max=1e-5"}, {"exactly one of 'stiffness'"}},
  };
  for (const auto& c : cases) {
    const std::string message = error_of(drum_scene, c.sets);
    BOOST_TEST_CONTEXT("--set " << c.sets.back() << " -> " << message) {
      BOOST_TEST(!message.empty());
      for (const auto& e : c.expected) BOOST_TEST(contains(message, e));
    }
  }
}

BOOST_AUTO_TEST_CASE(missing_tables_and_keys) {
  BOOST_TEST(contains(error_of("gravity = 0\n"), "missing required table [contact]"));
  BOOST_TEST(contains(error_of(R"([contact]
stiffness = 1
restitution = 1
[integrator]
dt = 1e-5
[run]
fps = 1
)"),
                      "run.duration: missing required key"));
  std::string no_restitution = drum_scene;
  no_restitution.replace(no_restitution.find("restitution = 0.9"), 17, "");
  BOOST_TEST(contains(error_of(no_restitution), "contact.restitution: missing required key"));
}

BOOST_AUTO_TEST_CASE(syntax_error_names_the_line) {
  const std::string broken = "gravity = 9.81\n[drum]\nradius = = 0.05\n";
  const std::string message = error_of(broken);
  BOOST_TEST(contains(message, "TOML syntax error"));
  BOOST_TEST(contains(message, " 3 |"));  // toml11 shows the offending line with its number
}

BOOST_AUTO_TEST_CASE(explicit_grains_are_checked_against_the_drum_and_each_other) {
  const std::string drum = "[drum]\nradius = 0.01\n";
  BOOST_TEST(
      contains(error_of(pair_scene + drum, {"grains=[{x=0.02, y=0, radius=5e-4, mass=4e-6}]"}), "outside the drum"));
  BOOST_TEST(contains(error_of(pair_scene + drum, {"grains=[{x=0.0099, y=0, radius=5e-4, mass=4e-6}]"}),
                      "grains[0] overlaps the drum wall by 80% of its radius; allowed: at most 20%"));
  // 10% overlap between grains: a valid saved pile; 30%: refused.
  BOOST_TEST(error_of(pair_scene,
                      {"grains=[{x=0, y=0, radius=5e-4, mass=4e-6}, {x=9.5e-4, y=0, radius=5e-4, mass=4e-6}]"}) == "");
  BOOST_TEST(contains(
      error_of(pair_scene, {"grains=[{x=0, y=0, radius=5e-4, mass=4e-6}, {x=8.5e-4, y=0, radius=5e-4, mass=4e-6}]"}),
      "grains[0] and grains[1] overlap by 30% of the smaller radius; allowed: at most 20%"));
  BOOST_TEST(contains(error_of(pair_scene, {"grains=[{x=0, y=0, radius=-5e-4, mass=4e-6}]"}),
                      "grains[0].radius = -5e-04 is out of range; allowed: > 0"));
  BOOST_TEST(contains(error_of(pair_scene, {"grains=[{x=0, y=0, radius=5e-4, mass=0}]"}), "grains[0].mass = 0"));
  std::string fill_without_drum = drum_scene;
  fill_without_drum.replace(fill_without_drum.find("[drum]"), 30, "");
  BOOST_TEST(contains(error_of(fill_without_drum), "[fill] generates grains inside the drum and needs a [drum] table"));
}

BOOST_AUTO_TEST_CASE(fill_is_overlap_free_and_seeded) {
  const Scene s = load_scene_from_string(drum_scene);
  const Grains a = initial_grains(s);
  const Grains b = initial_grains(s);
  BOOST_TEST(a.x == b.x);
  BOOST_TEST(a.radius == b.radius);
  const Grains c = initial_grains(load_scene_from_string(drum_scene, {parse_override("run.seed=4")}));
  BOOST_TEST(a.radius != c.radius);
  for (std::size_t i = 0; i < a.size(); ++i) {
    BOOST_TEST(a.radius[i] >= 4.5e-4);
    BOOST_TEST(a.radius[i] <= 5.5e-4);
    BOOST_TEST(std::hypot(a.x[i], a.y[i]) + a.radius[i] <= 0.01);
    for (std::size_t j = i + 1; j < a.size(); ++j)
      BOOST_TEST(std::hypot(a.x[i] - a.x[j], a.y[i] - a.y[j]) >= a.radius[i] + a.radius[j]);
  }
}

// A scene file parsed once and loaded with one set of overrides after another (as a study
// checks its points) gives what load_scene gives for each, and no set carries over to the next.
BOOST_AUTO_TEST_CASE(a_scene_parsed_once_loads_as_load_scene_with_each_set_of_overrides) {
  const std::filesystem::path file = DRUMDEM_SOURCE_DIR "/scenes/thesis-drum.toml";
  const ParsedSceneFile parsed(file);
  const std::vector<std::vector<std::string>> sets = {
      {}, {"fill.count=50", "run.seed=3"}, {"integrator.dt=1e-6", "contact.restitution=0.5"}, {}};
  for (const auto& set : sets) {
    std::vector<Override> overrides;
    for (const auto& o : set) overrides.push_back(parse_override(o));
    BOOST_TEST(scene_to_json(parsed.load(overrides)).dump() == scene_to_json(load_scene(file, overrides)).dump());
  }
  BOOST_TEST(scene_to_json(parsed.load()).dump() !=
             scene_to_json(parsed.load({parse_override("fill.count=50")})).dump());
  BOOST_CHECK_THROW(ParsedSceneFile(DRUMDEM_SOURCE_DIR "/scenes/no-such-scene.toml"), SceneError);
}

BOOST_AUTO_TEST_SUITE_END()
