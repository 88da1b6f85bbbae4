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

scenario=$NETNS_REPO/deploy/scenarios/circle.yaml
scenario_args=(--set duration_s=3)
roles=(sensor channel controller actuator)
domain=0           # the namespaces keep this run apart from any other
process_timeout=90 # s, per process, start-up (30 s at most) included

netns_init ugv_sim ugv_merge "${roles[@]/#/ugv_}"
netns_hosts 4
work=$NETNS_WORK

pids=()
for i in 1 2 3 4; do
  role=${roles[i - 1]}
  echo "${NETNS_HOSTS[i - 1]}: $role at $NETNS_SUBNET.$i"
  netns_multihost_profile "$i" "$work/multihost_$i.xml"
  netns_run "$i" "$process_timeout" "$work/$role.log" \
    "$NETNS_REPO/deploy/run_node.sh" "$role" "$scenario" "${scenario_args[@]}" \
    --profile "$work/multihost_$i.xml" --domain "$domain" --out "$work/parts/$role" "$@"
  pids+=($!)
done

failed=0
for i in 1 2 3 4; do
  role=${roles[i - 1]}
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

mkdir "$work/merged"
for role in "${roles[@]}"; do
  cp "$work/parts/$role"/* "$work/merged/"
done
"$NETNS_REPO/deploy/merge_run.sh" "$scenario" "$work/merged" "${scenario_args[@]}" --log-level warn
"$NETNS_BUILD/ugv_sim" --config "$scenario" "${scenario_args[@]}" --out "$work/sim" --log-level warn
if ! cmp "$work/sim/trajectory.csv" "$work/merged/trajectory.csv"; then
  echo "FAILED: the four-host trajectory.csv differs from ugv_sim's" >&2
  exit 1
fi
secure=$(sed -n 's/^  secure: //p' "$work/merged/metrics.yaml")
echo "PASSED: $(( $(wc -l <"$work/merged/trajectory.csv") - 1 )) slots over four namespaces (dds.secure: $secure), trajectory.csv identical to ugv_sim's"
