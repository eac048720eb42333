#!/usr/bin/env bash
# Runs the small sorting run offline (a real DEM run, a few seconds) and plots it: the plot
# script must read the HDF5 layout that the C++ side writes (tables and the extendible
# nozzle log) and produce a non-empty PNG, drawing the log window by window and as a raster.
set -euo pipefail
SIM=$1
SRC=$2
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
# One thread: the run is small, and the machine is shared.
"$SIM" run "$SRC/scenarios/small_sorting.json" --out "$OUT/small.h5" --threads 1 --quiet >/dev/null
for mode in segments raster; do
  extra=()
  if [ "$mode" = raster ]; then extra=(--max-segments 0); fi
  /usr/bin/python3 "$SRC/clients/python/plot_sorting.py" "$OUT/small.h5" --out "$OUT/$mode" "${extra[@]}"
  test -s "$OUT/$mode-sorting.png" || { echo "missing $OUT/$mode-sorting.png"; exit 1; }
  head -c 8 "$OUT/$mode-sorting.png" | od -An -c | grep -q "P   N   G" || { echo "not a PNG: $mode-sorting.png"; exit 1; }
done
echo "plot ok"
