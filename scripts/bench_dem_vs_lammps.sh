#!/usr/bin/env bash
# DEM throughput side by side with LAMMPS GRANULAR (DESIGN.md §5): the same settled dense
# bed of N = 5k, 20k, 50k spheres (4.5 mm, 2500 kg/m^3, dt 1e-5 s, t_c 5e-4 s, COR 0.5,
# friction 0.5, skin 0.5 mm; bench/dem_bed.h), timed in ours (bench/dem_bed_driver) and
# in Debian's LAMMPS (pair gran/hooke/history + fix wall/gran, bench/lammps/), at 1 and 2
# threads, in interleaved rounds. Prints medians of sphere-steps/s and the ratios.
#
# Our driver settles the bed once (on one thread: two spin-wait badly on a busy machine)
# and writes it for LAMMPS (positions, velocities and the
# k_n, gamma_n, k_t our model derives), so both codes time literally the same bed; LAMMPS
# first steps it 1000 times to grow its tangential springs again.
#
# Parallel mode: Debian's lmp is an Open MPI build without the OPENMP package, so LAMMPS's
# 2 threads are `mpirun -np 2` (domain decomposition); ours are 2 OpenMP threads.
#
#   scripts/bench_dem_vs_lammps.sh                 # about 6-8 min on 2 cores
#   SIZES="5000" ROUNDS=1 scripts/bench_dem_vs_lammps.sh
#   BUILD_DIR=build-perf scripts/bench_dem_vs_lammps.sh   # a Release build dir
#   DRIVER=/path/to/dem_bed_driver scripts/bench_dem_vs_lammps.sh
#
# Results and what the step does: docs/dem-performance.md.
#
# The machines here are shared and noisy: every run prints its CPU share; compare the
# ratios of one run, not absolute numbers across runs.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD_DIR=${BUILD_DIR:-build}
SIZES=${SIZES:-"5000 20000 50000"}
ROUNDS=${ROUNDS:-3}
SPHERE_STEPS=${SPHERE_STEPS:-20000000}  # per timed run: steps = SPHERE_STEPS / N
WORK=${WORK:-$BUILD_DIR/bench_dem_vs_lammps}

# --- LAMMPS (idempotent) and our driver -----------------------------------------------
source scripts/bench_lammps_common.sh
build_driver dem_bed_driver
fresh_results

echo "== $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); LAMMPS $LMP_VERSION, 2 threads = $LMP2_MODE"
echo "== ours: $DRIVER"

# One driver per size, kept alive between rounds (the bed stays in memory): requests go
# in through a FIFO, answers come back through another.
declare -A TO FROM PID
cleanup() {
  for n in "${!PID[@]}"; do
    kill "${PID[$n]}" 2>/dev/null || true
  done
}
trap cleanup EXIT
start_driver() {
  local n=$1
  rm -f "$WORK/in_$n" "$WORK/out_$n"
  mkfifo "$WORK/in_$n" "$WORK/out_$n"
  "$DRIVER" --n "$n" --settle-threads 1 --tile-file "$WORK/tile_5000.txt" --lammps-dir "$WORK" \
    <"$WORK/in_$n" >"$WORK/out_$n" 2>"$WORK/driver_$n.log" &
  PID[$n]=$!
  exec {fd_to}>"$WORK/in_$n"
  exec {fd_from}<"$WORK/out_$n"
  TO[$n]=$fd_to
  FROM[$n]=$fd_from
  local line
  while read -r line <&"${FROM[$n]}"; do
    case $line in READY*) echo "   ours:   $line"; return 0 ;; esac
  done
  echo "driver for N=$n failed, see $WORK/driver_$n.log" >&2
  exit 1
}

run_ours() {  # n threads steps
  local n=$1 t=$2 steps=$3 line
  echo "$t $steps" >&"${TO[$n]}"
  read -r line <&"${FROM[$n]}"
  case $line in RESULT*) ;; *) echo "driver N=$n: unexpected '$line'" >&2; exit 1 ;; esac
  local rate cpu
  rate=$(sed -n 's/.*sphere_steps_per_s=\([^ ]*\).*/\1/p' <<<"$line")
  cpu=$(sed -n 's/.*cpu_percent=\([^ ]*\).*/\1/p' <<<"$line")
  echo "ours $n $t $rate $cpu" >>"$RESULTS"
  sed -n 's/.*median_step_us=\([^ ]*\) p90_step_us=\([^ ]*\).*/ours_step '"$n $t"' \1 \2/p' <<<"$line" >>"$RESULTS"
  printf '   ours   N=%-6s threads=%s  %6.2f M sphere-steps/s  (cpu %s%%)\n' "$n" "$t" \
    "$(awk -v r="$rate" 'BEGIN { print r / 1e6 }')" "$cpu"
}

