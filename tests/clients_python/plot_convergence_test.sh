#!/usr/bin/env bash
# Runs the collision convergence scenario offline (milliseconds) and plots it: the plot
# script must read the HDF5 layout the C++ side writes (/convergence/table and /orders)
# and produce a non-empty PNG and an SVG.
set -euo pipefail
SIM=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$SIM" run "$SRC/scenarios/convergence_collision.json" --out "$OUT/c.h5" --threads 1 --quiet >/dev/null
/usr/bin/python3 "$SRC/clients/python/plot_convergence.py" "$OUT/c.h5" --out "$OUT/c" >/dev/null
test -s "$OUT/c-convergence.png" || { echo "missing c-convergence.png"; exit 1; }
head -c 8 "$OUT/c-convergence.png" | od -An -c | grep -q "P   N   G" || { echo "not a PNG"; exit 1; }
grep -q "<svg" "$OUT/c-convergence.svg" || { echo "not an SVG"; exit 1; }
echo "plot ok"
