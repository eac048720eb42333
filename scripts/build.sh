#!/usr/bin/env bash
# Configures (once) and builds into build/ with Ninja and ccache: everything, or only the
# targets named in TARGETS (the main job needs sorterd, sorter-worker and sorterctl; the
# tests are the test command's). On a terminal Ninja redraws one progress line; otherwise
# (a log, a pipe) one line every 5 % of the steps is printed instead of every command.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
TARGETS=${TARGETS:-}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null
fi
args=(--build "$BUILD_DIR" -j "$JOBS")
# shellcheck disable=SC2206
[ -n "$TARGETS" ] && args+=(--target $TARGETS)
if [ -t 1 ]; then
  cmake "${args[@]}"
else
  # "[n/N] ..." lines thinned to every 5 %; errors and everything else pass through.
  cmake "${args[@]}" | awk '
    /^\[[0-9]+\/[0-9]+\] / {
      split(substr($1, 2, length($1) - 2), p, "/")
      step = int(p[2] / 20); if (step < 1) step = 1
      if (p[1] % step == 0 || p[1] == p[2]) { printf "build: %d of %d steps\n", p[1], p[2]; fflush() }
      next
    }
    { print; fflush() }'
  exit "${PIPESTATUS[0]}"
fi