run_lammps() {  # n threads steps
  local n=$1 t=$2 steps=$3 log="$WORK/lammps_time_${1}_${2}.log"
  local cmd=(lmp)
  [ "$t" -eq 1 ] || cmd=("${LMP2[@]}")
  (cd "$ROOT/bench/lammps" && "${cmd[@]}" -in in.bed_time -var vars "$WORK/bed_$n.vars" \
    -var restart "$WORK/bed_$n.restart" -var steps "$steps" -log "$log" -screen none)
  local loop cpu rate
  loop=$(grep '^Loop time of' "$log" | tail -1 | awk '{ print $4 }')
  cpu=$(grep 'CPU use with' "$log" | tail -1 | awk '{ print $1 }' | tr -d '%')
  rate=$(awk -v n="$n" -v s="$steps" -v l="$loop" 'BEGIN { printf "%.6g", n * s / l }')
  echo "lammps $n $t $rate $cpu" >>"$RESULTS"
  printf '   LAMMPS N=%-6s threads=%s  %6.2f M sphere-steps/s  (cpu %s%%)\n' "$n" "$t" \
    "$(awk -v r="$rate" 'BEGIN { print r / 1e6 }')" "$cpu"
}

echo "== settling the beds (ours; the 5000-sphere tile is poured once and cached in $WORK)"
for n in $SIZES; do start_driver "$n"; done
echo "== LAMMPS: reading the same beds, 1000 warm-up steps each"
for n in $SIZES; do
  (cd "$ROOT/bench/lammps" && "${LMP2[@]}" -in in.bed_prepare -var vars "$WORK/bed_$n.vars" \
    -var data "$WORK/bed_$n.data" -var restart "$WORK/bed_$n.restart" -var warm 1000 \
    -log "$WORK/lammps_prepare_$n.log" -screen none)
done

for round in $(seq 1 "$ROUNDS"); do
  echo "== round $round of $ROUNDS (load average $(cut -d' ' -f1-3 /proc/loadavg))"
  for n in $SIZES; do
    steps=$((SPHERE_STEPS / n))
    for t in 1 2; do
      if [ $((round % 2)) -eq 1 ]; then
        run_ours "$n" "$t" "$steps"; run_lammps "$n" "$t" "$steps"
      else
        run_lammps "$n" "$t" "$steps"; run_ours "$n" "$t" "$steps"
      fi
    done
  done
done
for n in "${!TO[@]}"; do echo quit >&"${TO[$n]}"; done

/usr/bin/python3 - "$RESULTS" <<'EOF'
import statistics, sys
sys.path.insert(0, "scripts")
from bench_rate_tables import print_rate_tables
runs, steps = {}, {}
for line in open(sys.argv[1]):
    code, n, t, a, b = line.split()
    if code == "ours_step":  # our median and 90th-percentile step time, us
        steps.setdefault((int(n), int(t)), []).append((float(a), float(b)))
        continue
    runs.setdefault((code, int(n), int(t)), []).append(float(a) / 1e6)
print_rate_tables(runs)
if steps:
    # The rates above are what counts. This separates our steady step from the steps the
    # machine interrupted (and the few list rebuilds): on a shared VM a synchronised
    # two-thread step waits whenever either core is taken, so its mean suffers more.
    print()
    print("ours, step time (us; medians over the rounds of each run's median and 90th percentile)")
    print(f"{'N':>6} | {'1 thr p50':>9} {'p90':>6} | {'2 thr p50':>9} {'p90':>6} | {'1->2 by p50':>11}")
    for n in sorted({k[0] for k in steps}):
        if (n, 1) not in steps or (n, 2) not in steps:
            continue
        p = {t: (statistics.median(x for x, _ in steps[(n, t)]), statistics.median(y for _, y in steps[(n, t)]))
             for t in (1, 2)}
        print(f"{n:>6} | {p[1][0]:9.1f} {p[1][1]:6.1f} | {p[2][0]:9.1f} {p[2][1]:6.1f} | {p[1][0] / p[2][0]:10.2f}x")
EOF
echo "(targets, DESIGN.md §5: ours/LAMMPS >= 2 per core; ours 1->2 threads >= 1.8; raw runs in $RESULTS)"
