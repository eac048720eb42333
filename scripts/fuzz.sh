#!/usr/bin/env bash
# Builds and runs the scenario fuzzer (tests/fuzz/scenario_fuzzer.cc; docs/load-and-faults.md)
# for a bounded time: a clang build folder of its own (build-fuzz, ASan + UBSan + libFuzzer)
# in which only the fuzz target and the libraries it needs are built. The corpus starts from
# every scenarios/**/*.json plus the regression inputs in tests/fuzz/corpus/; new inputs the
# fuzzer finds stay in the build folder. A crash, a sanitizer report or a rejection naming no
# field stops it with the input saved as $FUZZ_BUILD_DIR/artifacts/crash-*; reproduce with
#   build-fuzz/bin/scenario_fuzzer build-fuzz/artifacts/crash-<hash>
#
# Env: FUZZ_SECONDS (60), FUZZ_BUILD_DIR (build-fuzz), JOBS (nproc), CXX_FUZZ (clang++-14),
# CC_FUZZ (clang-14), SORTER_FUZZ_STRICT=1 (an accepted scenario that a worker conversion
# refuses is a finding too).
set -euo pipefail
cd "$(dirname "$0")/.."
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-$(nproc)}
CXX_FUZZ=${CXX_FUZZ:-clang++-14}
CC_FUZZ=${CC_FUZZ:-clang-14}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}

start=$(date +%s)
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  # -O1 with line tables: fast enough to fuzz, symbolized sanitizer reports, and a much
  # cheaper compile of the engine than -O2 -g. No -Werror: clang warns where gcc does not.
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Fuzz \
    -DCMAKE_C_COMPILER="$CC_FUZZ" -DCMAKE_CXX_COMPILER="$CXX_FUZZ" \
    -DCMAKE_C_FLAGS="-O1 -gline-tables-only" -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" \
    -DSORTER_FUZZ=ON -DSORTER_WERROR=OFF -DSORTER_BUILD_BENCH=OFF \
    -DSORTER_WITH_SERVER=OFF -DSORTER_WITH_CLIENTS=OFF
fi
cmake --build "$BUILD_DIR" -j "$JOBS" --target scenario_fuzzer
built=$(date +%s)

# The corpus: the shipped scenarios (as files named by their path) and the regressions.
corpus="$BUILD_DIR/fuzz-corpus"
mkdir -p "$corpus" "$BUILD_DIR/artifacts"
while IFS= read -r -d '' f; do
  name=$(echo "${f#scenarios/}" | tr '/' '_')
  cp -f "$f" "$corpus/seed_$name"
done < <(find scenarios -name '*.json' -print0)

# The regression inputs first, alone: each must pass (a crash fixed must stay fixed).
regressions=(tests/fuzz/corpus/*)
if [ -e "${regressions[0]}" ]; then
  "$BUILD_DIR/bin/scenario_fuzzer" "${regressions[@]}" >"$BUILD_DIR/fuzz-regressions.log" 2>&1 || {
    cat "$BUILD_DIR/fuzz-regressions.log" >&2
    echo "fuzz: a regression input of tests/fuzz/corpus fails again" >&2
    exit 1
  }
fi

echo "fuzz: scenario_fuzzer for ${FUZZ_SECONDS}s on $corpus (+ tests/fuzz/corpus)"
set +e
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
"$BUILD_DIR/bin/scenario_fuzzer" -max_total_time="$FUZZ_SECONDS" -timeout=10 -rss_limit_mb=4096 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$BUILD_DIR/artifacts/" \
  "$corpus" tests/fuzz/corpus >"$BUILD_DIR/fuzz.log" 2>&1
rc=$?
set -e
done_at=$(date +%s)
grep -E "^(#[0-9]+ *DONE|stat::number_of_executed_units|stat::new_units_added)" "$BUILD_DIR/fuzz.log" || true
echo "fuzz: build $((built - start)) s, run $((done_at - built)) s"
if [ $rc -ne 0 ]; then
  tail -n 60 "$BUILD_DIR/fuzz.log" >&2
  echo "fuzz: FAILED (exit $rc); the input is in $BUILD_DIR/artifacts/, the whole log in $BUILD_DIR/fuzz.log" >&2
  exit 1
fi
echo "fuzz: no finding"
