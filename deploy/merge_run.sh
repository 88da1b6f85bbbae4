#!/usr/bin/env bash
# Merges the parts of a finished (or interrupted) distributed run into
# trajectory.csv, timing.csv, obstacles.csv and metrics.yaml in RUN_DIR.
# The scenario is the run's own config.yaml (the effective configuration
# every process wrote); --config (repeatable), --set and --seed replace it,
# and their run id is checked against the processes' stats files.
#
#   deploy/merge_run.sh [SCENARIO.yaml] RUN_DIR [--config LAYER.yaml]... [--set key=value]... [--seed N]
#
# (A leading SCENARIO.yaml is the same as --config SCENARIO.yaml.)
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${UGV_BUILD_DIR:-$(dirname "$here")/build}
if [[ $# -lt 1 || $1 == -* ]]; then
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
fi
scenario_args=()
if [[ $# -ge 2 && -f $1 && $2 != -* ]]; then
  scenario_args=(--config "$1")
  shift
fi
run_dir=$1
shift
exec "$build/ugv_merge" "${scenario_args[@]}" --run "$run_dir" "$@"
