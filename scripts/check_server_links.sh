#!/usr/bin/env bash
# The server links the scenario compiler but not the DEM solver (DESIGN.md §1): sorterd
# must hold no symbol of the DEM world, its step kernels, contact search or integrators.
# Usage: scripts/check_server_links.sh PATH/TO/sorterd
set -euo pipefail
bin=${1:?usage: check_server_links.sh SORTERD}
pattern='sorter::engine::dem::(DemWorld::|VerletList::|RunScene\(|RunTransportStudy|RunStaticRepose|RunRotatingDrum|RunPlateImpact|RunCalibration)|sorter::engine::sorting::RunSorting\(|sorter::engine::convergence::Run'
found=$(nm -C --defined-only "$bin" | grep -E "$pattern" | head -20 || true)
if [ -n "$found" ]; then
  echo "sorterd links the DEM solver:" >&2
  echo "$found" >&2
  exit 1
fi
echo "sorterd: no DEM solver symbol ($(stat -c %s "$bin") bytes)"
