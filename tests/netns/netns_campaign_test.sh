#!/usr/bin/env bash
# A campaign on a Dask cluster of three hosts with no shared folder:
# `dask scheduler` and the client on host 1, one `dask worker` on each of
# hosts 2 and 3 (network namespaces, netns_lib.sh), every process listening
# on its own host's address only, no dashboard. Each worker runs in a mount
# namespace of its own with an empty tmpfs over the client's folder, so the
# run folders can reach --out only through Dask. 24 short runs (circle,
# pid and lqr, seeds 1-12, 5 s); once a few are in, host 2's worker is
# killed with SIGKILL (its ugv_sim with it). Then: the campaign exits 0,
# index.csv has 24 rows, all done; runs were made on both hosts; every
# trajectory.csv equals that of ugv_sim run alone with the same arguments;
# and the campaign run again starts no run and rewrites no run folder.
# Skips (77) without root, like every netns test.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/netns_lib.sh"

netns_init ugv_sim
command -v dask >/dev/null || { echo "FAILED: no 'dask' command (deploy/setup.sh installs python3-distributed)" >&2; exit 1; }
netns_hosts 3
work=$NETNS_WORK
client=$work/client
mkdir -p "$client"
python=${UGV_SYSTEM_PYTHON:-/usr/bin/python3}
campaign_py=$NETNS_REPO/deploy/experiments/campaign.py
scheduler=tcp://$NETNS_SUBNET.1:8786
cat >"$client/campaign.yaml" <<EOF
scenarios: [deploy/scenarios/circle.yaml]
set: {controller.algorithm: [pid, lqr], duration_s: [5]}
seeds: {first: 1, count: 12}
EOF

# --no-dashboard alone leaves the dashboards on 0.0.0.0 (distributed
# 2022.12): each is bound to loopback as well.
netns_run 1 120 "$work/scheduler.log" dask scheduler --host "$NETNS_SUBNET.1" --port 8786 --no-dashboard \
  --dashboard-address 127.0.0.1:0
for i in 2 3; do
  mkdir -p "$work/worker$i"
  # The worker's view: its own scratch folder, and nothing of the client's.
  netns_run "$i" 120 "$work/worker$i.log" unshare --mount --propagation private \
    sh -c 'mount -t tmpfs none "$1" && shift && exec "$@"' sh "$client" \
    dask worker "$scheduler" --host "$NETNS_SUBNET.$i" --no-dashboard --dashboard-address 127.0.0.1:0 \
    --no-nanny --nthreads 1 \
    --name "host$i" --local-directory "$work/worker$i"
done

netns_run 1 120 "$work/campaign1.log" "$python" "$campaign_py" "$client/campaign.yaml" --out "$client/out" \
  --scheduler "$scheduler"
campaign_pid=$!
# Kill host 2's worker once four runs are in.
for ((waited = 0; waited < 600; waited++)); do
  done_runs=$({ find "$client/out/runs" -mindepth 1 -maxdepth 1 -name "[0-9a-f]*" 2>/dev/null || true; } | wc -l)
  (( done_runs >= 4 )) && break
  sleep 0.1
done
(( done_runs >= 4 )) || { echo "FAILED: fewer than 4 runs after 60 s" >&2; cat "$work/campaign1.log" >&2; exit 1; }
# Every socket listens on loopback or on its own host's address.
for i in 1 2 3; do
  while read -r address; do
    [[ $address == 127.* || $address == "$NETNS_SUBNET.$i:"* ]] ||
      { echo "FAILED: host $i listens on $address" >&2; exit 1; }
  done < <(ip netns exec "${NETNS_HOSTS[i - 1]}" ss -ltnH | awk '{print $4}')
done
netns_kill_host 2 KILL
echo "killed host 2's worker (SIGKILL) with $done_runs of 24 runs in"
rc=0
wait "$campaign_pid" || rc=$?
cat "$work/campaign1.log"
(( rc == 0 )) || { echo "FAILED: the campaign exited $rc" >&2; tail -n 30 "$work"/worker*.log >&2; exit 1; }

# 24 rows, all done, on both hosts; each trajectory.csv that of ugv_sim alone.
rows=$(tail -n +2 "$client/out/index.csv" | wc -l)
(( rows == 24 )) || { echo "FAILED: index.csv has $rows rows, not 24" >&2; exit 1; }
not_done=$(tail -n +2 "$client/out/index.csv" | awk -F, '$6 != "done"' | wc -l)
(( not_done == 0 )) || { echo "FAILED: $not_done runs not done" >&2; exit 1; }
for i in 2 3; do
  made=$(grep -c "$NETNS_SUBNET.$i:" "$client/out/index.csv" || true)
  echo "host $i made $made runs"
  (( made > 0 )) || { echo "FAILED: host $i made no run" >&2; exit 1; }
done
while IFS=, read -r run_id scenario layers sets seed status rest; do
  args=()
  for s in $sets; do args+=(--set "$s"); done
  "$NETNS_BUILD/ugv_sim" --config "$NETNS_REPO/$scenario" --seed "$seed" "${args[@]}" --out "$work/alone" \
    --log-level warn
  cmp "$work/alone/trajectory.csv" "$client/out/runs/$run_id/trajectory.csv" ||
    { echo "FAILED: $run_id ($sets seed $seed): trajectory.csv differs from ugv_sim's" >&2; exit 1; }
done < <(tail -n +2 "$client/out/index.csv")
echo "24 trajectory.csv files identical to ugv_sim's"

# Again: no run made, no run folder touched.
stamp=$(find "$client/out/runs" -type f -printf '%p %T@\n' | sort | md5sum)
ip netns exec "${NETNS_HOSTS[0]}" timeout 60 "$python" "$campaign_py" "$client/campaign.yaml" --out "$client/out" \
  --scheduler "$scheduler" >"$work/campaign2.log" 2>&1 || { cat "$work/campaign2.log" >&2; exit 1; }
cat "$work/campaign2.log"
grep -q "24 runs, 24 already done in .*, 0 to make" "$work/campaign2.log" ||
  { echo "FAILED: the second invocation made runs" >&2; exit 1; }
[[ $(find "$client/out/runs" -type f -printf '%p %T@\n' | sort | md5sum) == "$stamp" ]] ||
  { echo "FAILED: the second invocation changed run folders" >&2; exit 1; }
echo "PASSED: 24 runs over two worker hosts, one killed, every trajectory.csv ugv_sim's; a second call made none"
