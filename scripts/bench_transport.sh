#!/usr/bin/env bash
# Wall time of a 5 s, 500 g/s transport run at 1.1 m/s (scenarios/bench_transport_500gs.json,
# the seed's 1e-5 s step) on 1 and 2 threads, through sorter-sim: the whole run as a user
# gets it (inlet, contacts, statistics, HDF5 file). About 10-20 min per thread count on a
# 2-core machine; THREADS="1" runs one of them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
printf '%-8s %12s %14s %10s %10s\n' threads wall_s sphere_steps/s inserted peak
for t in ${THREADS:-1 2}; do
  start=$(date +%s.%N)
  build/bin/sorter-sim run scenarios/bench_transport_500gs.json --out "$OUT/t$t.h5" --threads "$t" --quiet > "$OUT/t$t.json"
  end=$(date +%s.%N)
  /usr/bin/python3 - "$OUT/t$t.json" "$t" "$start" "$end" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
p = r["transport"]["points"][0]
wall = float(sys.argv[4]) - float(sys.argv[3])
print(f"{sys.argv[2]:<8} {wall:12.1f} {float(p['sphereStepsPerSecond']):14.3g} {int(p['inserted']):10d} {int(p['peakClumps']):10d}")
PY
done
