#!/usr/bin/env bash
# A process of a four-host lock-step run killed and restarted at once
# rejoins it, and the run stays ugv_sim's bit for bit:
#
#   netns_restart_test.sh ROLE SLOT [DURATION_S]
#
# runs the circle (DURATION_S simulated seconds, default 20) over four
# network namespaces (netns_lib.sh), kills ROLE with SIGKILL once its part
# holds SLOT rows, and starts it again at once with the same command (same
# --out), as its systemd unit would (deploy/systemd/). The restarted process
# is a second incarnation: it replays what the first recorded, its peers
# wait for it, and the run goes on. Every process must exit 0, the first
# incarnation's part stay as it was, its stats say it ended without a
# report, the second's say how many slots it replayed, and the merge of
# every host's parts be byte for byte ugv_sim's trajectory.csv.
# Skips with exit 77 without root.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

usage="usage: netns_restart_test.sh ROLE SLOT [DURATION_S]"
victim=${1:?$usage}
kill_slot=${2:?$usage}
duration=${3:-20}
process_timeout=300 # s, per process

netns_init ugv_sim ugv_merge "${NETNS_ROLES[@]/#/ugv_}"
netns_four_hosts_lockstep --set duration_s="$duration" --set run.startup_timeout_s=8
work=$NETNS_WORK
host=0
for i in 1 2 3 4; do
  [[ ${NETNS_ROLES[i - 1]} == "$victim" ]] && host=$i
done
(( host > 0 )) || { echo "FAILED: unknown role '$victim'" >&2; exit 1; }
part_of() {
  case $1 in channel) echo channel_c2a.csv ;; *) echo "$1.csv" ;; esac
}
victim_part=$work/parts/$victim/$(part_of "$victim")
rows() { local n; n=$({ wc -l <"$1"; } 2>/dev/null) || n=1; echo $(( n > 0 ? n - 1 : 0 )); }

pids=()
for i in 1 2 3 4; do
  netns_start_role "$i" "$process_timeout" "$work/${NETNS_ROLES[i - 1]}.log"
  pids+=($!)
done
deadline=$((SECONDS + 200))
while (( $(rows "$victim_part") < kill_slot )); do
  (( SECONDS < deadline )) || { echo "FAILED: $victim never reached slot $kill_slot" >&2; tail "$work/$victim.log" >&2; exit 1; }
  sleep 0.01
done
netns_kill_host "$host" KILL
wait "${pids[host - 1]}" || true
killed_rows=$(rows "$victim_part")
first_incarnation=$(md5sum "$victim_part")
echo "killed ugv_$victim at $killed_rows rows; restarting it at once with the same command"
netns_start_role "$host" "$process_timeout" "$work/$victim.2.log"
pids[host - 1]=$!

status=0
netns_expect_exit_0 "${pids[@]}" || status=1

[[ $(md5sum "$victim_part") == "$first_incarnation" ]] || { echo "FAILED: the first incarnation's part changed" >&2; status=1; }
stats2=$work/parts/$victim/$victim.2.stats.yaml
[[ -f $stats2 ]] || { echo "FAILED: no second incarnation stats file" >&2; status=1; }
grep -q "exit_code: -1" "$work/parts/$victim/$victim.stats.yaml" ||
  { echo "FAILED: the killed incarnation's stats do not say it ended without a report" >&2; status=1; }
replayed=$(sed -n 's/^ *replayed_slots: //p' "$stats2" 2>/dev/null)
# The first incarnation recorded the input of every slot it finished, and
# perhaps of the one it was in.
(( ${replayed:-0} >= killed_rows )) || { echo "FAILED: replayed ${replayed:-no} slots of the $killed_rows finished" >&2; status=1; }

merge_rc=0
netns_merge_and_compare "$work/merged" || merge_rc=$?
(( merge_rc == 0 )) || { echo "FAILED: ugv_merge exited $merge_rc" >&2; exit 1; }
if ! cmp "$work/merged/trajectory.csv" "$work/sim/trajectory.csv"; then
  echo "FAILED: the merged trajectory.csv is not ugv_sim's" >&2
  status=1
fi
grep -q "complete: true" "$work/merged/metrics.yaml" || { echo "FAILED: the merge is not complete" >&2; status=1; }
grep -q "$victim.2:" "$work/merged/metrics.yaml" || { echo "FAILED: metrics.yaml does not list incarnation 2" >&2; status=1; }
grep -A3 "^  restarts:" "$work/merged/metrics.yaml"
(( status == 0 )) && echo "PASSED: ugv_$victim killed at slot $killed_rows and restarted at once; it replayed" \
  "$replayed slots, every process exited 0 and the merged trajectory.csv of $duration s is ugv_sim's"
exit $status
