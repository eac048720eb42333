#!/usr/bin/env bash
# Load benchmark of the service on loopback (docs/load-and-faults.md): starts a real sorterd
# on a temporary data folder, runs sorter-loadgen against it, prints the numbers, stops it.
#
#   1. creates: sorterd --workers 0 (the queue only grows), CLIENTS clients x CREATES each
#      durable CreateJob with a unique request_id -> creates/s and p50/p90/p99/max latency;
#   2. watchers: a fresh sorterd with one local worker, one job of WATCH_SCENARIO (a few
#      seconds of DEM) and WATCHERS WatchJob streams on it -> update lateness, and whether
#      every stream saw the terminal state.
#
# Env: BUILD_DIR (build), CLIENTS (16), CREATES (500 per client), SECONDS_RUN (unset: use
# CREATES; set: run the creates for that long instead), SCENARIO (scenarios/small_adjustment.json),
# WATCHERS (200), WATCH_SCENARIO (scenarios/small_sorting.json), JSON=1 (one JSON object per
# benchmark instead of tables), STRICT=1 (exit 3 when a target is missed).
# Targets (printed beside the numbers): >= 2000 creates/s, p99 <= 20 ms; watch lateness <= 100 ms.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
CLIENTS=${CLIENTS:-16}
CREATES=${CREATES:-500}
SCENARIO=${SCENARIO:-scenarios/small_adjustment.json}
WATCHERS=${WATCHERS:-200}
WATCH_SCENARIO=${WATCH_SCENARIO:-scenarios/small_sorting.json}
SORTERD="$BUILD_DIR/bin/sorterd"
LOADGEN="$BUILD_DIR/bin/sorter-loadgen"
for bin in "$SORTERD" "$LOADGEN"; do
  if [ ! -x "$bin" ]; then
    echo "bench_service: $bin missing; build first (scripts/build.sh, or BUILD_DIR=...)" >&2
    exit 2
  fi
done

work=$(mktemp -d "${TMPDIR:-/tmp}/sorter-bench-XXXXXX")
server_pid=""
stop_server() {
  if [ -n "$server_pid" ]; then
    kill -TERM "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
    server_pid=""
  fi
}
cleanup() {
  stop_server
  rm -rf "$work"
}
trap cleanup EXIT

# start_server DATA_DIR ARGS...: starts sorterd in the background and sets $address.
start_server() {
  local data=$1
  shift
  mkdir -p "$data"
  : >"$data.out"
  "$SORTERD" --data "$data" --port 0 "$@" >"$data.out" 2>"$data.log" &
  server_pid=$!
  address=""
  for _ in $(seq 1 200); do
    address=$(sed -n 's/^LISTENING grpc=//p' "$data.out" | head -1 || true)
    [ -n "$address" ] && return 0
    if ! kill -0 "$server_pid" 2>/dev/null; then break; fi
    sleep 0.05
  done
  echo "bench_service: sorterd did not start; its log:" >&2
  cat "$data.log" >&2
  exit 2
}

strict_args=()
if [ "${STRICT:-0}" = 1 ]; then
  strict_args=(--target-creates-per-second 2000 --target-create-p99-ms 20 --target-watch-late-ms 100)
fi
create_args=(--clients "$CLIENTS" --scenario "$SCENARIO")
if [ -n "${SECONDS_RUN:-}" ]; then
  create_args+=(--seconds "$SECONDS_RUN")
else
  create_args+=(--creates-per-client "$CREATES")
fi

json_args=()
if [ "${JSON:-0}" = 1 ]; then json_args=(--json); fi

rc=0
echo "== creates: sorterd --workers 0; $CLIENTS clients; $SCENARIO (target >= 2000/s, p99 <= 20 ms)"
start_server "$work/create" --workers 0
"$LOADGEN" --server "$address" "${create_args[@]}" "${json_args[@]}" "${strict_args[@]}" || rc=$?
stop_server

echo
echo "== watchers: sorterd --workers 1; $WATCHERS streams on one $WATCH_SCENARIO job (target <= 100 ms late)"
start_server "$work/watch" --workers 1 --worker-threads 1
"$LOADGEN" --server "$address" --watchers "$WATCHERS" --watch-scenario "$WATCH_SCENARIO" \
  "${json_args[@]}" "${strict_args[@]}" || rc=$?
stop_server
exit "$rc"
