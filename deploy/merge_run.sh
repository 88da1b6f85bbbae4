#!/usr/bin/env bash
# Merges the parts of a finished (or interrupted) distributed run into
# trajectory.csv, timing.csv, obstacles.csv and metrics.yaml in RUN_DIR.
# Give the scenario exactly as the run got it (same --set and --seed); its
# run id is checked against the processes' stats files.
#
#   deploy/merge_run.sh SCENARIO.yaml RUN_DIR [--set key=value]... [--seed N]
#
# Exit status: ugv_merge's (0 merged, 2 bad arguments or another run's
# parts, 10 no slot merged, 11 conflicting parts; see ugv_merge --help).
# Binaries come from ${UGV_BUILD_DIR:-<repo>/build}.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
build=${UGV_BUILD_DIR:-$(dirname "$here")/build}
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in -h|--help) usage; exit 0 ;; esac
if [[ $# -lt 2 || $1 == -* || $2 == -* ]]; then
  usage >&2
  exit 2
fi
scenario=$1
run_dir=$2
shift 2
exec "$build/ugv_merge" --config "$scenario" --run "$run_dir" "$@"
