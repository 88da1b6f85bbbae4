#!/usr/bin/env bash
# Four hosts in real time: the controller killed with SIGKILL mid-run and
# restarted with the same command (its systemd unit's way) is taken in as a
# restart, not as a contested role; a live second controller still is one.
#
#   netns_realtime_restart_test.sh restart DELAY_S [--secure] [DURATION_S]
#   netns_realtime_restart_test.sh second [--secure] [DURATION_S]
#
# restart: the circle (DURATION_S, default 50) over the four-host layout
# (netns_lib.sh); the controller is killed at a quarter of the run and
# started again DELAY_S later. Every process must exit 0, the merge must
# call the run degraded (exit 6) for the controller's absence, and
# check_restart_run.py holds the merge to: no collision, least true
# clearance >= 0.15 m, steering again within 1 s of the restart, the
# heading estimate within 10 deg of the truth from 0.5 s after that on, mean
# error <= 1.5 x ugv_sim's uninterrupted run (the same guided controller
# real time runs).
# second: a second controller (same command, same --out: the next
# incarnation) is started a quarter into the run while the first one runs:
# processes must exit 5, the actuator among them, its stats say
# role_contested and it stops safely for the rest of the run.
# --secure: DDS-Security, a PKI made for the test. Skips (77) without root.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

usage="usage: netns_realtime_restart_test.sh restart DELAY_S|second [--secure] [DURATION_S]"
mode=${1:?$usage}
shift
delay=
if [[ $mode == restart ]]; then delay=${1:?$usage}; shift; fi
[[ $mode == restart || $mode == second ]] || { echo "$usage" >&2; exit 2; }
secure=()
if [[ ${1:-} == --secure ]]; then secure=(--secure); shift; fi
duration=${1:-50}
process_timeout=$((duration + 60))

netns_init ugv_sim ugv_merge "${NETNS_ROLES[@]/#/ugv_}"
netns_four_hosts_lockstep --set run.mode=realtime --set duration_s="$duration"
work=$NETNS_WORK
extra=()
if (( ${#secure[@]} )); then
  bash "$NETNS_REPO/deploy/security/make_pki.sh" "$work/pki" >/dev/null
  extra=(--secure "$work/pki")
fi
rows() { local n; n=$({ wc -l <"$1"; } 2>/dev/null) || n=1; echo $(( n > 0 ? n - 1 : 0 )); }
controller_host=3
ts_slots_per_s=100
kill_slot=$(( duration * ts_slots_per_s / 4 ))

pids=()
for i in 1 2 3 4; do
  netns_start_role "$i" "$process_timeout" "$work/${NETNS_ROLES[i - 1]}.log" "${extra[@]}"
  pids+=($!)
done
deadline=$((SECONDS + duration + 60))
while (( $(rows "$work/parts/sensor/sensor.csv") < kill_slot )); do
  (( SECONDS < deadline )) || { echo "FAILED: the run never reached slot $kill_slot" >&2; tail "$work"/*.log >&2; exit 1; }
  sleep 0.01
done

status=0
if [[ $mode == second ]]; then
  netns_start_role "$controller_host" "$process_timeout" "$work/controller.2.log" "${extra[@]}"
  second=$!
  echo "started a second controller at slot $(rows "$work/parts/sensor/sensor.csv") while the first runs"
  contested=0
  for pid in "${pids[@]}" "$second"; do
    rc=0
    wait "$pid" || rc=$?
    (( rc == 5 )) && contested=$((contested + 1))
    (( rc == 0 || rc == 5 )) || { echo "FAILED: a process exited $rc" >&2; status=1; }
  done
  # Both controllers wrote rows for the same slots: the merge refuses them
  # (exit 11), so the stats say who saw the contest.
  flagged=$(grep -l "role_contested: true" "$work"/parts/*/*.stats.yaml | wc -l)
  stopped=$(sed -n 's/^ *contested_stop_slots: //p' "$work/parts/actuator/actuator.stats.yaml")
  echo "$contested processes exited 5, $flagged stats files say role_contested, the actuator stopped ${stopped:-0} slots"
  (( contested >= 2 && flagged >= 2 )) || { echo "FAILED: the contest was not seen by two processes" >&2; status=1; }
  grep -q "role_contested: true" "$work/parts/actuator/actuator.stats.yaml" ||
    { echo "FAILED: the actuator did not take the role for contested" >&2; status=1; }
  (( ${stopped:-0} > 0 )) || { echo "FAILED: the actuator did not stop safely" >&2; status=1; }
  grep -h "role contested" "$work"/*.log | head -n 3
  (( status == 0 )) && echo "PASSED: a live second controller contests the role${secure:+ (--secure)}: $contested processes exited 5"
  exit $status
fi

netns_kill_host "$controller_host" KILL
wait "${pids[controller_host - 1]}" || true
echo "killed ugv_controller at slot $(rows "$work/parts/sensor/sensor.csv"); restarting it in $delay s"
sleep "$delay"
restart_slot=$(rows "$work/parts/sensor/sensor.csv")
netns_start_role "$controller_host" "$process_timeout" "$work/controller.2.log" "${extra[@]}"
pids[controller_host - 1]=$!
netns_expect_exit_0 "${pids[@]}" || status=1
grep -h "takes over\|restarted:" "$work"/*.log | head -n 4
merge_rc=0
netns_merge_and_compare "$work/merged" || merge_rc=$?
# A run the controller was absent from is degraded (exit 6), and says why.
(( merge_rc == 6 )) || { echo "FAILED: merge_run.sh exited $merge_rc, not 6 (degraded)" >&2; exit 1; }
grep -q '^  degraded_reason: ".*controller has no rows for' "$work/merged/metrics.yaml" ||
  { echo "FAILED: the degraded reason does not name the controller's absence" >&2; grep degraded "$work/merged/metrics.yaml" >&2; status=1; }
# The uninterrupted run: ugv_sim, the controller real time runs (path guide on).
"$NETNS_BUILD/ugv_sim" --config "$NETNS_SCENARIO" --set duration_s="$duration" --out "$work/sim_rt" --log-level warn
grep -q "role_contested: false" "$work/merged/metrics.yaml" || { echo "FAILED: the restart was taken for a contest" >&2; status=1; }
# The bounds: steering again within 1 s, mean error <= 1.5 x. A restart 1 s
# or more after the kill outlasts the actuator's buffered plan (U*, 1 s):
# the vehicle then stands T s (the rest of the outage, the restarted
# controller's start-up and its hold), falls behind the 0.63 m/s reference
# and catches up at 1 - 0.63 m/s, about 0.85 T^2 m s of error, 0.017 T^2 m
# over the 50 s circle, so 1.5 x needs T under about 1.6 s. The restarted
# controller starts from its predecessor's plan checkpoint carried forward,
# holds a few slots instead of some fifty, and steered again 0.27-0.50 s
# after a 2 s restart (T 1.3-1.5 s, 1.28-1.43 x); most of the rest is its
# start-up, discovery's (docs/distributed.md, "Restarts").
python3 "$NETNS_REPO/tests/netns/check_restart_run.py" --run "$work/merged" --sim "$work/sim_rt" \
  --restart-slot "$restart_slot" --max-error-ratio 1.5 --resume-within-s 1 || status=1
(( status == 0 )) && echo "PASSED: the controller killed at slot $kill_slot and restarted $delay s later is taken in${secure:+ (--secure)}"
exit $status
