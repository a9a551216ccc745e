#!/usr/bin/env bash
# Compares two builds of a benchmark on this machine's drifting speed: runs them alternately,
# ROUNDS times, and prints each run's items per second (millions), one column per benchmark the
# filter matches. A ratio is only meaningful within a round: the host's speed drifts by 20-30 %
# between minutes.
#
#   bash scripts/bench-ab.sh FILTER ROUNDS BINARY_A BINARY_B
#   e.g. bash scripts/bench-ab.sh 'friction_laws/' 3 /tmp/drum_throughput.before build/bench/drum_throughput
set -euo pipefail
if [ $# -ne 4 ]; then
  echo "usage: bash scripts/bench-ab.sh FILTER ROUNDS BINARY_A BINARY_B" >&2
  exit 2
fi
filter=$1 rounds=$2
for binary in "$3" "$4"; do
  [ -x "$binary" ] || { echo "bench-ab: $binary is not an executable" >&2; exit 2; }
done
for round in $(seq "$rounds"); do
  for binary in "$3" "$4"; do
    figures=$("$binary" --benchmark_filter="$filter" --benchmark_repetitions=1 2>/dev/null |
      grep '_median' | sed -E 's/.*items_per_second=([0-9.]+)M.*/\1/' | tr '\n' ' ' || true)
    [ -n "$figures" ] || { echo "bench-ab: $binary ran no benchmark matching '$filter'" >&2; exit 1; }
    echo "round $round  $binary  $figures"
  done
done
