#!/usr/bin/env bash
# The main job: builds drumdem, then runs a short stretch (1 s simulated) of the thesis drum
# (scenes/thesis-drum.toml: 4000 grains, 30 rpm) into runs/thesis-drum: frames (CSV and
# ParaView), run.json and snapshot.png. About a minute and a half on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/app/drumdem run scenes/thesis-drum.toml --out runs/thesis-drum --force \
  --set run.duration=1.0 --set run.transient=0.5
echo "main job done: runs/thesis-drum/snapshot.png, runs/thesis-drum/frames.pvd (ParaView), runs/thesis-drum/run.json"
