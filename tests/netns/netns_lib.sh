# Shared set-up of the network-namespace tests: sourced, never run.
#
# A test calls netns_init (root and iproute2 checks, a temp folder, cleanup
# on exit), then netns_hosts N (N "hosts": namespaces with one veth each to a
# bridge in a further namespace, link-local addresses $NETNS_SUBNET.1..N/24
# inside the namespaces only), then starts processes with netns_run.
#
# Nothing is added to the root namespace: the veths are created inside the
# namespaces, no namespace has a route beyond $NETNS_SUBNET.0/24, and the
# profiles name only those addresses. Namespace names carry the test shell's
# PID and the temp folder's random suffix, so a killed run's leftovers never
# clash with the next; on any exit the processes are killed and the
# namespaces and temp folder removed.
#
# Without root or iproute2 (or where `ip netns add` is refused, as in a
# restricted container) netns_init prints "SKIPPED: <reason>" and exits 77.
# After sourcing: $NETNS_REPO, $NETNS_BUILD (${UGV_BUILD_DIR:-<repo>/build}),
# $NETNS_WORK (temp folder), NETNS_HOSTS (namespace names, host i at index i-1).

NETNS_REPO=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
NETNS_BUILD=${UGV_BUILD_DIR:-$NETNS_REPO/build}
NETNS_SUBNET=${NETNS_SUBNET:-169.254.77}
NETNS_HOSTS=()
netns_created=()  # every namespace made so far, for cleanup

netns_skip() {
  echo "SKIPPED: $*" >&2
  exit 77
}

