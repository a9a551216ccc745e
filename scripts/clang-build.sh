#!/usr/bin/env bash
# The second compiler: builds everything with clang++ (Release, warnings as errors: the `clang`
# preset of CMakePresets.json) into build-clang/ and runs the unit tests (ctest -L unit) from
# that build. A warning fails the job. Not in CI since the sanitizer build (scripts/sanitize.sh)
# became the clang++ -Werror build; kept for a local optimised clang check.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh clang
cmake --build --preset clang -j"$(nproc)"
ctest --preset clang -j"$(nproc)"
