#!/usr/bin/env bash
# The main job: builds drumdem, then runs the default study on the thesis drum
# (studies/friction-models-quick.toml: 4000 grains, 30 rpm, the thesis's slip-only Coulomb
# friction against Cundall-Strack static friction, five dts each, 5 s per run, the last 2 s
# analysed) with two runs at a time, into runs/friction-models-study/: report.md (at a glance: each law's extrapolated limit,
# observed order and GCI, the recommended dt and what a run at it costs; verification summary,
# convergence, work-precision and sensitivity figures, snapshot, velocity profiles), study.json,
# points.csv, and every run under points/. About 15 minutes on 2 cores after the build.
# Interrupted (Ctrl-C), it keeps what is done: run it again to continue.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh drumdem
./build/app/drumdem study studies/friction-models-quick.toml --out runs/friction-models-study --jobs 2 --select-dt
echo "main job done: runs/friction-models-study/report.md"
