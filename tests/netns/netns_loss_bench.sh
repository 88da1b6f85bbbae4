#!/usr/bin/env bash
# Lock-step over lossy links: the four-host circle (netns_lib.sh) with each
# host dropping PERCENT % of the frames it receives (nftables numgen, below
# DDS), for each PERCENT given; prints the wall time of each run (start-up
# excluded: from the first slot to the last row) and checks that the merged
# trajectory.csv still equals ugv_sim's.
#
#   netns_loss_bench.sh [--duration S] PERCENT...     e.g. 0 5 20
#
# Exits 1 if a run fails or differs from ugv_sim, 77 without root.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

duration=5
if [[ ${1:-} == --duration ]]; then duration=$2; shift 2; fi
(( $# > 0 )) || { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2; exit 2; }
netns_init ugv_sim ugv_merge "${NETNS_ROLES[@]/#/ugv_}"
netns_four_hosts_lockstep --set "duration_s=$duration"
work=$NETNS_WORK
status=0
for loss in "$@"; do
  for i in 1 2 3 4; do netns_loss "$i" "$loss"; done
  rm -rf "$work/parts" "$work/merged"
  pids=()
  for i in 1 2 3 4; do
    netns_start_role "$i" 600 "$work/${NETNS_ROLES[i - 1]}.log"
    pids+=($!)
  done
  # Wall time from the plant's first row to its last.
  while [[ ! -s $work/parts/sensor/sensor.csv ]] || (( $(wc -l <"$work/parts/sensor/sensor.csv") < 2 )); do sleep 0.005; done
  begin=$(date +%s.%N)
  failed=0
  for i in 1 2 3 4; do wait "${pids[i - 1]}" || failed=1; done
  end=$(stat -c %.Y "$work/parts/sensor/sensor.csv")
  for i in 1 2 3 4; do netns_loss "$i" 0; done
  if (( failed )) || ! netns_merge_and_compare "$work/merged" ||
     ! cmp -s "$work/sim/trajectory.csv" "$work/merged/trajectory.csv"; then
    echo "FAILED at $loss % loss" >&2
    status=1
    continue
  fi
  awk -v loss="$loss" -v slots="$(( $(wc -l <"$work/merged/trajectory.csv") - 1 ))" -v b="$begin" -v e="$end" \
    'BEGIN { printf "loss %3s %%: %d slots in %.2f s wall, identical to ugv_sim\n", loss, slots, e - b }'
done
exit $status
