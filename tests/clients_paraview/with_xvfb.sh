#!/usr/bin/env bash
# Runs a command with its own Xvfb display, for pvpython's OpenGL context (Debian's ParaView
# renders through X). Xvfb picks a free display and writes its number to a file once it
# accepts connections (-displayfd), so there is no race for a display number or a start-up
# delay to guess, as with xvfb-run -a on a busy machine; and -noreset, because an X server
# that resets when its last client disconnects refuses the connections that arrive during
# the reset (pvpython connects more than once: "bad X server connection").
#   with_xvfb.sh COMMAND [ARGS...]
set -euo pipefail
display_file=$(mktemp)
Xvfb -displayfd 3 -screen 0 1600x1200x24 -nolisten tcp -noreset 3>"$display_file" 2>"$display_file.log" &
xvfb=$!
cleanup() { kill "$xvfb" 2>/dev/null || true; wait "$xvfb" 2>/dev/null || true; rm -f "$display_file" "$display_file.log"; }
trap cleanup EXIT
for _ in $(seq 1 600); do
  [ -s "$display_file" ] && break
  kill -0 "$xvfb" 2>/dev/null || { echo "Xvfb exited:"; cat "$display_file.log"; exit 1; }
  sleep 0.05
done
[ -s "$display_file" ] || { echo "Xvfb did not start in 30 s"; cat "$display_file.log"; exit 1; }
export DISPLAY=":$(head -n1 "$display_file")"
"$@" || { rc=$?; echo "exit $rc; Xvfb's log:"; cat "$display_file.log"; exit $rc; }
