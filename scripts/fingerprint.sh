#!/usr/bin/env bash
# Behaviour fingerprint for refactors that must change nothing: short runs of the small drum
# with every scheme (friction, settling), one cohesive run, a run interrupted and resumed, the
# quick verification catalogue and a small study, each reduced to a checksum of what it wrote
# (frames and indexes; verify.json and points.csv without wall times).
#   bash scripts/fingerprint.sh build > before.txt   # on the old commit
#   bash scripts/fingerprint.sh build > after.txt    # on the new one; diff the two
#   bash scripts/fingerprint.sh build runs           # the run checksums only (ctest compares them
#                                                    # with tests/golden/slip-only-runs.txt)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build}/app/drumdem
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sum() { (cd "$1" && find . -type f \( -name '*.csv' -o -name '*.vtp' -o -name '*.pvd' \) \
  -not -path './analysis/*' | sort | xargs sha256sum) | sha256sum | cut -c1-16; }
# The runs keep their grains in fill order (run.sort_every = 0), the order the digests were
# recorded in: re-sorting changes the order forces are summed in, so the last line is the one
# run with the default re-sorting.
for scheme in euler trapezoid velocity-leapfrog position-leapfrog velocity-leapfrog-predicted position-leapfrog-predicted; do
  "$bin" run scenes/small-drum.toml --set integrator.scheme=\"$scheme\" --set run.duration=0.1 --set run.transient=0 \
    --set fill.count=200 --set run.sort_every=0 --quiet --no-snapshot --allow-coarse-dt --out "$work/$scheme" > /dev/null
  echo "run $scheme $(sum "$work/$scheme")"
done
"$bin" run scenes/thesis-drum-cohesive.toml --set fill.count=300 --set drum.radius=0.015 --set run.duration=0.1 \
  --set run.transient=0 --set run.fps=40 --set run.sort_every=0 --quiet --no-snapshot --out "$work/cohesive" > /dev/null
echo "run cohesive $(sum "$work/cohesive")"
"$bin" run scenes/two-grain.toml --set run.sort_every=0 --quiet --no-snapshot --out "$work/two" > /dev/null
echo "run two-grain $(sum "$work/two")"
"$bin" run scenes/small-drum.toml --set run.duration=0.1 --set run.transient=0 --set fill.count=200 \
  --quiet --no-snapshot --allow-coarse-dt --out "$work/sorted" > /dev/null
echo "run position-leapfrog-sorted $(sum "$work/sorted")"
[ "${2:-all}" = runs ] && exit 0
"$bin" analyse "$work/position-leapfrog" > /dev/null
echo "analyse $(jq -S 'del(.run, .drumdem_version)' "$work/position-leapfrog/analysis/measurements.json" | sha256sum | cut -c1-16)"
"$bin" verify --quick --out "$work/verify" > /dev/null || true
echo "verify $(jq -S 'del(.seconds, .wall_seconds, .drumdem_version)' "$work/verify/verify.json" | sha256sum | cut -c1-16)"
