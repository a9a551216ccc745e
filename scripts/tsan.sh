#!/usr/bin/env bash
# The ThreadSanitizer job, any report fatal: the force kernel's threaded passes (contact history,
# re-sorting) on 1, 2 and 3 threads (tests/tsan_kernel.cpp), and a two-point study on two jobs,
# whose workers are std::threads (tests/tsan/two-points-at-once.toml). Built with clang++ into
# build-tsan/ (the `tsan` presets: the kernel's check and the drumdem binary, no other test), run
# with libomp's Archer tool for any OpenMP region (the kernel's threads are its own team,
# std::thread and atomics, which TSan sees without help). A race planted on purpose
# in the study's workers: scripts/mutations/tsan/ (git apply it, run this, see it fail).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh tsan
cmake --build --preset tsan -j"$(nproc)"
ctest --preset tsan
