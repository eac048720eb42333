#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds, starts sorterd
# on an SQLite file in data/ with local workers, submits the seed's adjustment study,
# shows its progress, prints the adjustment table and the HDF5 path, plots the table next to
# the HDF5 file, and stops the server.
#
#   scripts/run_study.sh [SCENARIO.json]      (default: scenarios/seed_adjustment.json)
set -euo pipefail
cd "$(dirname "$0")/.."
SCENARIO=${1:-scenarios/seed_adjustment.json}
DATA=${DATA:-data}
WORKERS=${WORKERS:-1}

bash scripts/bootstrap.sh
bash scripts/build.sh >/dev/null
BIN=build/bin

mkdir -p "$DATA"
LOG="$DATA/sorterd.log"
"$BIN/sorterd" --data "$DATA" --port 0 --workers "$WORKERS" >"$DATA/sorterd.out" 2>"$LOG" &
SERVER_PID=$!
trap 'kill -TERM $SERVER_PID 2>/dev/null || true; wait $SERVER_PID 2>/dev/null || true' EXIT

ADDRESS=""
for _ in $(seq 1 200); do
  ADDRESS=$(sed -n 's/^LISTENING grpc=//p' "$DATA/sorterd.out" | head -n1)
  [ -n "$ADDRESS" ] && break
  kill -0 $SERVER_PID 2>/dev/null || { echo "sorterd exited; see $LOG" >&2; exit 1; }
  sleep 0.05
done
[ -n "$ADDRESS" ] || { echo "sorterd did not start; see $LOG" >&2; exit 1; }
echo "sorterd listening on $ADDRESS (data in $DATA/, log $LOG)"

"$BIN/sorterctl" --server "$ADDRESS" submit "$SCENARIO" --results | tee "$DATA/last_study.txt"

# Pictures of the table (seed Figs. 11-12) and of the integrators' work-precision.
H5=$(sed -n 's/^HDF5: //p' "$DATA/last_study.txt" | tail -n1)
if [ -n "$H5" ] && [ -f "$H5" ]; then
  echo "plots:"
  /usr/bin/python3 clients/python/plot_adjustment.py "$H5" | sed 's/^/  /'
fi
