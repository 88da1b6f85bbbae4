#!/usr/bin/env bash
# The main job: set up, build, and run the circle scenario (Experiment 1 of
# the paper) as four processes over Fast DDS on this host, in lock-step mode
# (all traffic on loopback). Results go to ${1:-results/circle}, with a summary
# beside the paper's figures on the terminal and trajectory.png; the same run
# in one process is `build/ugv_sim --config deploy/scenarios/circle.yaml --out DIR`.
#
#   deploy/main.sh [OUT_DIR]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage() { sed -n '2,/^set -euo/p' "${BASH_SOURCE[0]}" | sed '$d; s/^# \{0,1\}//'; }
case ${1:-} in
  -h|--help) usage; exit 0 ;;
  -*) echo "main.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
esac
(( $# <= 1 )) || { echo "main.sh: at most one argument, the output folder" >&2; exit 2; }
out="${1:-$repo/results/circle}"
"$repo/deploy/setup.sh"
"$repo/deploy/run_scenario.sh" "$repo/deploy/scenarios/circle.yaml" --out "$out"
