#pragma once
#include <filesystem>

namespace drumdem {

struct VerifyOptions {
  std::filesystem::path out = "runs/verify";  // under runs/ (ignored by git), not the source tree
  bool quick = false;
  std::filesystem::path write_golden;  // regenerate the regression golden file
};

// `drumdem verify`: returns 0 when every check passes, 1 otherwise.
int verify_command(const VerifyOptions& options);

}  // namespace drumdem
