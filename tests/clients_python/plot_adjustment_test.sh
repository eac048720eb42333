#!/usr/bin/env bash
# Runs the small adjustment study offline and plots it: the plot script must read the
# HDF5 layout that the C++ side writes and produce three non-empty PNG files.
set -euo pipefail
SIM=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
"$SIM" run "$SRC/scenarios/small_adjustment.json" --out "$OUT/small.h5" --quiet >/dev/null
/usr/bin/python3 "$SRC/clients/python/plot_adjustment.py" "$OUT/small.h5" --out "$OUT/p"
for f in arrangement timing work-precision; do
  test -s "$OUT/p-$f.png" || { echo "missing $OUT/p-$f.png"; exit 1; }
  head -c 8 "$OUT/p-$f.png" | od -An -c | grep -q "P   N   G" || { echo "not a PNG: p-$f.png"; exit 1; }
done
echo "plots ok"
