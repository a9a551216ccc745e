#!/usr/bin/env bash
# The sanitizer job: builds drumdem with AddressSanitizer and UndefinedBehaviorSanitizer into
# build-asan/ and runs the unit and verification tests under them. Any report fails the job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# -O1 -g1: line numbers in reports at a fraction of -O2 -g's compile time; no benchmark.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON -DDRUMDEM_SANITIZE=ON > /dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd build-asan
ctest --output-on-failure -j"$(nproc)" -L "unit|verification"
