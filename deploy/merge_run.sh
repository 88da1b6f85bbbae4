#!/usr/bin/env bash
# Merges the parts of a finished (or interrupted) distributed run into
# trajectory.csv, timing.csv, obstacles.csv and metrics.yaml in RUN_DIR.
# The scenario is the run's own config.yaml (the effective configuration
# every process wrote); --config (repeatable), --set and --seed replace it,
# and their run id is checked against the processes' stats files.
#
#   deploy/merge_run.sh RUN_DIR [--config SCENARIO.yaml]... [--set key=value]... [--seed N]
#
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${UGV_BUILD_DIR:-$(dirname "$here")/build}
if [[ $# -lt 1 || $1 == -* ]]; then
  sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//' >&2
  exit 2
fi
run_dir=$1
shift
exec "$build/ugv_merge" --run "$run_dir" "$@"
