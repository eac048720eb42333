#!/usr/bin/env bash
# Sweep throughput through the service (issue "The real workload fast"): points of the
# seed's §6 study (scenarios/seed_sweep_section6.json: 5 s simulated, 1 s warm-up, the
# seed's 1e-5 s step, the arrangement optimised per point) submitted as one sweep to sorterd
# with local workers, as a nightly sweep runs: the same server, queue, workers, HDF5 files
# and child jobs. Prints each point's wall time, the steady rate (workers / mean point
# wall time: a whole study's queue keeps every worker busy, while the makespan of a few
# points is dominated by the slowest one) and the whole study (264 points) projected from
# it, for each worker layout in LAYOUTS (WORKERSxTHREADS, default "1x2 2x1": one worker
# with two threads against two single-threaded workers, sorterd's default on 2 cores),
# side by side in one run on the same points.
#
# The subset is stratified by the cost's main driver, the mass flow: by default one point at
# 100 g/s and one at 500 g/s, the study's two flows in its proportions (half each), at
# 1.9 m/s, the middle of its 0.9-2.9 m/s; tracking, instantaneous valves, 20:80. The
# sorting model and valve mode change the cost by a few per cent (they fire the same
# jets). VELOCITIES, FLOWS override the grid (JSON lists).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGETS="sorterd sorter-worker sorterctl" bash scripts/build.sh >/dev/null
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
/usr/bin/python3 - "$WORK/sweep.json" "${VELOCITIES:-[1.9]}" "${FLOWS:-[0.1, 0.5]}" <<'PY'
import json, sys
out, velocities, flows = sys.argv[1], json.loads(sys.argv[2]), json.loads(sys.argv[3])
s = json.load(open("scenarios/seed_sweep_section6.json"))
sw = s["sweep"]
sw["beltVelocities"], sw["massFlows"] = velocities, flows
sw["mixtures"] = sw["mixtures"][:1]
sw["models"], sw["valveModes"] = ["SORTING_MODEL_TRACKING"], ["VALVE_MODE_INSTANTANEOUS"]
s["name"] = "seed section 6 subset (bench_sweep.sh)"
json.dump(s, open(out, "w"))
print(f"points: {len(velocities) * len(flows)} (velocities {velocities} m/s x flows {flows} kg/s)")
PY
for layout in ${LAYOUTS:-1x2 2x1}; do
  workers=${layout%x*}
  threads=${layout#*x}
  data="$WORK/data_$layout"
  mkdir -p "$data"
  build/bin/sorterd --data "$data" --port 0 --workers "$workers" --worker-threads "$threads" \
    >"$data/sorterd.out" 2>"$data/sorterd.log" &
  pid=$!
  address=""
  for _ in $(seq 1 400); do
    address=$(sed -n 's/^LISTENING grpc=//p' "$data/sorterd.out" | head -n1)
    [ -n "$address" ] && break
    sleep 0.05
  done
  [ -n "$address" ] || { echo "sorterd did not start"; cat "$data/sorterd.log"; exit 1; }
  start=$(date +%s.%N)
  build/bin/sorterctl --server "$address" submit "$WORK/sweep.json" --results >"$data/submit.txt" 2>"$data/submit.err"
  end=$(date +%s.%N)
  kill -TERM "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  /usr/bin/python3 - "$layout" "$workers" "$start" "$end" "$data" <<'PY'
import glob, sys
import h5py
layout, workers, start, end, data = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
walls = []
for path in sorted(glob.glob(f"{data}/results/**/*.h5", recursive=True)):
    with h5py.File(path, "r") as h:
        if "sorting" in h:  # a point (the sweep's own summary file has no /sorting)
            walls.append(float(h["provenance"].attrs["wall_time_seconds"]))
if not walls:
    sys.exit(f"{layout}: no point results; see {data}/submit.err")
makespan = end - start
# With a queue longer than the workers, each worker runs points back to back: the steady
# rate is workers / mean point wall. The makespan of a few points also holds the tail of
# the slowest one, which a 264-point night amortises.
per_hour = workers * 3600.0 / (sum(walls) / len(walls))
study = 264 / per_hour
print(f"{layout} (workers x threads): {len(walls)} points, each {', '.join(f'{w:.0f}' for w in walls)} s "
      f"(makespan {makespan:.0f} s); steady {per_hour:.1f} points/hour; the seed's §6 (264 points) projected: "
      f"{study:.1f} h on this machine (target <= 6 h), {study / 4:.1f} h on 4 such machines, {study / 16:.2f} h on 16")
PY
done
