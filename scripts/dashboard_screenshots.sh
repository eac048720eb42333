#!/usr/bin/env bash
# Regenerates the dashboard screenshots in docs/ (dashboard_jobs.png, dashboard_sorting.png,
# dashboard_sweep.png, dashboard_adjustment.png): a real sorterd runs the small sorting,
# sweep and adjustment scenarios, and headless Chromium loads each view; the browser
# test's checks of the sorting view run too (tests/integration/dashboard_browser_test.py).
#   scripts/dashboard_screenshots.sh [BUILD_DIR]     (default: build; needs sorterd,
#                                                     sorter-worker and sorter_python_stubs)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
PYTHONPATH="$BUILD/python:clients/python" /usr/bin/python3 tests/integration/dashboard_browser_test.py \
  --sorterd "$BUILD/bin/sorterd" --scenarios scenarios --out docs --views sorting,jobs,sweep,adjustment,convergence
