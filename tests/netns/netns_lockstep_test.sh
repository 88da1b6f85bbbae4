#!/usr/bin/env bash
# The lock-step circle (3 simulated seconds) as a four-host run: one network
# namespace per process, each with one veth to a bridge that lives in a fifth
# namespace, link-local addresses 169.254.77.1-4/24 inside the namespaces
# only. Each process gets its own filled-in copy of
# deploy/profiles/multihost.xml (this host = its address, peers = the other
# three) and runs through deploy/run_node.sh; the parts are gathered, merged
# with deploy/merge_run.sh, and trajectory.csv must equal ugv_sim's byte for
# byte.
#
# Nothing is added to the root namespace: the veths are created inside the
# namespaces, no namespace has a route beyond 169.254.77.0/24, and the
# profiles name only those addresses. Namespace names carry this shell's PID
# and the temp folder's random suffix, so a killed run's leftovers never clash
# with the next; on any exit the processes are killed and the namespaces and
# temp folder removed.
#
# Needs root and iproute2; otherwise (or if `ip netns add` is refused, as in a
# restricted container) prints "SKIPPED: <reason>" and exits 77.
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${UGV_BUILD_DIR:-$repo/build}
scenario=$repo/deploy/scenarios/circle.yaml
scenario_args=(--set duration_s=3)
roles=(sensor channel controller actuator)
subnet=169.254.77
domain=0           # the namespaces keep this run apart from any other
process_timeout=90 # s, per process, start-up (30 s at most) included

skip() {
  echo "SKIPPED: $*" >&2
  exit 77
}

(( EUID == 0 )) || skip "needs root to create network namespaces (running as uid $EUID)"
command -v ip >/dev/null || skip "no 'ip' command (install iproute2)"
for exe in ugv_sim ugv_merge "${roles[@]/#/ugv_}"; do
  [[ -x $build/$exe ]] || { echo "FAILED: $build/$exe is missing (build first, or set UGV_BUILD_DIR)" >&2; exit 1; }
done
# Fast DDS turns every participant into a discovery client if this is set.
unset ROS_DISCOVERY_SERVER

work=$(mktemp -d /tmp/ugv_netns_test.XXXXXX)
tag=ugv$$-${work##*.}
bridge_ns=$tag-br
hosts=("$tag-h1" "$tag-h2" "$tag-h3" "$tag-h4")  # one per role, in order
namespaces=()  # created so far, for cleanup

cleanup() {
  local ns running
  # Our running jobs are timeout processes; timeout passes the signal on.
  mapfile -t running < <(jobs -p)
  (( ${#running[@]} == 0 )) || kill -TERM "${running[@]}" 2>/dev/null || true
  for ns in "${namespaces[@]}"; do
    # Whatever still runs in our namespaces was started by this test.
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
  done
  wait 2>/dev/null || true
  for ns in "${namespaces[@]}"; do
    ip netns delete "$ns" 2>/dev/null || echo "warning: cannot delete network namespace $ns" >&2
  done
  rm -rf "$work"
}
trap cleanup EXIT

add_namespace() {
  ip netns add "$1" 2>"$work/netns.err" || skip "'ip netns add' failed: $(cat "$work/netns.err")"
  namespaces+=("$1")
  ip -n "$1" link set lo up
}

add_namespace "$bridge_ns"
ip -n "$bridge_ns" link add br0 type bridge
ip -n "$bridge_ns" link set br0 up
for i in 1 2 3 4; do
  ns=${hosts[i - 1]}
  add_namespace "$ns"
  ip -n "$bridge_ns" link add "port$i" type veth peer name eth0 netns "$ns"
  ip -n "$bridge_ns" link set "port$i" master br0 up
  ip -n "$ns" addr add "$subnet.$i/24" dev eth0
  ip -n "$ns" link set eth0 up
  peers=()
  for j in 1 2 3 4; do
    (( j == i )) || peers+=("$subnet.$j")
  done
  sed -e "s/@HOST_IP@/$subnet.$i/g" -e "s/@PEER_1_IP@/${peers[0]}/g" \
      -e "s/@PEER_2_IP@/${peers[1]}/g" -e "s/@PEER_3_IP@/${peers[2]}/g" \
      "$repo/deploy/profiles/multihost.xml" >"$work/multihost_$i.xml"
done

pids=()
for i in 1 2 3 4; do
  role=${roles[i - 1]}
  echo "${hosts[i - 1]}: $role at $subnet.$i"
  timeout -k 5 "$process_timeout" ip netns exec "${hosts[i - 1]}" \
    "$repo/deploy/run_node.sh" "$role" "$scenario" "${scenario_args[@]}" \
    --profile "$work/multihost_$i.xml" --domain "$domain" --out "$work/parts/$role" \
    >"$work/$role.log" 2>&1 &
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
    echo "FAILED: ugv_$role in ${hosts[i - 1]} exited $rc$why; its log:" >&2
    tail -n 20 "$work/$role.log" >&2
  fi
done
for ns in "${hosts[@]}"; do
  echo "$ns eth0: $(ip netns exec "$ns" cat /sys/class/net/eth0/statistics/rx_packets) packets in," \
       "$(ip netns exec "$ns" cat /sys/class/net/eth0/statistics/tx_packets) out"
done
(( failed == 0 )) || exit 1

mkdir "$work/merged"
for role in "${roles[@]}"; do
  cp "$work/parts/$role"/* "$work/merged/"
done
"$repo/deploy/merge_run.sh" "$scenario" "$work/merged" "${scenario_args[@]}" --log-level warn
"$build/ugv_sim" --config "$scenario" "${scenario_args[@]}" --out "$work/sim" --log-level warn
if ! cmp "$work/sim/trajectory.csv" "$work/merged/trajectory.csv"; then
  echo "FAILED: the four-host trajectory.csv differs from ugv_sim's" >&2
  exit 1
fi
echo "PASSED: $(( $(wc -l <"$work/merged/trajectory.csv") - 1 )) slots over four namespaces, trajectory.csv identical to ugv_sim's"
