#!/usr/bin/env bash
# The main job: set up, build, and run the circle scenario (Experiment 1 of
# the paper) with ugv_sim. Results go to ${1:-results/circle}.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${UGV_BUILD_DIR:-$repo/build}"
out="${1:-$repo/results/circle}"
"$repo/deploy/setup.sh"
"$build/ugv_sim" --config "$repo/deploy/scenarios/circle.yaml" --out "$out"
echo "results: $out/trajectory.csv, $out/metrics.yaml"
