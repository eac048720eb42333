#!/usr/bin/env bash
# Multi-sphere clumps side by side with LAMMPS RIGID (issue "The real workload fast"): the
# brick library's clumps (4 templates of 4-10 spheres, scaled to one mass) poured from the
# same lattice into the same open box and stepped STEPS times (1e-5 s, COR 0.5, friction
# 0.5, contact time 5e-4 s, skin 0.5 mm), in ours (bench/clump_bed_driver) and in Debian's
# LAMMPS (fix rigid/small + pair gran/hooke/history + fix wall/gran, bench/lammps/in.clumps),
# N = 1000 and 5000 clumps, 1 and 2 threads / ranks, in interleaved rounds. Prints medians
# of sphere-steps/s, the ratios, and the physics both must agree on after the same steps:
# the mean height of the clumps' centres of mass and the kinetic energy.
#
#   scripts/bench_clumps_vs_lammps.sh              # about 10 min on 2 cores
#   SIZES="1000" ROUNDS=1 scripts/bench_clumps_vs_lammps.sh
#   DRIVER=/path/to/clump_bed_driver scripts/bench_clumps_vs_lammps.sh
#
# What makes it the same model in both codes: bench/clump_bed_driver.cc's header. The
# machines here are shared: every run prints its CPU share; compare the ratios of one run.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD_DIR=${BUILD_DIR:-build}
SIZES=${SIZES:-"1000 5000"}
ROUNDS=${ROUNDS:-3}
STEPS=${STEPS:-12000}
WORK=${WORK:-$BUILD_DIR/bench_clumps_vs_lammps}

source scripts/bench_lammps_common.sh  # LMP2, LMP2_MODE, LMP_VERSION, build_driver, fresh_results
build_driver clump_bed_driver
fresh_results

echo "== $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg); LAMMPS $LMP_VERSION, 2 ranks = $LMP2_MODE"
echo "== ours: $DRIVER; $STEPS steps a run"
for n in $SIZES; do  # the lattice for LAMMPS (one step of ours writes it)
  "$DRIVER" --clumps "$n" --steps 1 --threads 1 --lammps-dir "$WORK" >/dev/null 2>"$WORK/driver_$n.log"
done

field() { sed -n "s/.*[ ]$1=\([^ ]*\).*/\1/p" <<<" $2"; }

run_ours() {  # n threads
  local n=$1 t=$2 line
  line=$("$DRIVER" --clumps "$n" --steps "$STEPS" --threads "$t" 2>>"$WORK/driver_$n.log" | grep '^RESULT')
  echo "ours $n $t $(field sphere_steps_per_s "$line") $(field cpu_percent "$line") $(field mean_z "$line") $(field ke "$line")" >>"$RESULTS"
  printf '   ours   N=%-5s threads=%s  %6.2f M sphere-steps/s  (cpu %s%%)  mean z %s m, KE %s J  (kernel %s)\n' \
    "$n" "$t" "$(awk -v r="$(field sphere_steps_per_s "$line")" 'BEGIN { print r / 1e6 }')" "$(field cpu_percent "$line")" \
    "$(field mean_z "$line")" "$(field ke "$line")" "$(field kernel "$line")"
}

run_lammps() {  # n threads
  local n=$1 t=$2 log="$WORK/lammps_${1}_${2}.log"
  local cmd=(lmp)
  [ "$t" -eq 1 ] || cmd=("${LMP2[@]}")
  (cd "$ROOT/bench/lammps" && "${cmd[@]}" -in in.clumps -var vars "$WORK/clumps_$n.vars" \
    -var data "$WORK/clumps_$n.data" -var steps "$STEPS" -log "$log" -screen none)
  local loop cpu atoms rate line
  loop=$(grep '^Loop time of' "$log" | tail -1 | awk '{ print $4 }')
  atoms=$(grep '^Loop time of' "$log" | tail -1 | awk '{ print $(NF-1) }')
  cpu=$(grep 'CPU use with' "$log" | tail -1 | awk '{ print $1 }' | tr -d '%')
  rate=$(awk -v a="$atoms" -v s="$STEPS" -v l="$loop" 'BEGIN { printf "%.6g", a * s / l }')
  line=$(grep '^RESULT' "$log" | tail -1)
  echo "lammps $n $t $rate $cpu $(field mean_z "$line") $(field ke "$line")" >>"$RESULTS"
  printf '   LAMMPS N=%-5s threads=%s  %6.2f M sphere-steps/s  (cpu %s%%)  mean z %s m, KE %s J\n' "$n" "$t" \
    "$(awk -v r="$rate" 'BEGIN { print r / 1e6 }')" "$cpu" "$(field mean_z "$line")" "$(field ke "$line")"
}

for round in $(seq 1 "$ROUNDS"); do
  echo "== round $round of $ROUNDS (load average $(cut -d' ' -f1-3 /proc/loadavg))"
  for n in $SIZES; do
    for t in 1 2; do
      if [ $((round % 2)) -eq 1 ]; then
        run_ours "$n" "$t"; run_lammps "$n" "$t"
      else
        run_lammps "$n" "$t"; run_ours "$n" "$t"
      fi
    done
  done
done
/usr/bin/python3 scripts/bench_clumps_summary.py "$RESULTS"
echo "(targets: ours/LAMMPS >= 2 per core; ours 1->2 threads >= 1.8; raw runs in $RESULTS)"
