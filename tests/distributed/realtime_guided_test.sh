#!/usr/bin/env bash
# The guided controller in real time: the first 4 s of the circle on
# loopback through deploy/run_scenario.sh, the path guide on (its planner
# thread beside the slot loop, windows adopted at their due slot, 100 slots
# after the look), against ugv_sim's guided run of the same seed, with the
# circle's own configuration: the guide's finer grid while a window is in
# force (the MPC's own grid elsewhere) and the condensed solve, which fits the slot's plan deadline (kPlanDeadline,
# node/slot_clock.hpp; a capped plan would make the run unclean). Its first
# window is adopted at slot 296 and is in force to the run's end; a look
# takes well under the 1 s it has (at most about 0.2 s on a quiet 2-core
# host). check_realtime_run.py fails
# unless the guide adopted a window in real time and, when the run was
# clean (no deadline missed, no packet late or lost, no plan capped, no
# window adopted late), trajectory.csv is byte for byte ugv_sim's. The run
# is short because one stall of the host makes it unclean, and this host
# stalls for 5 ms or more every few seconds: a run the host made unclean
# cannot show the identity, so it is tried up to five times, then the test
# is skipped (77), saying why. The bounds on misses and error are those of
# realtime_circle_test.sh.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${UGV_BUILD_DIR:-$repo/build}
scenario=$repo/deploy/scenarios/circle.yaml
work=$(mktemp -d /tmp/ugv_realtime_guided.XXXXXX)
trap '[[ -n ${KEEP_WORK:-} ]] || rm -rf "$work"' EXIT
# A domain away from the gtest ones (20..219); realtime_circle_test.sh's
# range, which it shares: both run serially.
domain=$(( 220 + $$ % 12 ))
short=(--set duration_s=4)

"$build/ugv_sim" --config "$scenario" "${short[@]}" --out "$work/sim" --log-level warn
for attempt in 1 2 3 4 5; do
  rc=0
  "$repo/deploy/run_scenario.sh" "$scenario" "${short[@]}" --mode realtime --domain "$domain" --out "$work/run" \
    --no-summary || rc=$?
  (( rc == 0 || rc == 6 )) || { echo "FAILED: run_scenario.sh exited $rc" >&2; tail -n 5 "$work"/run/logs/*.log >&2; exit 1; }
  rc=0
  python3 "$repo/tests/distributed/check_realtime_run.py" --run "$work/run" --sim "$work/sim" --scenario "$scenario" \
    --max-miss sensor=0.05 --max-miss channel=0.05 --max-miss controller=0.05 --max-miss actuator=0.05 \
    --max-error-ratio 2 --expect-guide-windows --skip-unless-clean || rc=$?
  (( rc == 77 )) || break
  echo "attempt $attempt was not clean"
done
(( rc == 0 )) && echo "PASSED: the guided real-time circle is ugv_sim's, byte for byte"
exit "$rc"
