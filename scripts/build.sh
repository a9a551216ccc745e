#!/usr/bin/env bash
# Installs the dependencies (Debian packages) and builds drumdem (Release, the `release` preset
# of CMakePresets.json) into build/: everything, or only the targets named (scripts/main-job.sh
# builds just the drumdem binary).
# Warnings are errors when DRUMDEM_WERROR=ON is in the environment (CI: DRUMDEM_WERROR=ON bash
# scripts/test.sh); otherwise, and by default, they are only warnings, so a compiler version that
# warns about something new never blocks the build. Read at every configure, never sticky.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh release -DDRUMDEM_WERROR="${DRUMDEM_WERROR:-OFF}"
if [ $# -gt 0 ]; then
  for target in "$@"; do cmake --build --preset release -j"$(nproc)" --target "$target"; done
else
  cmake --build --preset release -j"$(nproc)"
fi
