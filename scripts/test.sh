#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, physics validation, end to
# end). CI runs exactly this (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 600
cd ..
# The scenario fuzzer for a bounded time in its own clang build (docs/load-and-faults.md);
# SORTER_SKIP_FUZZ=1 leaves it out of a local run.
if [ "${SORTER_SKIP_FUZZ:-0}" != 1 ]; then
  bash scripts/fuzz.sh
fi
