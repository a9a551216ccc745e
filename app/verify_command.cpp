#include "app/verify_command.hpp"

#include <chrono>
#include <cstdio>

#include "io/atomic_file.hpp"
#include "studies/verification_report.hpp"
#include "verification/golden.hpp"

namespace drumdem {

int verify_command(const VerifyOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const Verification v = run_verification({options.quick});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  print_verification_table(v);
  write_verification_report(v, options.out, options.quick, seconds);
  if (!options.write_golden.empty()) {
    write_file_atomically(options.write_golden, golden_from(v).dump(1) + "\n");
    std::printf("golden file written: %s\n", options.write_golden.c_str());
  }
  int failed = 0, total = 0;
  for (const auto& l : v.ladders) failed += !l.pass, ++total;
  for (const auto& c : v.checks) failed += !c.pass, ++total;
  std::printf("\ndrumdem verify: %d of %d passed (%.1f s); report: %s\n", total - failed, total, seconds,
              (options.out / "report.md").c_str());
  return failed == 0 ? 0 : 1;
}

}  // namespace drumdem
