#!/usr/bin/env bash
# The ThreadSanitizer job: the force kernel's threaded passes (contact history, re-sorting) on 1,
# 2 and 3 threads under TSan, any report fatal (tests/tsan_kernel.cpp). Built with clang++ into
# build-tsan/ (the `tsan` presets: only the kernel's library and the check, a few minutes), run with
# libomp's Archer tool, through which TSan sees OpenMP's barriers.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh tsan
cmake --build --preset tsan -j"$(nproc)"
ctest --preset tsan
