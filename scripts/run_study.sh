#!/usr/bin/env bash
# The main job on the embedded default: installs what is missing, builds, starts sorterd
# on an SQLite file in data/ with local workers, submits the seed's adjustment study,
# shows its progress, prints the adjustment table and the HDF5 path, plots the table next to
# the HDF5 file, and stops the server. Any other scenario runs the same way (its tables are
# printed, and adjustment, transport, sorting and convergence results are plotted).
#
#   scripts/run_study.sh [SCENARIO.json]      (default: scenarios/seed_adjustment.json)
set -euo pipefail
cd "$(dirname "$0")/.."
SCENARIO=${1:-scenarios/seed_adjustment.json}
DATA=${DATA:-data}
WORKERS=${WORKERS:-1}

bash scripts/bootstrap.sh
# Only what the main job runs (the tests are scripts/test.sh's), with its progress shown.
echo "building sorterd, sorter-worker and sorterctl (first time: several minutes; ccache makes it seconds after)"
TARGETS="sorterd sorter-worker sorterctl" bash scripts/build.sh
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

# Pictures next to the HDF5 file, by run kind: the adjustment table (seed Figs. 11-12) and
# the integrators' work-precision; Fig. 8 of a transport study; a sorting run's rates and
# nozzle activity. (A sweep's table is printed above; its points are sorting jobs.)
KIND=$(/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(next((k for k in ("adjustment","transport","sortingRun","sweep","scene","convergence") if k in d), ""))' "$SCENARIO")
PLOT=""
case "$KIND" in
  adjustment) PLOT=clients/python/plot_adjustment.py ;;
  transport) PLOT=clients/python/plot_transport.py ;;
  sortingRun) PLOT=clients/python/plot_sorting.py ;;
  convergence) PLOT=clients/python/plot_convergence.py ;;
esac
H5=$(sed -n 's/^HDF5: //p' "$DATA/last_study.txt" | tail -n1)
if [ -n "$PLOT" ] && [ -n "$H5" ] && [ -f "$H5" ]; then
  echo "plots:"
  /usr/bin/python3 "$PLOT" "$H5" | sed 's/^/  /'
fi
