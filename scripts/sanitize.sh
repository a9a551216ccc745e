#!/usr/bin/env bash
# The sanitizer job: builds drumdem with clang++ (warnings as errors: CI's second compiler),
# AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ and runs the unit and
# verification tests under them (the full catalogue, in test_regression (label regression), and
# the long SIGINT/SIGKILL resume tests run in the release build only: under ASan they took 395,
# 158, 119 and 60 s; the quick catalogue and test_restart's SIGKILL resume test, 57 s, run here
# and cover the checkpoint and resume path under the sanitizers). Any report fails the
# job. The build is the `asan-ubsan` configure preset of CMakePresets.json (-O1 -g1: line numbers
# in reports at a fraction of -O2 -g's compile time; no benchmark); the run is the `asan-ubsan`
# test preset (labels unit|verification; ASAN_OPTIONS detect_leaks=1:abort_on_error=1:
# strict_string_checks=1, UBSAN_OPTIONS print_stacktrace=1:halt_on_error=1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/configure.sh asan-ubsan
cmake --build --preset asan-ubsan -j"$(nproc)"
ctest --preset asan-ubsan -j"$(nproc)"
