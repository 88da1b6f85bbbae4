#!/usr/bin/env bash
# run.mcap, read by the official @mcap/core (check_mcap.js), from both
# writers: ugv_sim (the circle, 4 s, path guide on) and ugv_merge (the same
# run as the four DDS processes in lock-step). Recording changes nothing
# else: with foxglove.mcap=false ugv_sim writes no run.mcap and the same
# trajectory.csv, predictions.csv and obstacles.csv byte for byte; the
# distributed run's trajectory.csv equals ugv_sim's, with the telemetry
# topics on (the default) and off (foxglove.telemetry=false).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/test_support.sh"
scenario=$repo/deploy/scenarios/circle.yaml
short=(--set duration_s=4)
claim_domain

"$build/ugv_sim" --config "$scenario" "${short[@]}" --out "$work/sim" --log-level warn
"$build/ugv_sim" --config "$scenario" "${short[@]}" --set foxglove.mcap=false --out "$work/off" --log-level warn
[[ ! -e $work/off/run.mcap ]] || { echo "FAILED: foxglove.mcap=false still wrote run.mcap" >&2; exit 1; }
for f in trajectory.csv predictions.csv obstacles.csv; do
  cmp "$work/sim/$f" "$work/off/$f" || { echo "FAILED: $f differs with run.mcap on and off" >&2; exit 1; }
done
node "$here/check_mcap.js" "$work/sim"

"$repo/deploy/run_scenario.sh" "$scenario" "${short[@]}" --domain "$domain" --out "$work/dds" --no-summary > "$work/dds.log" 2>&1 ||
  { echo "FAILED: the distributed run" >&2; tail -n 20 "$work/dds.log" >&2; exit 1; }
cmp "$work/sim/trajectory.csv" "$work/dds/trajectory.csv" ||
  { echo "FAILED: the distributed run's trajectory.csv differs from ugv_sim's" >&2; exit 1; }
node "$here/check_mcap.js" "$work/dds"
"$repo/deploy/run_scenario.sh" "$scenario" "${short[@]}" --set foxglove.telemetry=false --domain "$domain" --out "$work/quiet" \
  --no-summary > "$work/quiet.log" 2>&1 || { echo "FAILED: the run without telemetry" >&2; tail -n 20 "$work/quiet.log" >&2; exit 1; }
cmp "$work/sim/trajectory.csv" "$work/quiet/trajectory.csv" ||
  { echo "FAILED: without telemetry the distributed run's trajectory.csv differs from ugv_sim's" >&2; exit 1; }
echo "PASS: run.mcap of ugv_sim and ugv_merge"
