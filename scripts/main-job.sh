#!/usr/bin/env bash
# The main job: builds drumdem, then runs the default study on the thesis drum
# (studies/thesis-drum-quick.toml: 4000 grains, 30 rpm, two schemes x five dts, 3 s each) with
# two runs at a time, into runs/thesis-drum-study/: report.md (recommended dt and what it saves,
# verification summary, work-precision and sensitivity figures, snapshot, velocity profiles),
# study.json, points.csv, and every run under points/. About 8 minutes on 2 cores after the
# build. Interrupted (Ctrl-C), it keeps what is done: run it again to continue.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh drumdem
./build/app/drumdem study studies/thesis-drum-quick.toml --out runs/thesis-drum-study --jobs 2 --select-dt
echo "main job done: runs/thesis-drum-study/report.md"