netns_cleanup() {
  local ns running
  # Our running jobs are timeout processes; timeout passes the signal on.
  mapfile -t running < <(jobs -p)
  (( ${#running[@]} == 0 )) || kill -TERM "${running[@]}" 2>/dev/null || true
  for ns in "${netns_created[@]}"; do
    # Whatever still runs in our namespaces was started by this test.
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null || true
  done
  wait 2>/dev/null || true
  for ns in "${netns_created[@]}"; do
    ip netns delete "$ns" 2>/dev/null || echo "warning: cannot delete network namespace $ns" >&2
  done
  [[ -n ${NETNS_KEEP:-} ]] && { echo "kept $NETNS_WORK" >&2; return; }
  rm -rf "$NETNS_WORK"
}

# netns_init EXECUTABLE...: checks root, iproute2 and the named binaries of
# $NETNS_BUILD, makes $NETNS_WORK and installs the cleanup trap.
netns_init() {
  (( EUID == 0 )) || netns_skip "needs root to create network namespaces (running as uid $EUID)"
  command -v ip >/dev/null || netns_skip "no 'ip' command (install iproute2)"
  local exe
  for exe in "$@"; do
    [[ -x $NETNS_BUILD/$exe ]] || { echo "FAILED: $NETNS_BUILD/$exe is missing (build first, or set UGV_BUILD_DIR)" >&2; exit 1; }
  done
  # Fast DDS turns every participant into a discovery client if this is set.
  unset ROS_DISCOVERY_SERVER
  NETNS_WORK=$(mktemp -d /tmp/ugv_netns_test.XXXXXX)
  netns_tag=ugv$$-${NETNS_WORK##*.}
  trap netns_cleanup EXIT
}

netns_add() {
  ip netns add "$1" 2>"$NETNS_WORK/netns.err" || netns_skip "'ip netns add' failed: $(cat "$NETNS_WORK/netns.err")"
  netns_created+=("$1")
  ip -n "$1" link set lo up
}

# netns_hosts N: N hosts on one bridge; host i has $NETNS_SUBNET.i on eth0.
netns_hosts() {
  local n=$1 i ns bridge_ns=$netns_tag-br
  netns_add "$bridge_ns"
  ip -n "$bridge_ns" link add br0 type bridge
  ip -n "$bridge_ns" link set br0 up
  for ((i = 1; i <= n; i++)); do
    ns=$netns_tag-h$i
    netns_add "$ns"
    NETNS_HOSTS+=("$ns")
    ip -n "$bridge_ns" link add "port$i" type veth peer name eth0 netns "$ns"
    ip -n "$bridge_ns" link set "port$i" master br0 up
    ip -n "$ns" addr add "$NETNS_SUBNET.$i/24" dev eth0
    ip -n "$ns" link set eth0 up
  done
}

# netns_multihost_profile I FILE: deploy/profiles/multihost.xml filled in for
# host I of the hosts made by netns_hosts (this host = its address; peers =
# the other hosts, then this host itself, so that two processes on one host
# find each other, repeated to fill the template's three peers).
netns_multihost_profile() {
  local i=$1 j peers=()
  for ((j = 1; j <= ${#NETNS_HOSTS[@]}; j++)); do
    (( j == i )) || peers+=("$NETNS_SUBNET.$j")
  done
  while (( ${#peers[@]} < 3 )); do peers+=("$NETNS_SUBNET.$i"); done
  sed -e "s/@HOST_IP@/$NETNS_SUBNET.$i/g" -e "s/@PEER_1_IP@/${peers[0]}/g" \
      -e "s/@PEER_2_IP@/${peers[1]}/g" -e "s/@PEER_3_IP@/${peers[2]}/g" \
      "$NETNS_REPO/deploy/profiles/multihost.xml" >"$2"
}

# netns_run I TIMEOUT LOG COMMAND...: runs COMMAND in host I, in the
# background under `timeout TIMEOUT`, output to LOG; its PID is in $!.
netns_run() {
  local i=$1 limit=$2 log=$3
  shift 3
  timeout -k 5 "$limit" ip netns exec "${NETNS_HOSTS[i - 1]}" "$@" >"$log" 2>&1 &
}

# netns_traffic: one line per host, packets in and out of its eth0.
netns_traffic() {
  local ns
  for ns in "${NETNS_HOSTS[@]}"; do
    echo "$ns eth0: $(ip netns exec "$ns" cat /sys/class/net/eth0/statistics/rx_packets) packets in," \
         "$(ip netns exec "$ns" cat /sys/class/net/eth0/statistics/tx_packets) out"
  done
}

# netns_impair I DELAY_MS LOSS_PERCENT: every UDP packet host I sends on its
# eth0 is dropped with probability LOSS_PERCENT % (nftables numgen) and the
# others are held DELAY_MS ms (NFQUEUE to $NETNS_BUILD/nfqueue_delay, queue I,
# started first and waited for; it ends with the test). Traffic between the
# processes of one host (lo) is left alone. Skips (77) if the rules cannot be
# installed.
netns_impair() {
  local i=$1 delay_ms=$2 loss=$3 ns=${NETNS_HOSTS[$1 - 1]} log=$NETNS_WORK/nfqueue_delay_$1.log waited
  [[ -x $NETNS_BUILD/nfqueue_delay ]] || { echo "FAILED: $NETNS_BUILD/nfqueue_delay is missing" >&2; exit 1; }
  timeout -k 5 600 ip netns exec "$ns" "$NETNS_BUILD/nfqueue_delay" --queue "$i" --delay-ms "$delay_ms" >"$log" 2>&1 &
  for ((waited = 0; waited < 50; waited++)); do
    grep -q '^ready' "$log" && break
    sleep 0.1
  done
  grep -q '^ready' "$log" || netns_skip "nfqueue_delay could not bind its queue: $(cat "$log")"
  ip netns exec "$ns" iptables -A OUTPUT -o eth0 -p udp -j NFQUEUE --queue-num "$i" 2>"$NETNS_WORK/iptables.err" ||
    netns_skip "iptables NFQUEUE rule refused: $(cat "$NETNS_WORK/iptables.err")"
  ip netns exec "$ns" nft -f - <<NFT 2>"$NETNS_WORK/nft.err" || netns_skip "nftables loss rule refused: $(cat "$NETNS_WORK/nft.err")"
table inet ugv_loss {
  chain out {
    type filter hook output priority 0;
    oifname "eth0" meta l4proto udp numgen random mod 100 < $loss counter drop
  }
}
NFT
}

# netns_impairment I: what nftables dropped and nfqueue_delay delayed on host I.
netns_impairment() {
  local ns=${NETNS_HOSTS[$1 - 1]}
  echo "$ns: $(ip netns exec "$ns" nft list table inet ugv_loss | grep -o 'packets [0-9]* bytes [0-9]*' | head -n 1) dropped," \
       "queue: $(ip netns exec "$ns" iptables -L OUTPUT -v -n | awk '/NFQUEUE/ {print $1 " packets"}') delayed"
}

# netns_four_hosts_lockstep SCENARIO_ARGS...: the four-host layout of the
# README (sensor, channel, controller, actuator on hosts 1-4, each with its
# filled-in multihost profile); sets NETNS_ROLES, NETNS_SCENARIO and
# NETNS_ARGS (the scenario arguments every process and the merge get).
NETNS_ROLES=(sensor channel controller actuator)
netns_four_hosts_lockstep() {
  NETNS_SCENARIO=$NETNS_REPO/deploy/scenarios/circle.yaml
  NETNS_ARGS=("$@")
  netns_hosts 4
  local i
  for i in 1 2 3 4; do
    netns_multihost_profile "$i" "$NETNS_WORK/multihost_$i.xml"
  done
}

# netns_start_role I LIMIT LOG [OPTION...]: starts role I (1-4) on host I
# through deploy/run_node.sh, parts in $NETNS_WORK/parts/<role>, OPTIONs
# appended (e.g. --secure PKI); its PID in $!.
netns_start_role() {
  local i=$1 limit=$2 log=$3 role=${NETNS_ROLES[$1 - 1]}
  shift 3
  netns_run "$i" "$limit" "$log" \
    "$NETNS_REPO/deploy/run_node.sh" "$role" "$NETNS_SCENARIO" "${NETNS_ARGS[@]}" \
    --profile "$NETNS_WORK/multihost_$i.xml" --domain 0 --out "$NETNS_WORK/parts/$role" "$@"
}

# netns_expect_exit_0 PID...: waits for the processes of the roles started
# with netns_start_role (PIDs in NETNS_ROLES order), prints each exit
# status; returns 1 (after all) if any was not 0, with the tail of its logs.
netns_expect_exit_0() {
  local i=0 pid rc failed=0
  for pid in "$@"; do
    rc=0
    wait "$pid" || rc=$?
    echo "ugv_${NETNS_ROLES[i]} exited $rc"
    (( rc == 0 )) || { echo "FAILED: expected exit 0" >&2; tail -n 5 "$NETNS_WORK/${NETNS_ROLES[i]}"*.log >&2; failed=1; }
    i=$((i + 1))
  done
  return $failed
}

# netns_kill_host I SIGNAL: sends SIGNAL to every process in host I. A
# process that ends between the listing and its signal (a campaign worker's
# short ugv_sim run did, failing a CI run) is not an error; one that is still
# there and cannot be signalled is.
netns_kill_host() {
  local pid
  for pid in $(ip netns pids "${NETNS_HOSTS[$1 - 1]}"); do
    kill "-$2" "$pid" 2>/dev/null || [[ ! -e /proc/$pid ]] ||
      { echo "FAILED: cannot send SIG$2 to process $pid of host $1" >&2; return 1; }
  done
}

# netns_loss I PERCENT: host I drops PERCENT % of the frames it receives
# (nftables, numgen random), below DDS; 0 removes the rule.
netns_loss() {
  local ns=${NETNS_HOSTS[$1 - 1]}
  ip netns exec "$ns" nft delete table inet ugv_loss 2>/dev/null || true
  (( $2 > 0 )) || return 0
  ip netns exec "$ns" nft -f - <<NFT
table inet ugv_loss {
  chain input {
    type filter hook input priority 0; policy accept;
    numgen random mod 100 < $2 drop
  }
}
NFT
}

# netns_merge_and_compare DIR: gathers every role's parts into DIR, merges
# them and runs ugv_sim into $NETNS_WORK/sim; returns ugv_merge's status.
netns_merge_and_compare() {
  local dir=$1 role rc=0
  mkdir -p "$dir"
  for role in "${NETNS_ROLES[@]}"; do
    cp "$NETNS_WORK/parts/$role"/* "$dir/"
  done
  "$NETNS_REPO/deploy/merge_run.sh" "$NETNS_SCENARIO" "$dir" "${NETNS_ARGS[@]}" --log-level warn || rc=$?
  local sim_args=()
  local a
  for a in "${NETNS_ARGS[@]}"; do
    # ugv_sim refuses run.* keys (they steer the distributed processes only).
    [[ $a == run.* ]] && { unset 'sim_args[-1]'; continue; }
    sim_args+=("$a")
  done
  "$NETNS_BUILD/ugv_sim" --config "$NETNS_SCENARIO" "${sim_args[@]}" --out "$NETNS_WORK/sim" --log-level warn
  return $rc
}
