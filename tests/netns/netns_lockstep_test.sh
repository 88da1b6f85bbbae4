#!/usr/bin/env bash
# The lock-step circle (3 simulated seconds) as a four-host run: one network
# namespace per process, each with one veth to a bridge that lives in a fifth
# namespace, link-local addresses 169.254.77.1-4/24 inside the namespaces
# only. Each process gets its own filled-in copy of
# deploy/profiles/multihost.xml (this host = its address, peers = the other
# three) and runs through deploy/run_node.sh; the parts are gathered, merged
# with deploy/merge_run.sh, and trajectory.csv must equal ugv_sim's byte for
# byte. Arguments, if any, go to every process (netns_secure_lockstep_test.sh
# passes --secure PKI).
# Set-up, isolation and clean-up: netns_lib.sh (skips with exit 77 without root).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

process_timeout=90 # s, per process, start-up (30 s at most) included

netns_init ugv_sim ugv_merge "${NETNS_ROLES[@]/#/ugv_}"
netns_four_hosts_lockstep --set duration_s=3
work=$NETNS_WORK

pids=()
for i in 1 2 3 4; do
  echo "${NETNS_HOSTS[i - 1]}: ${NETNS_ROLES[i - 1]} at $NETNS_SUBNET.$i"
  netns_start_role "$i" "$process_timeout" "$work/${NETNS_ROLES[i - 1]}.log" "$@"
  pids+=($!)
done

failed=0
for i in 1 2 3 4; do
  role=${NETNS_ROLES[i - 1]}
  rc=0
  wait "${pids[i - 1]}" || rc=$?
  if (( rc != 0 )); then
    failed=1
    why=""
    (( rc != 124 )) || why=" (still running after $process_timeout s)"
    echo "FAILED: ugv_$role in ${NETNS_HOSTS[i - 1]} exited $rc$why; its log:" >&2
    tail -n 20 "$work/$role.log" >&2
  fi
done
netns_traffic
(( failed == 0 )) || exit 1

netns_merge_and_compare "$work/merged"
if ! cmp "$work/sim/trajectory.csv" "$work/merged/trajectory.csv"; then
  echo "FAILED: the four-host trajectory.csv differs from ugv_sim's" >&2
  exit 1
fi
secure=$(sed -n 's/^  secure: //p' "$work/merged/metrics.yaml")
echo "PASSED: $(( $(wc -l <"$work/merged/trajectory.csv") - 1 )) slots over four namespaces (dds.secure: $secure), trajectory.csv identical to ugv_sim's"
