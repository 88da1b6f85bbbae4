#!/usr/bin/env bash
# The main job: set up, build, and run the circle scenario (Experiment 1 of
# the paper) as four processes over Fast DDS on this host, in lock-step mode
# (all traffic on loopback). Results go to ${1:-results/circle}, with a summary
# beside the paper's figures on the terminal and trajectory.png; the same run
# in one process is `build/ugv_sim --config deploy/scenarios/circle.yaml --out DIR`.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$repo/results/circle}"
"$repo/deploy/setup.sh"
"$repo/deploy/run_scenario.sh" "$repo/deploy/scenarios/circle.yaml" --out "$out"
