#!/usr/bin/env bash
# A fresh real-time run over links that lose half their packets starts every
# process at slot 0. The plant announces the start epoch once it has heard
# every peer READY; a process whose own endpoints are all matched starts on
# that epoch even before it has heard a peer it exchanges no packets with.
# Over such links a status reader can match seconds late, and a process that
# waited for it used to join its fresh run as a restart (docs/distributed.md,
# "Clock"). The layout is netns_realtime_test.sh's
# (vehicle / ground station, 2 ms each way) with 50 % loss and a 3 s circle;
# its own checks on misses and error are not this test's (at 50 % loss they
# can fail), only that the run merged and every process's first slot is 0.
# Root; 77 where namespaces cannot be made.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
work=$(mktemp -d /tmp/ugv_netns_start.XXXXXX)
trap 'rm -rf "$work"' EXIT
scenario=$work/circle_3s.yaml
sed 's/^duration_s: .*/duration_s: 3/' "$repo/deploy/scenarios/circle.yaml" >"$scenario"
grep -qx 'duration_s: 3' "$scenario" || { echo "FAILED: could not shorten circle.yaml to 3 s" >&2; exit 1; }

# At 50 % loss a run can also fail to start or to end in time (every
# process waits for peers it cannot hear); that is not a late join, so such
# an attempt, which leaves nothing merged, is tried again, up to three times.
merged=
for attempt in 1 2 3; do
  rc=0
  rm -rf "$work/kept"
  UGV_NETNS_SCENARIO=$scenario UGV_NETNS_LOSS_PERCENT=50 UGV_NETNS_KEEP_DIR=$work/kept \
    bash "$repo/tests/netns/netns_realtime_test.sh" >"$work/run.log" 2>&1 || rc=$?
  if ((rc == 77)); then cat "$work/run.log"; exit 77; fi
  echo "attempt $attempt: netns_realtime_test.sh at 50 % loss exited $rc (its own checks are not this test's)"
  if [[ -f $work/kept/merged/metrics.yaml ]]; then merged=1; break; fi
  echo "attempt $attempt: the run did not merge; its log ends:"
  tail -n 8 "$work/run.log"
done
[[ -n $merged ]] || { echo "FAILED: no attempt of three made a merged run" >&2; exit 1; }
failed=0
for role in sensor actuator channel controller; do
  stats=$work/kept/merged/$role.stats.yaml
  [[ -f $stats ]] || { echo "FAILED: the merged run has no $role.stats.yaml" >&2; exit 1; }
  first=$(sed -n 's/^first_slot: //p' "$stats")
  echo "$role: first slot $first"
  [[ $first == 0 ]] || { echo "FAILED: the $role joined its fresh run at slot $first, as a restart" >&2; failed=1; }
done
((failed == 0)) || { grep -E "warning|FAILED" "$work/run.log" >&2 || true; exit 1; }
echo "PASSED: every process of the fresh run started at slot 0 over 50 % loss"
