#!/usr/bin/env bash
# Runs every full-size stress scenario (scenarios/stress/*.json, issue 5) through sorter-sim
# and reports pass/fail: a scenario passes when it ends as scenarios/stress/README.md says
# (completes with exit 0, or is refused / stopped with exit 1 and the expected message).
#
#   scripts/run_stress.sh [--short] [--bin DIR]
#
# --short scales every simulated duration by 1/100 (warm-ups too): a quick check that each
# scenario starts and finishes, not its physics. --bin: where sorter-sim is (default build/bin).
set -uo pipefail
cd "$(dirname "$0")/.."
BIN=build/bin
SHORT=0
while [ $# -gt 0 ]; do
  case "$1" in
    --short) SHORT=1 ;;
    --bin) BIN=$2; shift ;;
    *) echo "usage: $0 [--short] [--bin DIR]" >&2; exit 2 ;;
  esac
  shift
done
SIM=$BIN/sorter-sim
[ -x "$SIM" ] || { echo "no $SIM (build first)" >&2; exit 2; }

# file | expected exit status | a piece of stderr that must appear (empty: none)
EXPECT='
stiff_contact_refused.json|1|use a time step of at most 5e-08 s
stiff_contact_safe_step.json|0|
cor_near_zero.json|0|
cor_near_one.json|0|
belt_0p1.json|0|
belt_6.json|0|
rolling_omega_zero.json|0|
cell_boundary_and_wall_edge.json|0|
runaway_column.json|1|too large for the contact stiffness
stacking_feed.json|0|
jet_crowd.json|0|
container_0deg.json|0|
container_90deg.json|0|
'
# Results that must appear on stdout (the result JSON) for a pass.
declare -A STDOUT_EXPECT=([stacking_feed.json]="operating limit of 50 %" [jet_crowd.json]="operating limit of 50 %")

WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
pass=0
fail=0
while IFS='|' read -r file code needle; do
  [ -z "$file" ] && continue
  src=scenarios/stress/$file
  if [ "$SHORT" = 1 ]; then
    python3 - "$src" "$WORK/$file" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
for run in ("scene", "sortingRun"):
    r = s.get(run)
    if r is None:
        continue
    for key in ("duration", "warmup"):
        if key in r:
            r[key] = r[key] / 100.0
    if run == "scene" and "outputs" in r:
        r["outputs"]["sampleInterval"] = r["duration"] / 10.0
    if run == "sortingRun":
        r["rateSampleInterval"] = r["duration"] / 10.0
json.dump(s, open(sys.argv[2], "w"))
PY
    src=$WORK/$file
  fi
  start=$(date +%s.%N)
  "$SIM" run "$src" --out "$WORK/${file%.json}.h5" --quiet --threads 1 >"$WORK/out" 2>"$WORK/err"
  got=$?
  secs=$(python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$start" "$(date +%s.%N)")
  ok=1
  [ "$got" = "$code" ] || ok=0
  if [ -n "$needle" ] && ! grep -qF -- "$needle" "$WORK/err"; then ok=0; fi
  want=${STDOUT_EXPECT[$file]:-}
  if [ "$got" = 0 ] && [ -n "$want" ] && ! grep -qF -- "$want" "$WORK/out"; then ok=0; fi
  if [ "$ok" = 1 ]; then
    pass=$((pass + 1))
    what="exit $got"
    [ "$code" != 0 ] && what="refused as expected"
    printf 'PASS  %-36s %8s s  %s\n' "$file" "$secs" "$what"
  else
    fail=$((fail + 1))
    printf 'FAIL  %-36s %8s s  exit %s (expected %s)\n' "$file" "$secs" "$got" "$code"
    tail -n 3 "$WORK/err" | sed 's/^/      /'
  fi
done <<<"$EXPECT"
echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
