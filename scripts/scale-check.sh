#!/usr/bin/env bash
# The pipeline at every size (issue 12): for the thesis drum and its scaled-up scenes (4k, 16k,
# 64k, 256k and 1M grains: scenes/thesis-drum*.toml, the same grains, fill fraction and Froude
# number), runs fill -> time loop -> frames -> snapshot -> `drumdem analyse` for a few hundred
# steps, on 1 thread and on every core, and prints for each size:
#   - the time loop's grain-steps per second, as the run reports it (frames at t = 0 and at the
#     end included; bench/drum_throughput's drum_size benchmark times the steps alone, precisely);
#   - the seconds outside the time loop (fill, runaway bound, the two frames, the checkpoint, the
#     snapshot) and per grain;
#   - the largest resident memory of the run and per grain;
#   - the CSV frame's size, and `drumdem analyse`'s seconds and memory on the two frames.
# The grains start from the fill (fill.settle = 0): the jittered lattice, the same locally at every
# size, for STEPS steps (2 ms at the default: the grains fall 20 um, so the state is the same at
# every size). It is not a settled pile: few grains touch yet. A settled million-grain pile would
# cost hours of settling.
#
#   bash scripts/scale-check.sh [STEPS] [SIZES...]    (default: 400; 4k 16k 64k 256k 1m)
#
# Writes build/scale-check/table.csv, table.md and scaling.png (grain-steps/s against grains,
# log-log, one line per thread count). Needs build/app/drumdem (bash scripts/build.sh drumdem).
# About 6 minutes on this 2-core machine at the defaults; 0.6 GB of memory at 1M grains.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-400}
shift || true
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(4k 16k 64k 256k 1m)
drumdem=build/app/drumdem
[ -x "$drumdem" ] || { echo "scale-check: $drumdem is missing: run bash scripts/build.sh drumdem" >&2; exit 1; }
out=build/scale-check
mkdir -p "$out"
cores=$(nproc)
threads_list=(1)
[ "$cores" -gt 1 ] && threads_list+=("$cores")
dt=5e-6

json() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
# Runs the scene for N steps with a frame at t = 0 and at the end; prints "wall_s rss_kB loop_s".
run_for() {
  local scene=$1 steps=$2 threads=$3 dir=$4
  local duration fps
  duration=$(python3 -c "print($steps * $dt)")
  fps=$(python3 -c "print(1 / ($steps * $dt))")
  /usr/bin/time -f "%e %M" -o "$dir.time" "$drumdem" run "$scene" --out "$dir" --force --quiet --no-paraview \
    --threads "$threads" --set fill.settle=0 --set run.transient=0 --set run.duration="$duration" \
    --set run.fps="$fps" > "$dir.log" 2>&1 || { cat "$dir.log" >&2; exit 1; }
  echo "$(cat "$dir.time") $(json "$dir/run.json" wall_seconds)"
}

echo "grains,threads,grain_steps_per_second,outside_loop_s,outside_loop_us_per_grain,max_rss_MB,rss_bytes_per_grain,frame_csv_MB,analyse_s,analyse_rss_MB" > "$out/table.csv"
for size in "${sizes[@]}"; do
  if [ "$size" = 4k ]; then scene=scenes/thesis-drum.toml; else scene=scenes/thesis-drum-$size.toml; fi
  for threads in "${threads_list[@]}"; do
    short=$out/$size-$threads
    short_run=$(run_for "$scene" "$steps" "$threads" "$short")
    read -r wall rss loop_short <<< "$short_run"
    rate=$(json "$short/run.json" grain_steps_per_second)
    grains=$(json "$short/run.json" grains)
    frame_bytes=$(stat -c %s "$short/frames/frame_000001.csv")
    /usr/bin/time -f "%e %M" -o "$short.analyse.time" "$drumdem" analyse "$short" --skip 0 > "$short.analyse.log" 2>&1 ||
      { cat "$short.analyse.log" >&2; exit 1; }
    read -r analyse_s analyse_kb < "$short.analyse.time"
    python3 - "$grains" "$threads" "$rate" "$wall" "$rss" "$loop_short" "$frame_bytes" "$analyse_s" \
      "$analyse_kb" >> "$out/table.csv" <<'EOF'
import sys
n, threads, rate = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
wall, rss_kb, loop_short = map(float, sys.argv[4:7])
frame, analyse_s, analyse_kb = float(sys.argv[7]), float(sys.argv[8]), float(sys.argv[9])
outside = wall - loop_short
print(f"{n},{threads},{rate:.4g},{outside:.3g},{outside / n * 1e6:.3g},{rss_kb / 1024:.0f},{rss_kb * 1024 / n:.0f},"
      f"{frame / 1e6:.1f},{analyse_s:.3g},{analyse_kb / 1024:.0f}")
EOF
    tail -n 1 "$out/table.csv"
  done
done

python3 - "$out" "$(uname -srm)" "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)" "$cores" <<'EOF'
import csv, sys
out, system, cpu, cores = sys.argv[1:5]
rows = list(csv.DictReader(open(f"{out}/table.csv")))
head = ["grains", "threads", "grain-steps/s (loop)", "outside the loop (s)", "µs per grain", "max RSS (MB)",
        "bytes per grain", "CSV frame (MB)", "analyse (s)", "analyse RSS (MB)"]
lines = [f"Measured on {cpu}, {cores} cores, {system}.", "", "| " + " | ".join(head) + " |",
         "|" + "---|" * len(head)]
for r in rows:
    lines.append("| " + " | ".join(r[k] for k in r) + " |")
open(f"{out}/table.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
EOF

plot_lines=()
for threads in "${threads_list[@]}"; do
  awk -F, -v t="$threads" 'NR > 1 && $2 == t {print $1, $3}' "$out/table.csv" > "$out/threads-$threads.dat"
  plot_lines+=("'$out/threads-$threads.dat' using 1:2 with linespoints lw 2 title '$threads thread(s)'")
done
joined=$(IFS=,; echo "${plot_lines[*]}")
gnuplot -e "set terminal pngcairo size 800,560; set output '$out/scaling.png'; set logscale xy; \
set xlabel 'grains'; set ylabel 'grain-steps per second (time loop)'; set grid; set key bottom left; \
set title 'drumdem run against size (the thesis drum scaled, from its fill, $steps steps)'; plot $joined"
echo "scale-check: $out/table.md, $out/scaling.png"
