# Sourced by the benchmarks that run Debian's LAMMPS beside our engine
# (scripts/bench_dem_vs_lammps.sh, scripts/bench_clumps_vs_lammps.sh), after they set
# ROOT, BUILD_DIR and WORK. Installs lammps when it is missing, lets Open MPI run as root
# in a container, and sets
#   LMP2       the command for LAMMPS on 2 cores: OpenMP threads when the build has the
#              OPENMP package, else 2 MPI ranks (Debian's build: domain decomposition)
#   LMP2_MODE  which of the two, for the report
#   LMP_VERSION
# and defines build_driver TARGET (sets DRIVER; DRIVER=path given: that binary as it is,
# no build, e.g. a copy of a Release build) and fresh_results (WORK made absolute,
# RESULTS=$WORK/results.txt emptied).
if ! command -v lmp >/dev/null 2>&1; then
  echo "== installing Debian's lammps"
  SUDO=; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get install -y -o DPkg::Lock::Timeout=300 lammps >/dev/null || {
    $SUDO apt-get update -o DPkg::Lock::Timeout=300 >/dev/null
    $SUDO apt-get install -y -o DPkg::Lock::Timeout=300 lammps >/dev/null
  }
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
if lmp -h | sed -n '/Installed packages/,/^$/p' | grep -qw OPENMP; then
  LMP2=(lmp -sf omp -pk omp 2); LMP2_MODE="OpenMP (-sf omp -pk omp 2)"
else
  LMP2=(mpirun -np 2 lmp); LMP2_MODE="MPI (mpirun -np 2)"
fi
LMP_VERSION=$(lmp -h | sed -n 's/.*Simulator - \(.*\)$/\1/p' | head -1)

build_driver() {
  [ -z "${DRIVER:-}" ] || return 0
  if [ ! -f "$BUILD_DIR/build.ninja" ]; then
    cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSORTER_BUILD_BENCH=ON >/dev/null
  fi
  cmake --build "$BUILD_DIR" --target "$1" >/dev/null
  DRIVER=$ROOT/$BUILD_DIR/bench/$1
}

fresh_results() {
  mkdir -p "$WORK"
  WORK=$(cd "$WORK" && pwd)
  RESULTS=$WORK/results.txt
  : >"$RESULTS"
}
