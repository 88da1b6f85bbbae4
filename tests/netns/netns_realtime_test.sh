#!/usr/bin/env bash
# The recommended layout for separate hosts, in real time over an impaired
# link: a vehicle (namespace 1: ugv_sensor, the plant, and ugv_actuator) and
# a ground station (namespace 2: ugv_channel and ugv_controller), bridged in
# a third namespace, every UDP packet either host sends on its veth dropped
# with probability 5 % (nftables) and the rest delayed 2 ms (NFQUEUE,
# nfqueue_delay): 2 ms one-way, below DDS. The circle runs its 50 s in real
# time through deploy/run_node.sh --mode realtime; the parts are merged with
# deploy/merge_run.sh and checked against ugv_sim (same seed) by
# tests/distributed/check_realtime_run.py: the plant misses at most 5 % of
# its slots, no collision, mean position error within 2.5 x ugv_sim's, the
# network's losses reported per link, and the applied speeds integrate to
# the distance travelled. The issue's targets (plant <= 1 %, error within
# 1.5 x) are measured figures (docs/distributed.md), not asserted: on a 2-core
# host shared with the rest of the suite one run in two missed them (1.4 %,
# 1.6 x), while the behaviour this test guards against was 98 % of the slots
# without an input and an error of metres.
# Set-up, isolation and clean-up: netns_lib.sh (skips with exit 77 without root).
# UGV_NETNS_SCENARIO replaces the circle, UGV_NETNS_SEED the scenario's seed (every process and ugv_sim),
# and UGV_NETNS_KEEP_DIR, when set, receives the merged run (merged/) and
# the ugv_sim run (sim/) before the namespaces go: what
# deploy/experiments/realtime_table.py --layout netns reads.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

scenario=${UGV_NETNS_SCENARIO:-$NETNS_REPO/deploy/scenarios/circle.yaml}
delay_ms=${UGV_NETNS_DELAY_MS:-2}
loss_percent=${UGV_NETNS_LOSS_PERCENT:-5}
roles=(sensor actuator channel controller)
host_of=([0]=1 [1]=1 [2]=2 [3]=2)  # vehicle: host 1, ground station: host 2
domain=0            # the namespaces keep this run apart from any other
process_timeout=150 # s, per process: start-up and the 50 s run
seed_args=()
[[ -n ${UGV_NETNS_SEED:-} ]] && seed_args=(--seed "$UGV_NETNS_SEED")
keep_run() {  # copies what was made so far to UGV_NETNS_KEEP_DIR, if set
  [[ -n ${UGV_NETNS_KEEP_DIR:-} ]] || return 0
  mkdir -p "$UGV_NETNS_KEEP_DIR"
  for made in merged sim; do [[ -d $work/$made ]] && cp -r "$work/$made" "$UGV_NETNS_KEEP_DIR/"; done
  return 0
}

netns_init ugv_sim ugv_merge nfqueue_delay "${roles[@]/#/ugv_}"
netns_hosts 2
work=$NETNS_WORK
for i in 1 2; do
  netns_multihost_profile "$i" "$work/multihost_$i.xml"
  netns_impair "$i" "$delay_ms" "$loss_percent"
done
echo "vehicle ${NETNS_HOSTS[0]} ($NETNS_SUBNET.1): sensor, actuator;" \
     "ground station ${NETNS_HOSTS[1]} ($NETNS_SUBNET.2): channel, controller;" \
     "$delay_ms ms one-way, $loss_percent % loss each way"

pids=()
for r in 0 1 2 3; do
  role=${roles[r]} i=${host_of[r]}
  netns_run "$i" "$process_timeout" "$work/$role.log" \
    "$NETNS_REPO/deploy/run_node.sh" "$role" "$scenario" --mode realtime "${seed_args[@]}" \
    --profile "$work/multihost_$i.xml" --domain "$domain" --out "$work/parts/$role"
  pids+=($!)
done
failed=0
for r in 0 1 2 3; do
  rc=0
  wait "${pids[r]}" || rc=$?
  if (( rc != 0 )); then
    failed=1
    echo "FAILED: ugv_${roles[r]} exited $rc; its log:" >&2
    tail -n 20 "$work/${roles[r]}.log" >&2
  fi
done
netns_traffic
netns_impairment 1
netns_impairment 2
grep -h "link budget" "$work"/*.log || true
(( failed == 0 )) || exit 1

mkdir "$work/merged"
for role in "${roles[@]}"; do cp "$work/parts/$role"/* "$work/merged/"; done
merged=0
"$NETNS_REPO/deploy/merge_run.sh" "$scenario" "$work/merged" --mode realtime "${seed_args[@]}" --log-level warn ||
  merged=$?
(( merged == 0 || merged == 6 )) || { echo "FAILED: merge_run.sh exited $merged" >&2; exit 1; }
# Real time steers with the path guide, as ugv_sim.
"$NETNS_BUILD/ugv_sim" --config "$scenario" "${seed_args[@]}" --out "$work/sim" --log-level warn
keep_run
sed -n '/^realtime:/,$p' "$work/merged/metrics.yaml"
grep -A9 -E '^  (sensor_to_controller|controller_to_actuator):' "$work/merged/metrics.yaml"
python3 "$NETNS_REPO/tests/distributed/check_realtime_run.py" --run "$work/merged" --sim "$work/sim" \
  --scenario "$scenario" --max-miss sensor=0.05 --max-error-ratio 2.5 --expect-network-loss
echo "PASSED: vehicle / ground station in real time over $delay_ms ms and $loss_percent % loss"
