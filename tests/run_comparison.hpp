#pragma once
// Comparing a run with its straight twin, for the restart and fault tests.
#include <boost/test/unit_test.hpp>

#include <nlohmann/json.hpp>

#include "test_support.hpp"

// Every file of a straight run's frames/ and frames.pvd, compared byte for byte.
inline void expect_same_frames(const fs::path& straight, const fs::path& other, int frames = 101) {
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
}

inline nlohmann::json manifest(const fs::path& run) { return nlohmann::json::parse(slurp(run / "run.json")); }
