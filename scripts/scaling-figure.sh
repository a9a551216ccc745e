#!/usr/bin/env bash
# The README's scaling table and figure: runs bench/drum_throughput's drum_size benchmark (the
# thesis drum and its scaled-up scenes, 4k to 1M grains, from their fills in fill order, position leapfrog,
# slip-only Coulomb; 1 thread and every core; median of 3 repetitions of >= 1 s) and writes
# docs/scaling.dat (grains, threads, grain-steps/s, ns per listed pair, listed pairs per grain)
# and docs/scaling.png (grain-steps/s against grains, log-log, one line per thread count).
#   bash scripts/scaling-figure.sh          (about 2 minutes here; needs build/bench/drum_throughput)
set -euo pipefail
cd "$(dirname "$0")/.."
bench=build/bench/drum_throughput
[ -x "$bench" ] || { echo "scaling-figure: $bench is missing: run bash scripts/build.sh" >&2; exit 1; }
json=$(mktemp)
trap 'rm -f "$json"' EXIT
"$bench" --benchmark_filter='drum_size/[0-9]+/[0-9]+/0/' --benchmark_format=json > "$json"
python3 - "$json" "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)" "$(nproc)" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1]))
rows = []
for b in data["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    threads = int(b["run_name"].split("/")[2])
    rows.append((int(b["grains"]), threads, b["items_per_second"], b["ns_per_listed_pair"], b["listed_pairs_per_grain"]))
rows.sort(key=lambda r: (r[1], r[0]))
with open("docs/scaling.dat", "w") as f:
    f.write(f"# drum_size (bench/drum_throughput), median of 3; {sys.argv[2]}, {sys.argv[3]} cores\n")
    f.write("# grains threads grain_steps_per_second ns_per_listed_pair listed_pairs_per_grain\n")
    last = None
    for r in rows:
        if last is not None and r[1] != last:
            f.write("\n\n")
        f.write(f"{r[0]} {r[1]} {r[2]:.4g} {r[3]:.3g} {r[4]:.3g}\n")
        last = r[1]
print("| grains | " + " | ".join(f"{t} thread(s): grain-steps/s, ns per listed pair" for t in sorted({r[1] for r in rows})) + " |")
for n in sorted({r[0] for r in rows}):
    cells = [f"{r[2]:.3g}, {r[3]:.3g}" for r in rows if r[0] == n]
    print(f"| {n} | " + " | ".join(cells) + " |")
EOF
gnuplot -e "set terminal pngcairo size 800,520 enhanced font 'Sans,11'; set output 'docs/scaling.png'; \
set logscale xy; set xlabel 'grains'; set ylabel 'grain-steps per second'; set grid; set key bottom right; \
set yrange [1e7:2e8]; set title 'time loop against size: the thesis drum scaled, from its fill (drum\\_size)'; \
plot 'docs/scaling.dat' index 0 using 1:3 with linespoints lw 2 pt 7 title '1 thread', \
'' index 1 using 1:3 with linespoints lw 2 pt 5 title '2 threads'"
echo "scaling-figure: docs/scaling.dat, docs/scaling.png"
