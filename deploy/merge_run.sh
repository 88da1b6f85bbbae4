#!/usr/bin/env bash
# Merges the parts of a finished (or interrupted) distributed run into
# trajectory.csv, timing.csv, obstacles.csv and metrics.yaml in RUN_DIR.
# Give the scenario exactly as the run got it (same --mode, --set and
# --seed); its run id is checked against the processes' stats files.
#
#   deploy/merge_run.sh SCENARIO.yaml RUN_DIR [--mode lockstep|realtime] [--set key=value]... [--seed N]
#                       [other options of ugv_merge]
#
# --mode M is --set run.mode=M, as for run_node.sh. Exit status: that of
# ugv_merge (0 merged, 1 failure, 2 configuration error), or 6 when merged but
# the real-time run was degraded (a process missed more than
# run.max_deadline_miss_fraction of its deadlines): the reason is printed and
# in metrics.yaml (realtime.degraded_reason).
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${UGV_BUILD_DIR:-$(dirname "$here")/build}
if [[ $# -lt 2 ]]; then
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
fi
scenario=$1
run_dir=$2
shift 2
args=()
while [[ $# -gt 0 ]]; do
  case $1 in
    --mode)
      [[ $# -ge 2 ]] || { echo "merge_run.sh: --mode needs lockstep or realtime" >&2; exit 2; }
      args+=(--set "run.mode=$2")
      shift 2
      ;;
    *) args+=("$1"); shift ;;
  esac
done
"$build/ugv_merge" --config "$scenario" --run "$run_dir" "${args[@]}"
if grep -q '^  degraded: true' "$run_dir/metrics.yaml"; then
  echo "merge_run.sh: warning: degraded real-time run: $(sed -n 's/^  degraded_reason: "\(.*\)"$/\1/p' "$run_dir/metrics.yaml")" >&2
  exit 6
fi
