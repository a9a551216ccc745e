#pragma once
// Accuracy regression: the errors at fixed steps per collision and the fitted orders of every
// ladder, stored with their tolerances in tests/golden/verification.json. Regenerate it with
//   build/app/drumdem verify --write-golden tests/golden/verification.json
// after a change that is meant to improve accuracy; a change that makes any of them worse
// fails the `regression` tests.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "verification/catalogue.hpp"

namespace drumdem {

// An error may grow by this fraction (floating-point reordering, not accuracy), an order may
// drop by this much, before it counts as a regression.
inline constexpr double golden_error_tolerance = 0.01;
inline constexpr double golden_order_tolerance = 0.05;
inline constexpr double golden_reference_steps[] = {80.0, 1280.0};
// An error at or below this that was above it in the golden file has vanished: a regression
// to explain, not an improvement (the smallest stored error is 3.6e-13).
inline constexpr double golden_vanished_error = 1e-14;

std::string ladder_key(const Ladder& l);
nlohmann::ordered_json golden_from(const Verification& v);
// Every regression, in words; empty when none.
std::vector<std::string> regressions(const Verification& v, const nlohmann::json& golden);

}  // namespace drumdem
