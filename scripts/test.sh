#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (unit, physics validation, end to
# end). CI runs exactly this (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/bootstrap.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 600
