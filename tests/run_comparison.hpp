#pragma once
// Comparing a run with its straight twin, for the restart and fault tests.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

inline nlohmann::json manifest(const fs::path& run) { return nlohmann::json::parse(slurp(run / "run.json")); }

// Every file of a straight run's frames/ and frames.pvd, compared byte for byte, and the largest
// overlap its run.json reports (a resume carries it from the checkpoint).
inline void expect_same_run(const fs::path& straight, const fs::path& other, int frames = 101) {
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(straight / "frames")) {
    const fs::path twin = other / "frames" / entry.path().filename();
    BOOST_TEST_REQUIRE(fs::exists(twin), twin);
    BOOST_TEST(slurp(entry.path()) == slurp(twin), entry.path().filename());
    ++compared;
  }
  BOOST_TEST(compared == 2 * frames + 1);  // every frame as .csv and .vtp, and index.csv
  BOOST_TEST(slurp(straight / "frames.pvd") == slurp(other / "frames.pvd"));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(other / "frames")) files += entry.is_regular_file();
  BOOST_TEST(files == compared);  // nothing extra, no temporary left behind
  BOOST_TEST(manifest(straight)["largest_overlap"].dump() == manifest(other)["largest_overlap"].dump());
}

// Two grains that meet head-on at 0.75 m/s in the first 100 steps (about 14% of a radius at the
// deepest, past the largest-overlap watch threshold of half the fault fraction) and part for good:
// 800 steps, a frame (and a checkpoint) every 100. The small drum's runs never pass that threshold,
// so this is the scene whose run.json has a largest overlap to carry through a resume.
inline const std::string one_collision_scene = R"(
name = "one collision"
gravity = 0
[contact]
stiffness = 200.0
restitution = 0.9
[integrator]
dt = 5e-6
[run]
duration = 0.004
fps = 2000
[[grains]]
x = -0.00055
y = 0
vx = 0.375
radius = 5e-4
mass = 4e-6
[[grains]]
x = 0.00055
y = 0
vx = -0.375
radius = 5e-4
mass = 4e-6
)";
