#!/usr/bin/env bash
# Builds drumdem and runs every test through ctest (labels: unit, verification).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
