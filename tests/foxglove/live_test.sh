#!/usr/bin/env bash
# ugv_monitor --foxglove during a real-time run (the circle, 10 s): the
# official @foxglove/ws-protocol client (live_client.js) subscribes to every
# channel and decodes each one at its expected rate, and the scene's
# obstacles match obstacles.csv at each slot (check_live.js). Usage:
# live_test.sh [--secure] (--secure: the run and the monitor with
# DDS-Security, the monitor by its read-only identity).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/test_support.sh"
claim_domain
secure=()
if [[ ${1:-} == --secure ]]; then
  "$repo/deploy/security/make_pki.sh" "$work/pki" > /dev/null
  secure=(--secure "$work/pki")
fi

start_monitor "$domain" "${secure[@]}"
node "$here/live_client.js" "$url" "$work/received.json" &
client=$!
pids+=("$client")

rc=0
"$repo/deploy/run_scenario.sh" "$repo/deploy/scenarios/circle.yaml" --mode realtime --set duration_s=10 \
  --domain "$domain" "${secure[@]}" --out "$work/run" --no-summary > "$work/run.log" 2>&1 || rc=$?
(( rc == 0 || rc == 6 )) || { echo "FAILED: run_scenario.sh exited $rc" >&2; tail -n 20 "$work/run.log" >&2; exit 1; }
kill -TERM "$monitor"
wait "$monitor" || { echo "FAILED: the monitor exited $?" >&2; cat "$work/monitor.log" >&2; exit 1; }
wait "$client"
grep '^foxglove:' "$work/monitor.log" | tail -n 1
node "$here/check_live.js" "$work/received.json" "$work/run"
echo "PASS: a live real-time run in Foxglove${secure:+ (secure)}"
