#!/usr/bin/env bash
# Regenerates docs/nightly_example/: the nightly sweep script (clients/python/nightly_sweep.py)
# run end to end on loopback against a fresh sorterd, with scenarios/small_sweep.json.
#   scripts/nightly_example.sh [BUILD_DIR]     (default: build; needs sorterd, sorter-worker
#                                               and sorter_python_stubs)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
PYTHONPATH="$BUILD/python:clients/python" /usr/bin/python3 - "$BUILD/bin/sorterd" "$WORK" <<'PY'
import os, shutil, subprocess, sys
from sorter_client.local_server import LocalServer
sorterd, work = sys.argv[1], sys.argv[2]
with LocalServer(sorterd, os.path.join(work, "server"), workers=2, http=False,
                 extra_args=["--worker-threads", "1"]) as server:
    run = subprocess.run([sys.executable, "clients/python/nightly_sweep.py", "--server", server.grpc_address,
                          "--scenario", "scenarios/small_sweep.json", "--reports", os.path.join(work, "reports"),
                          "--date", "2026-01-01"])
if run.returncode != 0:
    sys.exit(run.returncode)
shutil.rmtree("docs/nightly_example", ignore_errors=True)
shutil.copytree(os.path.join(work, "reports", "2026-01-01"), "docs/nightly_example")
print("docs/nightly_example/report.html")
PY
