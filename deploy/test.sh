#!/usr/bin/env bash
# Sets up, builds, and runs every test (unit, end-to-end, distributed).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${UGV_BUILD_DIR:-$repo/build}"
"$repo/deploy/setup.sh"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" --timeout 600
