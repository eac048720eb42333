#!/usr/bin/env bash
# Wall time of the seed's sorting runs (issue "The real workload fast"): 5 s simulated,
# 20:80 brick : sand-lime brick by mass (sand-lime brick is reject), tracking, 1.1 m/s,
# the seed's 1e-5 s step, at 100 g/s (target <= 30 s) and 500 g/s (target <= 120 s) on
# this 2-core machine, through sorter-sim: the whole run as a user gets it (optimised
# arrangement, inlet, DEM, jets, tracking, valves, fates, HDF5 file), the same binary and
# path the worker runs. Prints per run the wall time, rates, sphere-steps per second, peak
# particles and spheres, peak RSS, and the step profile (time per stage, from the result's
# /sorting/step_profile). RUNS="100" runs one of them; THREADS sets the thread count
# (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
TARGETS=sorter-sim bash scripts/build.sh >/dev/null
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
for run in ${RUNS:-100 500}; do
  scenario=scenarios/seed_sorting_${run}gs.json
  target=$([ "$run" = 100 ] && echo 30 || echo 120)
  /usr/bin/python3 - "$scenario" "$OUT/$run" "${THREADS:-2}" "$run" "$target" <<'PY'
import json, resource, subprocess, sys, time
scenario, out, threads, run, target = sys.argv[1:6]
start = time.monotonic()
with open(out + ".json", "w") as f:
    subprocess.run(["build/bin/sorter-sim", "run", scenario, "--out", out + ".h5", "--threads", threads, "--quiet"],
                   stdout=f, check=True)
wall = time.monotonic() - start
rss_mib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0  # this child only: one per process
r = json.load(open(out + ".json"))["sorting"]
s = r["summary"][0]
rates = {row["particleClass"]: row for row in r.get("rates", [])}
pct = lambda c: f"{100 * float(rates[c]['rate']):.1f} %" if c in rates else "-"
print(f"{run} g/s, {threads} threads: wall {wall:.1f} s (target <= {target} s), TNR {pct('reject')}, "
      f"TPR {pct('accept')}, {float(s['sphereStepsPerSecond']):.3g} sphere-steps/s, "
      f"peak {s.get('peakClumps', 0)} particles / {s.get('peakSpheres', 0)} spheres, "
      f"{s.get('neighbourRebuilds', 0)} list builds in {s['steps']} steps, peak RSS {rss_mib:.0f} MiB, "
      f"DEM kernel {s.get('demKernel', '?')}")
print(f"  {'stage':<24} {'seconds':>9} {'share':>7} {'us/step':>9}")
for row in r.get("stepProfile", []):
    per = float(row["perStepUs"])
    per_text = "" if per != per else f"{per:9.2f}"
    print(f"  {row['stage']:<24} {float(row['seconds']):9.2f} {100 * float(row['share']):6.1f}% {per_text:>9}")
PY
done
