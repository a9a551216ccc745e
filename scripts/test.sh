#!/usr/bin/env bash
# Builds drumdem (scripts/build.sh) and runs every test through ctest (the `release` test
# preset; labels: unit, verification, regression, study).
# DRUMDEM_WERROR=ON bash scripts/test.sh makes warnings errors (what CI runs; see scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --preset release -j"$(nproc)"
