#!/usr/bin/env bash
# Runs the benchmarks side by side in one process (machines here are noisy: compare the
# rows of one run, not numbers across runs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
build/bench/adjustment_bench "$@"
