#!/usr/bin/env bash
# The installable Python client, as a user installs it (README, "Python client"): a fresh
# venv over Debian's packages, `pip install ./clients/python` with no index, then the
# example notebook (clients/python/examples/fig14_sweep.ipynb) executed by nbclient in a
# kernel of that venv against a real sorterd: it submits a small sweep, watches it,
# downloads the HDF5 file and draws the Fig. 14 picture. Nothing of the source tree is on
# the path: the package and its generated stubs must come from the install.
#
#   notebook_test.sh SOURCE_DIR SORTERD
set -euo pipefail
SRC=$(cd "$1" && pwd)
SORTERD=$(realpath "$2")
export PYDEVD_DISABLE_FILE_VALIDATION=1
TMP=$(mktemp -d)
SERVER_PID=""
cleanup() {
  [ -n "$SERVER_PID" ] && kill -TERM "$SERVER_PID" 2>/dev/null && wait "$SERVER_PID" 2>/dev/null
  rm -rf "$TMP"
}
trap cleanup EXIT
unset PYTHONPATH

/usr/bin/python3 -m venv --system-site-packages "$TMP/venv"
PY="$TMP/venv/bin/python"
# Build from a copy beside the protos, so the test leaves no build folder in the checkout.
mkdir -p "$TMP/src/clients"
cp -r "$SRC/clients/python" "$TMP/src/clients/python"
cp -r "$SRC/proto" "$TMP/src/proto"
rm -rf "$TMP/src/clients/python/build" "$TMP/src/clients/python"/*.egg-info
"$PY" -m pip install --no-build-isolation --no-index --quiet "$TMP/src/clients/python"
cd "$TMP"
"$PY" - <<'PY'
import sorter_client, sorter.v1.sorter_service_pb2_grpc as stubs
import sys
for m in (sorter_client, stubs):
    assert m.__file__.startswith(sys.prefix), f"{m.__name__} from {m.__file__}, not the venv {sys.prefix}"
print("installed:", sorter_client.__file__)
PY
"$PY" -m sorter_client --help >/dev/null
"$PY" -m ipykernel install --sys-prefix --name sorter-venv --display-name "sorter venv" >/dev/null

mkdir -p "$TMP/data" "$TMP/out"
"$SORTERD" --data "$TMP/data" --port 0 --workers 1 --worker-threads 1 >"$TMP/sorterd.out" 2>"$TMP/sorterd.log" &
SERVER_PID=$!
ADDRESS=""
for _ in $(seq 1 200); do
  ADDRESS=$(sed -n 's/^LISTENING grpc=//p' "$TMP/sorterd.out" | head -n1)
  [ -n "$ADDRESS" ] && break
  sleep 0.05
done
[ -n "$ADDRESS" ] || { echo "sorterd did not start"; cat "$TMP/sorterd.log"; exit 1; }

SORTER_SERVER="$ADDRESS" SORTER_SCENARIOS="$SRC/scenarios" SORTER_OUT="$TMP/out" "$PY" - "$SRC" <<'PY'
import os, sys
import nbformat
from nbclient import NotebookClient
path = os.path.join(sys.argv[1], "clients", "python", "examples", "fig14_sweep.ipynb")
nb = nbformat.read(path, as_version=4)
NotebookClient(nb, timeout=900, kernel_name="sorter-venv", resources={"metadata": {"path": os.getcwd()}}).execute()
text = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []))
assert "6 points" in text, text
assert "state: 3" in text, text   # JOB_STATE_SUCCEEDED
assert "downloaded" in text and "picture" in text, text
print("notebook ran:", len(nb.cells), "cells")
PY
ls "$TMP/out"
test -s "$TMP/out/fig14.png"
size=$(stat -c %s "$TMP/out/fig14.png")
[ "$size" -gt 20000 ] || { echo "fig14.png is only $size bytes"; exit 1; }
ls "$TMP/out"/*.h5 >/dev/null
/usr/bin/python3 - "$TMP/out" <<'PY'
import glob, sys, h5py
f = h5py.File(glob.glob(sys.argv[1] + "/*.h5")[0], "r")
t = f["/sweep/table"]
assert len(t["tnr"]) == 6, len(t["tnr"])
models = sorted({m.decode() if isinstance(m, bytes) else m for m in t["model"][...]})
assert models == ["ideal_constant_velocity", "line_scan", "tracking"], models
print("sweep table:", len(t["tnr"]), "points,", models)
PY
echo "notebook test: ok"
