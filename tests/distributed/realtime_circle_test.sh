#!/usr/bin/env bash
# The whole circle (50 s) in real time on loopback through
# deploy/run_scenario.sh, checked against ugv_sim (same seed) by
# check_realtime_run.py. The bounds are looser than the figures measured on
# an idle host (docs/distributed.md, "Real-time mode": misses <= 0.1 %, error
# within 15 % of ugv_sim's), because ctest may share the host with other
# work (and a run on a quiet 2-core host missed 2.9 % at the plant once):
# every process misses at most 5 % of its deadlines, the mean position error
# is within 2 x ugv_sim's, no collision, and the applied speeds integrate to
# the distance travelled. Before the real-time QoS and schedule, the same run
# missed most deadlines and ended metres off.
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${UGV_BUILD_DIR:-$repo/build}
scenario=$repo/deploy/scenarios/circle.yaml
work=$(mktemp -d /tmp/ugv_realtime_circle.XXXXXX)
trap 'rm -rf "$work"' EXIT
# A domain of its own: derived from this shell's PID, away from the gtest ones (20..219).
domain=$(( 220 + $$ % 12 ))

rc=0
"$repo/deploy/run_scenario.sh" "$scenario" --mode realtime --domain "$domain" --out "$work/run" || rc=$?
(( rc == 0 || rc == 6 )) || { echo "FAILED: run_scenario.sh exited $rc" >&2; tail -n 5 "$work"/run/logs/*.log >&2; exit 1; }
# Real time steers with the path guide, as ugv_sim.
"$build/ugv_sim" --config "$scenario" --out "$work/sim" --log-level warn
sed -n '/^realtime:/,/^  hop_latency_ms:/p' "$work/run/metrics.yaml"
python3 "$repo/tests/distributed/check_realtime_run.py" --run "$work/run" --sim "$work/sim" --scenario "$scenario" \
  --max-miss sensor=0.05 --max-miss channel=0.05 --max-miss controller=0.05 --max-miss actuator=0.05 \
  --max-error-ratio 2
echo "PASSED: the real-time circle on loopback"
