#!/usr/bin/env bash
# Wall time of the seed's sorting runs (issue: sorting run, benchmark): 5 s simulated,
# 20:80 brick : sand-lime brick by mass (sand-lime brick is reject), tracking, 1.1 m/s,
# at 100 g/s (target <= 5 min) and 500 g/s (target <= 20 min) on this 2-core machine,
# through sorter-sim: the whole run as a user gets it (optimised arrangement, inlet, DEM,
# jets, tracking, valves, fates, HDF5 file). RUNS="100" runs one of them; THREADS sets
# the thread count (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
printf '%-10s %8s %10s %10s %10s %12s %14s\n' run threads wall_s target_s TNR TPR sphere_steps/s
for run in ${RUNS:-100 500}; do
  scenario=scenarios/seed_sorting_${run}gs.json
  target=$([ "$run" = 100 ] && echo 300 || echo 1200)
  start=$(date +%s.%N)
  build/bin/sorter-sim run "$scenario" --out "$OUT/$run.h5" --threads "${THREADS:-2}" --quiet > "$OUT/$run.json"
  end=$(date +%s.%N)
  /usr/bin/python3 - "$OUT/$run.json" "$run" "${THREADS:-2}" "$start" "$end" "$target" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))["sorting"]
rates = {row["particleClass"]: row for row in r.get("rates", [])}
s = r["summary"][0]
wall = float(sys.argv[5]) - float(sys.argv[4])
f = lambda c: f"{100 * float(rates[c]['rate']):.1f}%" if c in rates else "-"
print(f"{sys.argv[2] + ' g/s':<10} {sys.argv[3]:>8} {wall:10.1f} {sys.argv[6]:>10} {f('reject'):>10} {f('accept'):>10} "
      f"{float(s.get('sphereStepsPerSecond', 0)):14.3g}")
PY
done
