#include "verification/golden.hpp"

#include <cmath>
#include <cstdio>

namespace drumdem {

namespace {
double error_at(const Ladder& l, double steps) {
  for (std::size_t k = 0; k < l.steps_per_collision.size(); ++k)
    if (l.steps_per_collision[k] == steps) return l.error[k];
  return NAN;
}
}  // namespace

std::string ladder_key(const Ladder& l) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "%s/%s/%s/eps=%.2f/phase=%.2f", l.problem.c_str(), l.metric.c_str(),
                l.scheme.c_str(), l.restitution, l.onset_phase);
  return buffer;
}

nlohmann::ordered_json golden_from(const Verification& v) {
  nlohmann::ordered_json j;
  j["about"] =
      "drumdem accuracy regression: errors at fixed steps per collision and fitted orders of every verification ladder";
  j["error_tolerance_relative"] = golden_error_tolerance;
  j["order_tolerance"] = golden_order_tolerance;
  auto& ladders = j["ladders"];
  ladders = nlohmann::ordered_json::object();
  for (const auto& l : v.ladders) {
    nlohmann::ordered_json x;
    for (double n : golden_reference_steps) x["error_N" + std::to_string(static_cast<int>(n))] = error_at(l, n);
    x["order"] = l.fit.valid() ? nlohmann::ordered_json(l.fit.order) : nlohmann::ordered_json(nullptr);
    ladders[ladder_key(l)] = x;
  }
  return j;
}

std::vector<std::string> regressions(const Verification& v, const nlohmann::json& golden) {
  std::vector<std::string> out;
  const double error_tolerance = golden.at("error_tolerance_relative").get<double>();
  const double order_tolerance = golden.at("order_tolerance").get<double>();
  const auto& ladders = golden.at("ladders");
  for (const auto& l : v.ladders) {
    const std::string key = ladder_key(l);
    if (!ladders.contains(key)) {
      out.push_back(key + ": not in the golden file (regenerate it)");
      continue;
    }
    const auto& g = ladders.at(key);
    for (double n : golden_reference_steps) {
      const std::string field = "error_N" + std::to_string(static_cast<int>(n));
      const double was = g.at(field).get<double>(), now = error_at(l, n);
      const std::string at = key + ": error at N = " + std::to_string(static_cast<int>(n));
      if (!(now <= was * (1.0 + error_tolerance) + 1e-15))
        out.push_back(at + " grew from " + std::to_string(was) + " to " + std::to_string(now));
      // An error that vanishes is more often a measurement that stopped measuring (a metric
      // short-circuited, a comparison with itself) than a scheme that became exact.
      else if (now <= golden_vanished_error && was > golden_vanished_error)
        out.push_back(at + " fell from " + std::to_string(was) + " to " + std::to_string(now) +
                      ": a change to explain (regenerate the golden file with the reason), not an improvement");
    }
    const bool had_order = !g.at("order").is_null();
    if (had_order && !l.fit.valid())
      out.push_back(key + ": fitted order " + std::to_string(g.at("order").get<double>()) +
                    " is now no fit at all (errors at round-off or not finite)");
    if (had_order && l.fit.valid() && l.fit.order < g.at("order").get<double>() - order_tolerance)
      out.push_back(key + ": fitted order fell from " + std::to_string(g.at("order").get<double>()) + " to " +
                    std::to_string(l.fit.order));
  }
  return out;
}

}  // namespace drumdem
