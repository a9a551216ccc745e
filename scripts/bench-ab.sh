#!/usr/bin/env bash
# Compares two builds of a benchmark on this machine's drifting speed: runs them alternately,
# ROUNDS times (A B, then B A, and so on), and prints each run's median items per second for
# every benchmark the filter matches (each benchmark's own Repetitions() gives the median). A
# ratio is only meaningful within a round: the host's speed drifts by 20-30 % between minutes.
#
#   bash scripts/bench-ab.sh FILTER ROUNDS BINARY_A BINARY_B
#   e.g. bash scripts/bench-ab.sh 'friction_laws/' 3 /tmp/drum_throughput.before build/bench/drum_throughput
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: bash scripts/bench-ab.sh FILTER ROUNDS BINARY_A BINARY_B" >&2
  exit 2
fi
filter=$1 rounds=$2 a=$3 b=$4
for binary in "$a" "$b"; do
  [ -x "$binary" ] || { echo "bench-ab: $binary is not an executable" >&2; exit 2; }
done
command -v jq >/dev/null || { echo "bench-ab: needs jq (scripts/install-deps.sh installs it)" >&2; exit 2; }
for round in $(seq "$rounds"); do
  order=("$a" "$b")
  [ $((round % 2)) -eq 0 ] && order=("$b" "$a")
  for binary in "${order[@]}"; do
    figures=$("$binary" --benchmark_filter="$filter" --benchmark_format=json 2>/dev/null |
      jq -r '.benchmarks[] | select(.aggregate_name == "median") | "\(.run_name) \(.items_per_second / 1e6 | . * 1000 | round / 1000)M/s"' || true)
    [ -n "$figures" ] || { echo "bench-ab: $binary ran no benchmark matching '$filter' with a median" >&2; exit 1; }
    echo "round $round  $binary"
    echo "$figures" | sed 's/^/  /'
  done
done
