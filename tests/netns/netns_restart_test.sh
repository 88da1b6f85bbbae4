#!/usr/bin/env bash
# A restart on a four-host lock-step run loses no data:
#
#   netns_restart_test.sh ROLE SLOT
#
# runs the circle (10 simulated seconds) over four network namespaces
# (netns_lib.sh), kills ROLE with SIGKILL once its part holds SLOT rows,
# and starts it again with the same command (same --out). The restarted
# process is a second incarnation: the first one's files must stay as they
# were, and the merge of every host's parts must keep at least every slot
# finished before the kill, as a byte-prefix of ugv_sim's trajectory.csv
# (lock-step cannot resume without the killed process's state: its peers end
# with exit 4 (or 5, a contested role, if they hear the new one within 1 s),
# and the new incarnation, finding the run under way, with exit 3).
# Skips with exit 77 without root.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

victim=${1:?usage: netns_restart_test.sh ROLE SLOT}
kill_slot=${2:?usage: netns_restart_test.sh ROLE SLOT}
process_timeout=90 # s, per process

netns_init ugv_sim ugv_merge "${NETNS_ROLES[@]/#/ugv_}"
netns_four_hosts_lockstep --set duration_s=10 --set run.startup_timeout_s=8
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
rows() { local n; n=$(wc -l <"$1" 2>/dev/null) || n=1; echo $(( n > 0 ? n - 1 : 0 )); }

pids=()
for i in 1 2 3 4; do
  netns_start_role "$i" "$process_timeout" "$work/${NETNS_ROLES[i - 1]}.log"
  pids+=($!)
done
deadline=$((SECONDS + 60))
while (( $(rows "$victim_part") < kill_slot )); do
  (( SECONDS < deadline )) || { echo "FAILED: $victim never reached slot $kill_slot" >&2; tail "$work/$victim.log" >&2; exit 1; }
  sleep 0.01
done
netns_kill_host "$host" KILL
sleep 0.2
killed_rows=$(rows "$victim_part")
first_incarnation=$(md5sum "$victim_part")
echo "killed ugv_$victim at $killed_rows rows; restarting it with the same command"
rc=0
wait "${pids[host - 1]}" || rc=$?
netns_start_role "$host" "$process_timeout" "$work/$victim.2.log"
pids[host - 1]=$!

status=0
for i in 1 2 3 4; do
  rc=0
  wait "${pids[i - 1]}" || rc=$?
  echo "ugv_${NETNS_ROLES[i - 1]} exited $rc"
  # The peers lose the killed process (4), or hear its successor's claim
  # within the contest window of its last status (5: contested).
  expected="4 5"
  (( i == host )) && expected=3
  [[ " $expected " == *" $rc "* ]] || { echo "FAILED: expected exit $expected" >&2; tail -n 5 "$work/${NETNS_ROLES[i - 1]}"*.log >&2; status=1; }
done

[[ $(md5sum "$victim_part") == "$first_incarnation" ]] || { echo "FAILED: the first incarnation's part changed" >&2; status=1; }
[[ -f $work/parts/$victim/$victim.2.stats.yaml ]] || { echo "FAILED: no second incarnation stats file" >&2; status=1; }
grep -q "exit_code: -1" "$work/parts/$victim/$victim.stats.yaml" ||
  { echo "FAILED: the killed incarnation's stats do not say it ended without a report" >&2; status=1; }

merge_rc=0
netns_merge_and_compare "$work/merged" || merge_rc=$?
(( merge_rc == 0 )) || { echo "FAILED: ugv_merge exited $merge_rc" >&2; exit 1; }
merged=$(( $(wc -l <"$work/merged/trajectory.csv") - 1 ))
if ! cmp -s "$work/merged/trajectory.csv" <(head -n $((merged + 1)) "$work/sim/trajectory.csv"); then
  echo "FAILED: the merged trajectory.csv is not a prefix of ugv_sim's" >&2
  status=1
fi
# The victim finished killed_rows slots; its peers at most one more.
if (( merged < killed_rows - 1 )); then
  echo "FAILED: merged $merged slots, but $killed_rows were finished before the kill" >&2
  status=1
fi
grep -q "$victim.2:" "$work/merged/metrics.yaml" || { echo "FAILED: metrics.yaml does not list incarnation 2" >&2; status=1; }
grep -A7 "^  gaps:" "$work/merged/metrics.yaml"
(( status == 0 )) && echo "PASSED: ugv_$victim killed at slot $killed_rows and restarted; merged $merged slots, a byte-prefix of ugv_sim's"
exit $status
