#pragma once
// A settled pile of the small drum (small_drum_scene), the starting state the thread and grain
// order tests run their schemes and re-sorts from.
#include <boost/test/unit_test.hpp>

#include <string>
#include <utility>
#include <vector>

#include "integrators/settling.hpp"
#include "integrators/simulation.hpp"
#include "scene/scene.hpp"
#include "test_support.hpp"

// A run whose frames nobody reads.
struct NoFrames : drumdem::SimulationObserver {
  void frame(const drumdem::Grains&, int, double) override {}
};

// The small drum with `sets`, run from its fill for `duration` seconds at `fps` frames a second:
// its scene and the grains at the end. A fault in the settling fails the test that asked.
inline std::pair<drumdem::Scene, drumdem::Grains> settled_small_drum(const std::vector<drumdem::Override>& sets,
                                                                     const std::string& duration,
                                                                     const std::string& fps) {
  const drumdem::Scene scene = drumdem::load_scene_from_string(small_drum_scene(duration, fps), sets);
  drumdem::Grains g = drumdem::starting_grains(scene);
  NoFrames none;
  BOOST_TEST_REQUIRE(!drumdem::simulate(scene, g, none).fault);
  return {scene, g};
}
