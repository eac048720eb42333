#!/usr/bin/env bash
# Regenerates the pictures in docs/ from a fresh offline run of the seed's adjustment study.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
build/bin/sorter-sim run scenarios/seed_adjustment.json --out "$OUT/seed.h5" --quiet >/dev/null
/usr/bin/python3 clients/python/plot_adjustment.py "$OUT/seed.h5" --out docs/seed-adjustment
