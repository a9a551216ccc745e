#!/usr/bin/env bash
# Installs the dependencies (Debian packages) and builds drumdem (Release) into build/:
# everything, or only the targets named (scripts/main-job.sh builds just the drumdem binary).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
if [ $# -gt 0 ]; then
  for target in "$@"; do cmake --build build -j"$(nproc)" --target "$target"; done
else
  cmake --build build -j"$(nproc)"
fi
