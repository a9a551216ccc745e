#pragma once
// Writes what `drumdem verify` measured: verify.json (every number), report.md with gnuplot
// figures (convergence, delta(t) overlay), and the console table.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "verification/catalogue.hpp"

namespace drumdem {

nlohmann::ordered_json verification_json(const Verification& v, bool quick);
void print_verification_table(const Verification& v);
void write_verification_report(const Verification& v, const std::filesystem::path& directory, bool quick,
                               double seconds);

}  // namespace drumdem
