#!/usr/bin/env bash
# Merges the parts of a finished (or interrupted) distributed run into
# trajectory.csv, timing.csv, obstacles.csv and metrics.yaml in RUN_DIR.
# The scenario is the run's own config.yaml (the effective configuration
# every process wrote); --config (repeatable), --set and --seed replace it,
# and their run id is checked against the processes' stats files.
#
#   deploy/merge_run.sh [SCENARIO.yaml] RUN_DIR [--config LAYER.yaml]... [--mode lockstep|realtime]
#                       [--set key=value]... [--seed N] [other options of ugv_merge]
#
# (A leading SCENARIO.yaml is the same as --config SCENARIO.yaml; --mode M is
# --set run.mode=M, as for run_node.sh.) Exit status: ugv_merge's (0 merged,
# 2 bad arguments or another run's parts, 10 no slot merged, 11 conflicting
# parts; see docs/distributed.md), or 6 when merged but the real-time run was
# degraded (a process missed more than run.max_deadline_miss_fraction of its
# deadlines, or one had no rows for some slots: it joined late or was down):
# the reason is printed and in metrics.yaml (realtime.degraded_reason).
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${UGV_BUILD_DIR:-$(dirname "$here")/build}
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in -h|--help) usage; exit 0 ;; esac
if [[ $# -lt 1 || $1 == -* ]]; then
  usage >&2
  exit 2
fi
scenario_args=()
if [[ $# -ge 2 && -f $1 && $2 != -* ]]; then
  scenario_args=(--config "$1")
  shift
fi
run_dir=$1
shift
while [[ $# -gt 0 ]]; do
  case $1 in
    --mode)
      [[ $# -ge 2 ]] || { echo "merge_run.sh: --mode needs lockstep or realtime" >&2; exit 2; }
      scenario_args+=(--set "run.mode=$2")
      shift 2
      ;;
    *) scenario_args+=("$1"); shift ;;
  esac
done
"$build/ugv_merge" --run "$run_dir" "${scenario_args[@]}"
if grep -q '^  degraded: true' "$run_dir/metrics.yaml"; then
  echo "merge_run.sh: warning: degraded real-time run: $(sed -n 's/^  degraded_reason: "\(.*\)"$/\1/p' "$run_dir/metrics.yaml")" >&2
  exit 6
fi
