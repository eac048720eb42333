#!/usr/bin/env bash
# Runs the small transport study offline (a real DEM run) and plots it: the plot script
# must read the HDF5 layout that the C++ side writes and produce a non-empty PNG.
set -euo pipefail
SIM=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
# One thread: the study is small, and the machine is shared.
"$SIM" run "$SRC/scenarios/small_transport.json" --out "$OUT/small.h5" --threads 1 --quiet >/dev/null
/usr/bin/python3 "$SRC/clients/python/plot_transport.py" "$OUT/small.h5" --out "$OUT/p"
test -s "$OUT/p-transport.png" || { echo "missing $OUT/p-transport.png"; exit 1; }
head -c 8 "$OUT/p-transport.png" | od -An -c | grep -q "P   N   G" || { echo "not a PNG: p-transport.png"; exit 1; }
echo "plot ok"
