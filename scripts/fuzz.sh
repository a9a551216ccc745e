#!/usr/bin/env bash
# Fuzzes the scene and study parsers and the frame CSV reader with libFuzzer (clang,
# AddressSanitizer, UBSan) for SECONDS in all (default 60, split between the three targets),
# starting from the shipped scenes and studies, the bad-input catalogue and fuzz/frame-seeds/,
# with a TOML dictionary (fuzz/toml.dict) for the parsers and fuzz/csv.dict for the frames. An input
# that takes more than 2 s counts as a finding (a hang), like a crash. Inputs go up to 32 kB:
# enough to pass every limit of src/scene/toml_text.hpp that a document under its size limit
# can pass without being megabytes long (nesting at 17 levels, key parts at 33, key length at
# 257 bytes, keys and values on long lines from about 5 kB; the counts of tables, keys and
# array elements and the size itself take megabytes and are tested by tests/test_bad_input.cpp),
# and no more: toml11 under AddressSanitizer reads valid TOML as slowly as 30 us a byte (32 kB of
# dotted table headers: 1 s), so longer inputs would time out without a bug. A finding leaves
# its input in build-fuzz/artifacts/ and fails the job: add that input to
# tests/fuzz-regressions/ with its NAME.expected (see the README there; replayed by ctest) and
# fix the bug. A longer campaign:
# bash scripts/fuzz.sh 3600
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/install-deps.sh
bash scripts/configure.sh fuzz  # CMakePresets.json: clang++, -O1 -g1, DRUMDEM_FUZZ=ON
cmake --build --preset fuzz -j"$(nproc)"  # the fuzz_scene, fuzz_study and fuzz_frame targets
mkdir -p build-fuzz/artifacts
for target in scene study frame; do
  corpus=build-fuzz/corpus-$target
  mkdir -p "$corpus"
  dict=fuzz/toml.dict
  case $target in
    scene) seeds=(scenes tests/bad-input/scenes tests/fuzz-regressions) ;;
    study) seeds=(studies tests/bad-input/studies) ;;
    frame) seeds=(fuzz/frame-seeds); dict=fuzz/csv.dict ;;
  esac
  for dir in "${seeds[@]}"; do find "$dir" -maxdepth 1 -type f -exec cp {} "$corpus"/ \; ; done
  echo "fuzz_$target: $((seconds / 3)) s"
  ASAN_OPTIONS=detect_leaks=1 ./build-fuzz/fuzz/fuzz_$target "$corpus" -max_total_time=$((seconds / 3)) \
    -max_len=32768 -dict=$dict -timeout=2 -rss_limit_mb=2048 -artifact_prefix=build-fuzz/artifacts/ \
    -print_final_stats=1 2>&1 | tail -n 12
done
echo "fuzzing done: no crash or hang in ${seconds} s"
